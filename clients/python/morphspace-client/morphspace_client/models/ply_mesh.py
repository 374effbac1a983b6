from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="PlyMesh")



@_attrs_define
class PlyMesh:
    """ 
        Attributes:
            ply (str): ASCII PLY text, or a binary PLY as base64 (vertex x, y, z; face vertex_indices).
     """

    ply: str





    def to_dict(self) -> dict[str, Any]:
        ply = self.ply


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "ply": ply,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        ply = d.pop("ply")

        ply_mesh = cls(
            ply=ply,
        )

        return ply_mesh

