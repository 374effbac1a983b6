from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="AutoOptions")



@_attrs_define
class AutoOptions:
    """ Those of gauss_newton, for a non-linear space; a linear space takes none. No defaults are given here, as they depend
    on the space: those of gauss_newton apply.

        Attributes:
            tolerance (float | Unset):
            max_evaluations (int | Unset):
            max_seconds (float | Unset):
            restarts (int | Unset):
     """

    tolerance: float | Unset = UNSET
    max_evaluations: int | Unset = UNSET
    max_seconds: float | Unset = UNSET
    restarts: int | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        tolerance = self.tolerance

        max_evaluations = self.max_evaluations

        max_seconds = self.max_seconds

        restarts = self.restarts


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance
        if max_evaluations is not UNSET:
            field_dict["max_evaluations"] = max_evaluations
        if max_seconds is not UNSET:
            field_dict["max_seconds"] = max_seconds
        if restarts is not UNSET:
            field_dict["restarts"] = restarts

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        tolerance = d.pop("tolerance", UNSET)

        max_evaluations = d.pop("max_evaluations", UNSET)

        max_seconds = d.pop("max_seconds", UNSET)

        restarts = d.pop("restarts", UNSET)

        auto_options = cls(
            tolerance=tolerance,
            max_evaluations=max_evaluations,
            max_seconds=max_seconds,
            restarts=restarts,
        )

        return auto_options

