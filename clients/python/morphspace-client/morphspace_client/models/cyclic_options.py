from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="CyclicOptions")



@_attrs_define
class CyclicOptions:
    """ 
        Attributes:
            tolerance (float | Unset):  Default: 1e-08.
            max_evaluations (int | Unset):  Default: 200000.
            max_seconds (float | Unset): Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is
                a 422.
            max_cycles (int | Unset):  Default: 5.
            refine (bool | Unset):  Default: True.
     """

    tolerance: float | Unset = 1e-08
    max_evaluations: int | Unset = 200000
    max_seconds: float | Unset = UNSET
    max_cycles: int | Unset = 5
    refine: bool | Unset = True





    def to_dict(self) -> dict[str, Any]:
        tolerance = self.tolerance

        max_evaluations = self.max_evaluations

        max_seconds = self.max_seconds

        max_cycles = self.max_cycles

        refine = self.refine


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance
        if max_evaluations is not UNSET:
            field_dict["max_evaluations"] = max_evaluations
        if max_seconds is not UNSET:
            field_dict["max_seconds"] = max_seconds
        if max_cycles is not UNSET:
            field_dict["max_cycles"] = max_cycles
        if refine is not UNSET:
            field_dict["refine"] = refine

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        tolerance = d.pop("tolerance", UNSET)

        max_evaluations = d.pop("max_evaluations", UNSET)

        max_seconds = d.pop("max_seconds", UNSET)

        max_cycles = d.pop("max_cycles", UNSET)

        refine = d.pop("refine", UNSET)

        cyclic_options = cls(
            tolerance=tolerance,
            max_evaluations=max_evaluations,
            max_seconds=max_seconds,
            max_cycles=max_cycles,
            refine=refine,
        )

        return cyclic_options

