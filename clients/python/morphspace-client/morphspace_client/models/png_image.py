from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="PngImage")



@_attrs_define
class PngImage:
    """ 
        Attributes:
            png (str): Base64 PNG; grey is 1 channel, RGB 3, with alpha 4.
     """

    png: str





    def to_dict(self) -> dict[str, Any]:
        png = self.png


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "png": png,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        png = d.pop("png")

        png_image = cls(
            png=png,
        )

        return png_image

