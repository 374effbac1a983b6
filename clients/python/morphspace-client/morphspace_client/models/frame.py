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
  from ..models.obj_mesh import ObjMesh
  from ..models.ply_mesh import PlyMesh
  from ..models.png_image import PngImage
  from ..models.polygon_object import PolygonObject
  from ..models.vector_object import VectorObject





T = TypeVar("T", bound="Frame")



@_attrs_define
class Frame:
    """ One frame of an animation.

        Attributes:
            time (float):
            weights (list[float]):
            coordinates (list[float]):
            object_ (ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject): An object in
                the JSON form of its kind.
     """

    time: float
    weights: list[float]
    coordinates: list[float]
    object_: ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        time = self.time

        weights = self.weights



        coordinates = self.coordinates



        object_: dict[str, Any]
        if isinstance(self.object_, VectorObject):
            object_ = self.object_.to_dict()
        elif isinstance(self.object_, ImageObject):
            object_ = self.object_.to_dict()
        elif isinstance(self.object_, PngImage):
            object_ = self.object_.to_dict()
        elif isinstance(self.object_, PolygonObject):
            object_ = self.object_.to_dict()
        elif isinstance(self.object_, MeshObject):
            object_ = self.object_.to_dict()
        elif isinstance(self.object_, ObjMesh):
            object_ = self.object_.to_dict()
        else:
            object_ = self.object_.to_dict()



        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "time": time,
            "weights": weights,
            "coordinates": coordinates,
            "object": object_,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        d = dict(src_dict)
        time = d.pop("time")

        weights = cast(list[float], d.pop("weights"))


        coordinates = cast(list[float], d.pop("coordinates"))


        def _parse_object_(data: object) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject:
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

        object_ = _parse_object_(d.pop("object"))


        frame = cls(
            time=time,
            weights=weights,
            coordinates=coordinates,
            object_=object_,
        )


        frame.additional_properties = d
        return frame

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
