from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.frame import Frame





T = TypeVar("T", bound="Animation")



@_attrs_define
class Animation:
    """ 
        Attributes:
            frames (list[Frame]):
            morph_calls (int):
     """

    frames: list[Frame]
    morph_calls: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.frame import Frame # noqa: PLC0415
        frames = []
        for frames_item_data in self.frames:
            frames_item = frames_item_data.to_dict()
            frames.append(frames_item)



        morph_calls = self.morph_calls


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "frames": frames,
            "morph_calls": morph_calls,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.frame import Frame # noqa: PLC0415
        d = dict(src_dict)
        frames = []
        _frames = d.pop("frames")
        for frames_item_data in (_frames):
            frames_item = Frame.from_dict(frames_item_data)



            frames.append(frames_item)


        morph_calls = d.pop("morph_calls")

        animation = cls(
            frames=frames,
            morph_calls=morph_calls,
        )


        animation.additional_properties = d
        return animation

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
