from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="Alignment")



@_attrs_define
class Alignment:
    """ The rigid transform applied to a base: aligned = rotation p + translation.

        Attributes:
            rotation (list[list[float]]):
            translation (list[float]):
     """

    rotation: list[list[float]]
    translation: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        rotation = []
        for rotation_item_data in self.rotation:
            rotation_item = rotation_item_data


            rotation.append(rotation_item)



        translation = self.translation




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "rotation": rotation,
            "translation": translation,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rotation = []
        _rotation = d.pop("rotation")
        for rotation_item_data in (_rotation):
            rotation_item = cast(list[float], rotation_item_data)

            rotation.append(rotation_item)


        translation = cast(list[float], d.pop("translation"))


        alignment = cls(
            rotation=rotation,
            translation=translation,
        )


        alignment.additional_properties = d
        return alignment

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
