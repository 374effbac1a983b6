from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SynthesisPoint")



@_attrs_define
class SynthesisPoint:
    """ Exactly one of weights, coordinates or modes.

        Attributes:
            weights (list[float] | None | Unset):
            coordinates (list[float] | None | Unset):
            modes (list[float] | None | Unset):
     """

    weights: list[float] | None | Unset = UNSET
    coordinates: list[float] | None | Unset = UNSET
    modes: list[float] | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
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


        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if weights is not UNSET:
            field_dict["weights"] = weights
        if coordinates is not UNSET:
            field_dict["coordinates"] = coordinates
        if modes is not UNSET:
            field_dict["modes"] = modes

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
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


        synthesis_point = cls(
            weights=weights,
            coordinates=coordinates,
            modes=modes,
        )

        return synthesis_point

