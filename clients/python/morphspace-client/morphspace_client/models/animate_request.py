from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.interpolation import check_interpolation
from ..models.interpolation import Interpolation
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.keyframe import Keyframe





T = TypeVar("T", bound="AnimateRequest")



@_attrs_define
class AnimateRequest:
    """ 
        Attributes:
            keyframes (list[Keyframe]):
            frames (int | None | Unset):
            fps (float | None | Unset):
            interpolation (Interpolation | None | Unset):  Default: 'catmull_rom'.
     """

    keyframes: list[Keyframe]
    frames: int | None | Unset = UNSET
    fps: float | None | Unset = UNSET
    interpolation: Interpolation | None | Unset = 'catmull_rom'





    def to_dict(self) -> dict[str, Any]:
        from ..models.keyframe import Keyframe # noqa: PLC0415
        keyframes = []
        for keyframes_item_data in self.keyframes:
            keyframes_item = keyframes_item_data.to_dict()
            keyframes.append(keyframes_item)



        frames: int | None | Unset
        if isinstance(self.frames, Unset):
            frames = UNSET
        else:
            frames = self.frames

        fps: float | None | Unset
        if isinstance(self.fps, Unset):
            fps = UNSET
        else:
            fps = self.fps

        interpolation: None | str | Unset
        if isinstance(self.interpolation, Unset):
            interpolation = UNSET
        elif isinstance(self.interpolation, str):
            interpolation = self.interpolation
        else:
            interpolation = self.interpolation


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "keyframes": keyframes,
        })
        if frames is not UNSET:
            field_dict["frames"] = frames
        if fps is not UNSET:
            field_dict["fps"] = fps
        if interpolation is not UNSET:
            field_dict["interpolation"] = interpolation

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.keyframe import Keyframe # noqa: PLC0415
        d = dict(src_dict)
        keyframes = []
        _keyframes = d.pop("keyframes")
        for keyframes_item_data in (_keyframes):
            keyframes_item = Keyframe.from_dict(keyframes_item_data)



            keyframes.append(keyframes_item)


        def _parse_frames(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        frames = _parse_frames(d.pop("frames", UNSET))


        def _parse_fps(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        fps = _parse_fps(d.pop("fps", UNSET))


        def _parse_interpolation(data: object) -> Interpolation | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                interpolation_type_0 = check_interpolation(data)



                return interpolation_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Interpolation | None | Unset, data)

        interpolation = _parse_interpolation(d.pop("interpolation", UNSET))


        animate_request = cls(
            keyframes=keyframes,
            frames=frames,
            fps=fps,
            interpolation=interpolation,
        )

        return animate_request

