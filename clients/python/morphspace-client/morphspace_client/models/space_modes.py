from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.image_object import ImageObject
  from ..models.mesh_object import MeshObject
  from ..models.mode import Mode
  from ..models.obj_mesh import ObjMesh
  from ..models.ply_mesh import PlyMesh
  from ..models.png_image import PngImage
  from ..models.polygon_object import PolygonObject
  from ..models.vector_object import VectorObject





T = TypeVar("T", bound="SpaceModes")



@_attrs_define
class SpaceModes:
    """ 
        Attributes:
            exact (bool): The space is linear, so the modes span it exactly.
            mean (ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject): An object in the
                JSON form of its kind.
            total_variance (float):
            modes (list[Mode]):
     """

    exact: bool
    mean: ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject
    total_variance: float
    modes: list[Mode]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.mode import Mode # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        exact = self.exact

        mean: dict[str, Any]
        if isinstance(self.mean, VectorObject):
            mean = self.mean.to_dict()
        elif isinstance(self.mean, ImageObject):
            mean = self.mean.to_dict()
        elif isinstance(self.mean, PngImage):
            mean = self.mean.to_dict()
        elif isinstance(self.mean, PolygonObject):
            mean = self.mean.to_dict()
        elif isinstance(self.mean, MeshObject):
            mean = self.mean.to_dict()
        elif isinstance(self.mean, ObjMesh):
            mean = self.mean.to_dict()
        else:
            mean = self.mean.to_dict()


        total_variance = self.total_variance

        modes = []
        for modes_item_data in self.modes:
            modes_item = modes_item_data.to_dict()
            modes.append(modes_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "exact": exact,
            "mean": mean,
            "total_variance": total_variance,
            "modes": modes,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.mode import Mode # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        d = dict(src_dict)
        exact = d.pop("exact")

        def _parse_mean(data: object) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_0 = VectorObject.from_dict(data)



                return componentsschemas_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_1 = ImageObject.from_dict(data)



                return componentsschemas_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_2 = PngImage.from_dict(data)



                return componentsschemas_object_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_3 = PolygonObject.from_dict(data)



                return componentsschemas_object_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_4 = MeshObject.from_dict(data)



                return componentsschemas_object_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_5 = ObjMesh.from_dict(data)



                return componentsschemas_object_type_5
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_object_type_6 = PlyMesh.from_dict(data)



            return componentsschemas_object_type_6

        mean = _parse_mean(d.pop("mean"))


        total_variance = d.pop("total_variance")

        modes = []
        _modes = d.pop("modes")
        for modes_item_data in (_modes):
            modes_item = Mode.from_dict(modes_item_data)



            modes.append(modes_item)


        space_modes = cls(
            exact=exact,
            mean=mean,
            total_variance=total_variance,
            modes=modes,
        )


        space_modes.additional_properties = d
        return space_modes

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
