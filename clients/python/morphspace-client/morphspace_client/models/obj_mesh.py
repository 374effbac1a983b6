from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="ObjMesh")



@_attrs_define
class ObjMesh:
    """ 
        Attributes:
            obj (str): Wavefront OBJ text (v and f lines).
     """

    obj: str





    def to_dict(self) -> dict[str, Any]:
        obj = self.obj


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "obj": obj,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        obj = d.pop("obj")

        obj_mesh = cls(
            obj=obj,
        )

        return obj_mesh

