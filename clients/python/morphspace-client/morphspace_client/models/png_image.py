from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="PngImage")



@_attrs_define
class PngImage:
    """ 
        Attributes:
            png (str): Base64 PNG; grey is 1 channel, RGB 3, with alpha 4.
            landmarks (list[list[float]] | Unset): Points [x, y] in pixel units: the image spans [0, width] x [0, height], y
                down, and pixel (i, j) has its centre at (i + 0.5, j + 0.5). Every image of a space has the same number, in the
                same order. The warp morphs move them; other morphs interpolate them as values, and distances count them like
                pixels. A synthesised image carries its landmarks, which may lie outside the image when extrapolated; an object
                sent in must have them inside.
     """

    png: str
    landmarks: list[list[float]] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        png = self.png

        landmarks: list[list[float]] | Unset = UNSET
        if not isinstance(self.landmarks, Unset):
            landmarks = []
            for componentsschemas_landmarks_item_data in self.landmarks:
                componentsschemas_landmarks_item = componentsschemas_landmarks_item_data


                landmarks.append(componentsschemas_landmarks_item)




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "png": png,
        })
        if landmarks is not UNSET:
            field_dict["landmarks"] = landmarks

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        png = d.pop("png")

        _landmarks = d.pop("landmarks", UNSET)
        landmarks: list[list[float]] | Unset = UNSET
        if _landmarks is not UNSET:
            landmarks = []
            for componentsschemas_landmarks_item_data in _landmarks:
                componentsschemas_landmarks_item = cast(list[float], componentsschemas_landmarks_item_data)

                landmarks.append(componentsschemas_landmarks_item)


        png_image = cls(
            png=png,
            landmarks=landmarks,
        )

        return png_image

