from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.synthesis_point import SynthesisPoint





T = TypeVar("T", bound="SynthesizeRequest")



@_attrs_define
class SynthesizeRequest:
    """ Exactly one of weights (n, summing to 1), coordinates (n - 1, B0 as zero) or modes (coefficients in standard
    deviations along the principal modes of getModes, as scalismo's and menpo's models take them: the point whose
    weights are the mean's 1/n each plus c_k times each mode's; for a linear space the object is mean + sum c_k sd_k
    direction_k; fewer coefficients than modes leave the rest at 0), or points, a batch of 1 to 4096 such points
    answered as SynthesisBatch (JSON only; errors name points[i].weights). In request bodies an optional field given as
    null means the field is absent.

        Attributes:
            weights (list[float] | None | Unset):
            coordinates (list[float] | None | Unset):
            modes (list[float] | None | Unset):
            points (list[SynthesisPoint] | None | Unset):
     """

    weights: list[float] | None | Unset = UNSET
    coordinates: list[float] | None | Unset = UNSET
    modes: list[float] | None | Unset = UNSET
    points: list[SynthesisPoint] | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.synthesis_point import SynthesisPoint # noqa: PLC0415
        weights: list[float] | None | Unset
        if isinstance(self.weights, Unset):
            weights = UNSET
        elif isinstance(self.weights, list):
            weights = self.weights


        else:
            weights = self.weights

        coordinates: list[float] | None | Unset
        if isinstance(self.coordinates, Unset):
            coordinates = UNSET
        elif isinstance(self.coordinates, list):
            coordinates = self.coordinates


        else:
            coordinates = self.coordinates

        modes: list[float] | None | Unset
        if isinstance(self.modes, Unset):
            modes = UNSET
        elif isinstance(self.modes, list):
            modes = self.modes


        else:
            modes = self.modes

        points: list[dict[str, Any]] | None | Unset
        if isinstance(self.points, Unset):
            points = UNSET
        elif isinstance(self.points, list):
            points = []
            for points_type_0_item_data in self.points:
                points_type_0_item = points_type_0_item_data.to_dict()
                points.append(points_type_0_item)


        else:
            points = self.points


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if weights is not UNSET:
            field_dict["weights"] = weights
        if coordinates is not UNSET:
            field_dict["coordinates"] = coordinates
        if modes is not UNSET:
            field_dict["modes"] = modes
        if points is not UNSET:
            field_dict["points"] = points

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.synthesis_point import SynthesisPoint # noqa: PLC0415
        d = dict(src_dict)
        def _parse_weights(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                weights_type_0 = cast(list[float], data)

                return weights_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        weights = _parse_weights(d.pop("weights", UNSET))


        def _parse_coordinates(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                coordinates_type_0 = cast(list[float], data)

                return coordinates_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        coordinates = _parse_coordinates(d.pop("coordinates", UNSET))


        def _parse_modes(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                modes_type_0 = cast(list[float], data)

                return modes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        modes = _parse_modes(d.pop("modes", UNSET))


        def _parse_points(data: object) -> list[SynthesisPoint] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                points_type_0 = []
                _points_type_0 = data
                for points_type_0_item_data in (_points_type_0):
                    points_type_0_item = SynthesisPoint.from_dict(points_type_0_item_data)



                    points_type_0.append(points_type_0_item)

                return points_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[SynthesisPoint] | None | Unset, data)

        points = _parse_points(d.pop("points", UNSET))


        synthesize_request = cls(
            weights=weights,
            coordinates=coordinates,
            modes=modes,
            points=points,
        )

        return synthesize_request

