from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.auto_method import AutoMethod
from ..models.auto_method import check_auto_method
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.auto_options import AutoOptions
  from ..models.image_object import ImageObject
  from ..models.mesh_object import MeshObject
  from ..models.obj_mesh import ObjMesh
  from ..models.one_off_webhook import OneOffWebhook
  from ..models.ply_mesh import PlyMesh
  from ..models.png_image import PngImage
  from ..models.polygon_object import PolygonObject
  from ..models.vector_object import VectorObject





T = TypeVar("T", bound="AutoAnalysis")



@_attrs_define
class AutoAnalysis:
    """ least_squares for linear l2 spaces, projection for other linear ones, gauss_newton otherwise; the options are those
    of the method it resolves to (none on a linear space).

        Attributes:
            method (AutoMethod | None | Unset):  Default: 'auto'.
            object_ (ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject):
            objects (list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None |
                Unset):
            options (AutoOptions | None | Unset):
            webhook (None | OneOffWebhook | Unset):
     """

    method: AutoMethod | None | Unset = 'auto'
    object_: ImageObject | MeshObject | None | ObjMesh | PlyMesh | PngImage | PolygonObject | Unset | VectorObject = UNSET
    objects: list[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject] | None | Unset = UNSET
    options: AutoOptions | None | Unset = UNSET
    webhook: None | OneOffWebhook | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.auto_options import AutoOptions # noqa: PLC0415
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.one_off_webhook import OneOffWebhook # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        method: None | str | Unset
        if isinstance(self.method, Unset):
            method = UNSET
        elif isinstance(self.method, str):
            method = self.method
        else:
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
        elif isinstance(self.options, AutoOptions):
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
        })
        if method is not UNSET:
            field_dict["method"] = method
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
        from ..models.auto_options import AutoOptions # noqa: PLC0415
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.one_off_webhook import OneOffWebhook # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        from ..models.vector_object import VectorObject # noqa: PLC0415
        d = dict(src_dict)
        def _parse_method(data: object) -> AutoMethod | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                method_type_0 = check_auto_method(data)



                return method_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AutoMethod | None | Unset, data)

        method = _parse_method(d.pop("method", UNSET))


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


        def _parse_options(data: object) -> AutoOptions | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                options_type_0 = AutoOptions.from_dict(data)



                return options_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AutoOptions | None | Unset, data)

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


        auto_analysis = cls(
            method=method,
            object_=object_,
            objects=objects,
            options=options,
            webhook=webhook,
        )

        return auto_analysis

