from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.analysis_result_stopped import AnalysisResultStopped
from ..models.analysis_result_stopped import check_analysis_result_stopped
from typing import cast

if TYPE_CHECKING:
  from ..models.evaluations import Evaluations
  from ..models.phase import Phase





T = TypeVar("T", bound="AnalysisResult")



@_attrs_define
class AnalysisResult:
    """ 
        Attributes:
            weights (list[float]): Within [-1e6, 1e6], the range synthesis accepts: where the method's point lies beyond,
                the point where the line from the centroid to it meets the bound, with `stopped: weight_bound`.
            coordinates (list[float]):
            distance (float): Distance from the object to the synthesis at `weights`.
            method_distance (float): Distance of the method's own final object (before refinement).
            evaluations (Evaluations):
            phases (list[Phase]):
            stopped (AnalysisResultStopped):
            budget_exhausted (bool): Stopped on max_evaluations or max_seconds, not on convergence.
            method (str):
     """

    weights: list[float]
    coordinates: list[float]
    distance: float
    method_distance: float
    evaluations: Evaluations
    phases: list[Phase]
    stopped: AnalysisResultStopped
    budget_exhausted: bool
    method: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        from ..models.phase import Phase # noqa: PLC0415
        weights = self.weights



        coordinates = self.coordinates



        distance = self.distance

        method_distance = self.method_distance

        evaluations = self.evaluations.to_dict()

        phases = []
        for phases_item_data in self.phases:
            phases_item = phases_item_data.to_dict()
            phases.append(phases_item)



        stopped: str = self.stopped

        budget_exhausted = self.budget_exhausted

        method = self.method


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "weights": weights,
            "coordinates": coordinates,
            "distance": distance,
            "method_distance": method_distance,
            "evaluations": evaluations,
            "phases": phases,
            "stopped": stopped,
            "budget_exhausted": budget_exhausted,
            "method": method,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        from ..models.phase import Phase # noqa: PLC0415
        d = dict(src_dict)
        weights = cast(list[float], d.pop("weights"))


        coordinates = cast(list[float], d.pop("coordinates"))


        distance = d.pop("distance")

        method_distance = d.pop("method_distance")

        evaluations = Evaluations.from_dict(d.pop("evaluations"))




        phases = []
        _phases = d.pop("phases")
        for phases_item_data in (_phases):
            phases_item = Phase.from_dict(phases_item_data)



            phases.append(phases_item)


        stopped = check_analysis_result_stopped(d.pop("stopped"))




        budget_exhausted = d.pop("budget_exhausted")

        method = d.pop("method")

        analysis_result = cls(
            weights=weights,
            coordinates=coordinates,
            distance=distance,
            method_distance=method_distance,
            evaluations=evaluations,
            phases=phases,
            stopped=stopped,
            budget_exhausted=budget_exhausted,
            method=method,
        )


        analysis_result.additional_properties = d
        return analysis_result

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
