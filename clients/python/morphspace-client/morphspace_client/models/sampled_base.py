from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="SampledBase")



@_attrs_define
class SampledBase:
    """ 
        Attributes:
            base (int):
     """

    base: int





    def to_dict(self) -> dict[str, Any]:
        base = self.base


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "base": base,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        base = d.pop("base")

        sampled_base = cls(
            base=base,
        )

        return sampled_base

