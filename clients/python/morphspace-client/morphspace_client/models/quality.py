from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="Quality")



@_attrs_define
class Quality:
    """ 
        Attributes:
            singular_values (list[float]):
            condition_ratio (float):
            rank (int):
            independent (bool):
     """

    singular_values: list[float]
    condition_ratio: float
    rank: int
    independent: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        singular_values = self.singular_values



        condition_ratio = self.condition_ratio

        rank = self.rank

        independent = self.independent


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "singular_values": singular_values,
            "condition_ratio": condition_ratio,
            "rank": rank,
            "independent": independent,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        singular_values = cast(list[float], d.pop("singular_values"))


        condition_ratio = d.pop("condition_ratio")

        rank = d.pop("rank")

        independent = d.pop("independent")

        quality = cls(
            singular_values=singular_values,
            condition_ratio=condition_ratio,
            rank=rank,
            independent=independent,
        )


        quality.additional_properties = d
        return quality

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
