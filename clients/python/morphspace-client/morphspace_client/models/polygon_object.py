from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="PolygonObject")



@_attrs_define
class PolygonObject:
    """ 
        Attributes:
            points (list[list[float]]):
     """

    points: list[list[float]]





    def to_dict(self) -> dict[str, Any]:
        points = []
        for points_item_data in self.points:
            points_item = points_item_data


            points.append(points_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "points": points,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        points = []
        _points = d.pop("points")
        for points_item_data in (_points):
            points_item = cast(list[float], points_item_data)

            points.append(points_item)


        polygon_object = cls(
            points=points,
        )

        return polygon_object

