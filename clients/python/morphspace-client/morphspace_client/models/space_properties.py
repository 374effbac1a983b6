from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.property_check import PropertyCheck





T = TypeVar("T", bound="SpaceProperties")



@_attrs_define
class SpaceProperties:
    """ 
        Attributes:
            samples (int):
            seed (int):
            neat (bool): Linearity and distributivity hold (5.14).
            identity (PropertyCheck):
            linearity (PropertyCheck):
            distributivity (PropertyCheck):
            compositionability (PropertyCheck):
     """

    samples: int
    seed: int
    neat: bool
    identity: PropertyCheck
    linearity: PropertyCheck
    distributivity: PropertyCheck
    compositionability: PropertyCheck
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.property_check import PropertyCheck # noqa: PLC0415
        samples = self.samples

        seed = self.seed

        neat = self.neat

        identity = self.identity.to_dict()

        linearity = self.linearity.to_dict()

        distributivity = self.distributivity.to_dict()

        compositionability = self.compositionability.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "samples": samples,
            "seed": seed,
            "neat": neat,
            "identity": identity,
            "linearity": linearity,
            "distributivity": distributivity,
            "compositionability": compositionability,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.property_check import PropertyCheck # noqa: PLC0415
        d = dict(src_dict)
        samples = d.pop("samples")

        seed = d.pop("seed")

        neat = d.pop("neat")

        identity = PropertyCheck.from_dict(d.pop("identity"))




        linearity = PropertyCheck.from_dict(d.pop("linearity"))




        distributivity = PropertyCheck.from_dict(d.pop("distributivity"))




        compositionability = PropertyCheck.from_dict(d.pop("compositionability"))




        space_properties = cls(
            samples=samples,
            seed=seed,
            neat=neat,
            identity=identity,
            linearity=linearity,
            distributivity=distributivity,
            compositionability=compositionability,
        )


        space_properties.additional_properties = d
        return space_properties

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
