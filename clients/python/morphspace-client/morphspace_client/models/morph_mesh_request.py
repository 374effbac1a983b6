from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.mesh_morph import check_mesh_morph
from ..models.mesh_morph import MeshMorph
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.mesh_object import MeshObject
  from ..models.obj_mesh import ObjMesh
  from ..models.ply_mesh import PlyMesh





T = TypeVar("T", bound="MorphMeshRequest")



@_attrs_define
class MorphMeshRequest:
    """ 
        Attributes:
            kind (Literal['mesh']):
            a (MeshObject | ObjMesh | PlyMesh):
            b (MeshObject | ObjMesh | PlyMesh):
            t (float):
            morph (MeshMorph | None | Unset):  Default: 'linear'.
     """

    kind: Literal['mesh']
    a: MeshObject | ObjMesh | PlyMesh
    b: MeshObject | ObjMesh | PlyMesh
    t: float
    morph: MeshMorph | None | Unset = 'linear'





    def to_dict(self) -> dict[str, Any]:
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        kind = self.kind

        a: dict[str, Any]
        if isinstance(self.a, MeshObject):
            a = self.a.to_dict()
        elif isinstance(self.a, ObjMesh):
            a = self.a.to_dict()
        else:
            a = self.a.to_dict()


        b: dict[str, Any]
        if isinstance(self.b, MeshObject):
            b = self.b.to_dict()
        elif isinstance(self.b, ObjMesh):
            b = self.b.to_dict()
        else:
            b = self.b.to_dict()


        t = self.t

        morph: None | str | Unset
        if isinstance(self.morph, Unset):
            morph = UNSET
        elif isinstance(self.morph, str):
            morph = self.morph
        else:
            morph = self.morph


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
            "a": a,
            "b": b,
            "t": t,
        })
        if morph is not UNSET:
            field_dict["morph"] = morph

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.mesh_object import MeshObject # noqa: PLC0415
        from ..models.obj_mesh import ObjMesh # noqa: PLC0415
        from ..models.ply_mesh import PlyMesh # noqa: PLC0415
        d = dict(src_dict)
        kind = cast(Literal['mesh'] , d.pop("kind"))
        if kind != 'mesh':
            raise ValueError(f"kind must match const 'mesh', got '{kind}'")

        def _parse_a(data: object) -> MeshObject | ObjMesh | PlyMesh:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                a_type_0 = MeshObject.from_dict(data)



                return a_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                a_type_1 = ObjMesh.from_dict(data)



                return a_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            a_type_2 = PlyMesh.from_dict(data)



            return a_type_2

        a = _parse_a(d.pop("a"))


        def _parse_b(data: object) -> MeshObject | ObjMesh | PlyMesh:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                b_type_0 = MeshObject.from_dict(data)



                return b_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                b_type_1 = ObjMesh.from_dict(data)



                return b_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            b_type_2 = PlyMesh.from_dict(data)



            return b_type_2

        b = _parse_b(d.pop("b"))


        t = d.pop("t")

        def _parse_morph(data: object) -> MeshMorph | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                morph_type_0 = check_mesh_morph(data)



                return morph_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(MeshMorph | None | Unset, data)

        morph = _parse_morph(d.pop("morph", UNSET))


        morph_mesh_request = cls(
            kind=kind,
            a=a,
            b=b,
            t=t,
            morph=morph,
        )

        return morph_mesh_request

