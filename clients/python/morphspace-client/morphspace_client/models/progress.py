from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.evaluations import Evaluations





T = TypeVar("T", bound="Progress")



@_attrs_define
class Progress:
    """ 
        Attributes:
            phase (None | str): The phase running: the method (linear_start for gauss_newton), refine, or restart
                (gauss_newton).
            evaluations (Evaluations):
            best_distance (float | None):
            best_weights (list[float] | None):
            step (int): Cycle, sweep, annealing step or axis.
            temperature (float | None): Annealing's kT.
            done (int | Unset): A batch job's entries written (phase batch; evaluations count this attempt's).
            total (int | Unset): A batch job's objects.
     """

    phase: None | str
    evaluations: Evaluations
    best_distance: float | None
    best_weights: list[float] | None
    step: int
    temperature: float | None
    done: int | Unset = UNSET
    total: int | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        phase: None | str
        phase = self.phase

        evaluations = self.evaluations.to_dict()

        best_distance: float | None
        best_distance = self.best_distance

        best_weights: list[float] | None
        if isinstance(self.best_weights, list):
            best_weights = self.best_weights


        else:
            best_weights = self.best_weights

        step = self.step

        temperature: float | None
        temperature = self.temperature

        done = self.done

        total = self.total


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "phase": phase,
            "evaluations": evaluations,
            "best_distance": best_distance,
            "best_weights": best_weights,
            "step": step,
            "temperature": temperature,
        })
        if done is not UNSET:
            field_dict["done"] = done
        if total is not UNSET:
            field_dict["total"] = total

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        d = dict(src_dict)
        def _parse_phase(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        phase = _parse_phase(d.pop("phase"))


        evaluations = Evaluations.from_dict(d.pop("evaluations"))




        def _parse_best_distance(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        best_distance = _parse_best_distance(d.pop("best_distance"))


        def _parse_best_weights(data: object) -> list[float] | None:
            if data is None:
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                best_weights_type_0 = cast(list[float], data)

                return best_weights_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None, data)

        best_weights = _parse_best_weights(d.pop("best_weights"))


        step = d.pop("step")

        def _parse_temperature(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        temperature = _parse_temperature(d.pop("temperature"))


        done = d.pop("done", UNSET)

        total = d.pop("total", UNSET)

        progress = cls(
            phase=phase,
            evaluations=evaluations,
            best_distance=best_distance,
            best_weights=best_weights,
            step=step,
            temperature=temperature,
            done=done,
            total=total,
        )


        progress.additional_properties = d
        return progress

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
