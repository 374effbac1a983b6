from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.image_object import ImageObject
  from ..models.mesh_object import MeshObject
  from ..models.no_options import NoOptions
  from ..models.obj_mesh import ObjMesh
  from ..models.one_off_webhook import OneOffWebhook
  from ..models.ply_mesh import PlyMesh
  from ..models.png_image import PngImage
  from ..models.polygon_object import PolygonObject
  from ..models.vector_object import VectorObject





T = TypeVar("T", bound="LeastSquaresAnalysis")



@_attrs_define
class LeastSquaresAnalysis:
    """ The l2-closest weights on a linear space, from the cached factor of the bases' Gram matrix (exact to rounding).

        Attributes:
            method (Literal['least_squares']):
            object_ (ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject):
            objects (list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None |
                Unset):
            options (None | NoOptions | Unset):
            webhook (None | OneOffWebhook | Unset):
     """

    method: Literal['least_squares']
    object_: ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject = UNSET
    objects: list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None | Unset = UNSET
    options: None | NoOptions | Unset = UNSET
    webhook: None | OneOffWebhook | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.no_options import NoOptions # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.one_off_webhook import OneOffWebhook # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        method = self.method

        object_: dict[str, Any] | None | Unset
        if isinstance(self.object_, Unset):
            object_ = UNSET
        elif isinstance(self.object_, VectorObject):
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
        elif isinstance(self.object_, PlyMesh):
            object_ = self.object_.to_dict()
        else:
            object_ = self.object_

        objects: list[dict[str, Any]] | None | Unset
        if isinstance(self.objects, Unset):
            objects = UNSET
        elif isinstance(self.objects, list):
            objects = []
            for objects_type_0_item_data in self.objects:
                objects_type_0_item: dict[str, Any]
                if isinstance(objects_type_0_item_data, VectorObject):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                elif isinstance(objects_type_0_item_data, ImageObject):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                elif isinstance(objects_type_0_item_data, PngImage):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                elif isinstance(objects_type_0_item_data, PolygonObject):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                elif isinstance(objects_type_0_item_data, MeshObject):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                elif isinstance(objects_type_0_item_data, ObjMesh):
                    objects_type_0_item = objects_type_0_item_data.to_dict()
                else:
                    objects_type_0_item = objects_type_0_item_data.to_dict()

                objects.append(objects_type_0_item)


        else:
            objects = self.objects

        options: dict[str, Any] | None | Unset
        if isinstance(self.options, Unset):
            options = UNSET
        elif isinstance(self.options, NoOptions):
            options = self.options.to_dict()
        else:
            options = self.options

        webhook: dict[str, Any] | None | Unset
        if isinstance(self.webhook, Unset):
            webhook = UNSET
        elif isinstance(self.webhook, OneOffWebhook):
            webhook = self.webhook.to_dict()
        else:
            webhook = self.webhook


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "method": method,
        })
        if object_ is not UNSET:
            field_dict["object"] = object_
        if objects is not UNSET:
            field_dict["objects"] = objects
        if options is not UNSET:
            field_dict["options"] = options
        if webhook is not UNSET:
            field_dict["webhook"] = webhook

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.no_options import NoOptions # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.one_off_webhook import OneOffWebhook # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        d = dict(src_dict)
        method = cast(Literal['least_squares'] , d.pop("method"))
        if method != 'least_squares':
            raise ValueError(f"method must match const 'least_squares', got '{method}'")

        def _parse_object_(data: object) -> ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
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
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_6 = PlyMesh.from_dict(data)



                return componentsschemas_object_type_6
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject, data)

        object_ = _parse_object_(d.pop("object", UNSET))


        def _parse_objects(data: object) -> list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                objects_type_0 = []
                _objects_type_0 = data
                for objects_type_0_item_data in (_objects_type_0):
                    def _parse_objects_type_0_item(data: object) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject:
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

                    objects_type_0_item = _parse_objects_type_0_item(objects_type_0_item_data)

                    objects_type_0.append(objects_type_0_item)

                return objects_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None | Unset, data)

        objects = _parse_objects(d.pop("objects", UNSET))


        def _parse_options(data: object) -> None | NoOptions | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                options_type_0 = NoOptions.from_dict(data)



                return options_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | NoOptions | Unset, data)

        options = _parse_options(d.pop("options", UNSET))


        def _parse_webhook(data: object) -> None | OneOffWebhook | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                webhook_type_0 = OneOffWebhook.from_dict(data)



                return webhook_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | OneOffWebhook | Unset, data)

        webhook = _parse_webhook(d.pop("webhook", UNSET))


        least_squares_analysis = cls(
            method=method,
            object_=object_,
            objects=objects,
            options=options,
            webhook=webhook,
        )

        return least_squares_analysis

