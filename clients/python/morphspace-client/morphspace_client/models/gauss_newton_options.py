from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset






T = TypeVar("T", bound="GaussNewtonOptions")



@_attrs_define
class GaussNewtonOptions:
    """ 
        Attributes:
            tolerance (float | Unset):  Default: 1e-08.
            max_evaluations (int | Unset):  Default: 200000.
            max_seconds (float | Unset): Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is
                a 422.
            restarts (int | Unset): Restarts at most when refine ends above 1e-8 of the target's size, from the two closest
                bases, then from the end of a cyclic search (a phase cyclic), then from the other bases; 0 for data known to lie
                off the space. Default: 2.
     """

    tolerance: float | Unset = 1e-08
    max_evaluations: int | Unset = 200000
    max_seconds: float | Unset = UNSET
    restarts: int | Unset = 2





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

        gauss_newton_options = cls(
            tolerance=tolerance,
            max_evaluations=max_evaluations,
            max_seconds=max_seconds,
            restarts=restarts,
        )

        return gauss_newton_options

