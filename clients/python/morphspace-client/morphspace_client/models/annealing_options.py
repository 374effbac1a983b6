from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="AnnealingOptions")



@_attrs_define
class AnnealingOptions:
    """ 
        Attributes:
            tolerance (float | Unset):  Default: 1e-08.
            max_evaluations (int | Unset):  Default: 200000.
            max_seconds (float | Unset): Default 600, or --max-job-seconds where that is lower; beyond --max-job-seconds is
                a 422.
            refine (bool | Unset):  Default: True.
            initial_temperature (float | Unset): Default a tenth of the first approximation's distance.
            cooling (float | Unset):  Default: 0.995.
            seed (int | Unset):  Default: 0.
            range_ (list[float] | Unset): The box [lo, hi] each weight is drawn from.
     """

    tolerance: float | Unset = 1e-08
    max_evaluations: int | Unset = 200000
    max_seconds: float | Unset = UNSET
    refine: bool | Unset = True
    initial_temperature: float | Unset = UNSET
    cooling: float | Unset = 0.995
    seed: int | Unset = 0
    range_: list[float] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        tolerance = self.tolerance

        max_evaluations = self.max_evaluations

        max_seconds = self.max_seconds

        refine = self.refine

        initial_temperature = self.initial_temperature

        cooling = self.cooling

        seed = self.seed

        range_: list[float] | Unset = UNSET
        if not isinstance(self.range_, Unset):
            range_ = self.range_




        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance
        if max_evaluations is not UNSET:
            field_dict["max_evaluations"] = max_evaluations
        if max_seconds is not UNSET:
            field_dict["max_seconds"] = max_seconds
        if refine is not UNSET:
            field_dict["refine"] = refine
        if initial_temperature is not UNSET:
            field_dict["initial_temperature"] = initial_temperature
        if cooling is not UNSET:
            field_dict["cooling"] = cooling
        if seed is not UNSET:
            field_dict["seed"] = seed
        if range_ is not UNSET:
            field_dict["range"] = range_

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        tolerance = d.pop("tolerance", UNSET)

        max_evaluations = d.pop("max_evaluations", UNSET)

        max_seconds = d.pop("max_seconds", UNSET)

        refine = d.pop("refine", UNSET)

        initial_temperature = d.pop("initial_temperature", UNSET)

        cooling = d.pop("cooling", UNSET)

        seed = d.pop("seed", UNSET)

        range_ = cast(list[float], d.pop("range", UNSET))


        annealing_options = cls(
            tolerance=tolerance,
            max_evaluations=max_evaluations,
            max_seconds=max_seconds,
            refine=refine,
            initial_temperature=initial_temperature,
            cooling=cooling,
            seed=seed,
            range_=range_,
        )

        return annealing_options

