from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.property_evidence import PropertyEvidence





T = TypeVar("T", bound="PropertyCheck")



@_attrs_define
class PropertyCheck:
    """ 
        Attributes:
            holds (bool): largest_residual is at most tolerance.
            largest_residual (float): Relative to the largest distance between two bases.
            tolerance (float): 1e-9; 1e-7 for compositionability, whose residual comes from a line search that places t to
                1.5e-8.
            at (None | PropertyEvidence):
     """

    holds: bool
    largest_residual: float
    tolerance: float
    at: None | PropertyEvidence
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.property_evidence import PropertyEvidence # noqa: PLC0415
        holds = self.holds

        largest_residual = self.largest_residual

        tolerance = self.tolerance

        at: dict[str, Any] | None
        if isinstance(self.at, PropertyEvidence):
            at = self.at.to_dict()
        else:
            at = self.at


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "holds": holds,
            "largest_residual": largest_residual,
            "tolerance": tolerance,
            "at": at,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.property_evidence import PropertyEvidence # noqa: PLC0415
        d = dict(src_dict)
        holds = d.pop("holds")

        largest_residual = d.pop("largest_residual")

        tolerance = d.pop("tolerance")

        def _parse_at(data: object) -> None | PropertyEvidence:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                at_type_0 = PropertyEvidence.from_dict(data)



                return at_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PropertyEvidence, data)

        at = _parse_at(d.pop("at"))


        property_check = cls(
            holds=holds,
            largest_residual=largest_residual,
            tolerance=tolerance,
            at=at,
        )


        property_check.additional_properties = d
        return property_check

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
