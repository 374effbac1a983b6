from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.evaluations import Evaluations





T = TypeVar("T", bound="Phase")



@_attrs_define
class Phase:
    """ 
        Attributes:
            name (str):
            evaluations (Evaluations):
            distance (float | None):
            steps (int):
     """

    name: str
    evaluations: Evaluations
    distance: float | None
    steps: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        name = self.name

        evaluations = self.evaluations.to_dict()

        distance: float | None
        distance = self.distance

        steps = self.steps


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "name": name,
            "evaluations": evaluations,
            "distance": distance,
            "steps": steps,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.evaluations import Evaluations # noqa: PLC0415
        d = dict(src_dict)
        name = d.pop("name")

        evaluations = Evaluations.from_dict(d.pop("evaluations"))




        def _parse_distance(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        distance = _parse_distance(d.pop("distance"))


        steps = d.pop("steps")

        phase = cls(
            name=name,
            evaluations=evaluations,
            distance=distance,
            steps=steps,
        )


        phase.additional_properties = d
        return phase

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
