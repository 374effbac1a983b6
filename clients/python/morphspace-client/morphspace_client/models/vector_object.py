from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="VectorObject")



@_attrs_define
class VectorObject:
    """ 
        Attributes:
            values (list[float]):
     """

    values: list[float]





    def to_dict(self) -> dict[str, Any]:
        values = self.values




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "values": values,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        values = cast(list[float], d.pop("values"))


        vector_object = cls(
            values=values,
        )

        return vector_object

