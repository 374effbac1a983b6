from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.image_object_channels import check_image_object_channels
from ..models.image_object_channels import ImageObjectChannels
from typing import cast






T = TypeVar("T", bound="ImageObject")



@_attrs_define
class ImageObject:
    """ 
        Attributes:
            width (int):
            height (int):
            channels (ImageObjectChannels):
            pixels (list[float]): width x height x channels values, row-major, channels interleaved, nominally 0..1.
     """

    width: int
    height: int
    channels: ImageObjectChannels
    pixels: list[float]





    def to_dict(self) -> dict[str, Any]:
        width = self.width

        height = self.height

        channels: int = self.channels

        pixels = self.pixels




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "width": width,
            "height": height,
            "channels": channels,
            "pixels": pixels,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        width = d.pop("width")

        height = d.pop("height")

        channels = check_image_object_channels(d.pop("channels"))




        pixels = cast(list[float], d.pop("pixels"))


        image_object = cls(
            width=width,
            height=height,
            channels=channels,
            pixels=pixels,
        )

        return image_object

