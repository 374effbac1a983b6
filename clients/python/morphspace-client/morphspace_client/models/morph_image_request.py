from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.image_morph import check_image_morph
from ..models.image_morph import ImageMorph
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.image_object import ImageObject
  from ..models.png_image import PngImage





T = TypeVar("T", bound="MorphImageRequest")



@_attrs_define
class MorphImageRequest:
    """ 
        Attributes:
            kind (Literal['image']):
            a (ImageObject | PngImage):
            b (ImageObject | PngImage):
            t (float):
            morph (ImageMorph | None | Unset):  Default: 'linear'.
     """

    kind: Literal['image']
    a: ImageObject | PngImage
    b: ImageObject | PngImage
    t: float
    morph: ImageMorph | None | Unset = 'linear'





    def to_dict(self) -> dict[str, Any]:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        kind = self.kind

        a: dict[str, Any]
        if isinstance(self.a, ImageObject):
            a = self.a.to_dict()
        else:
            a = self.a.to_dict()


        b: dict[str, Any]
        if isinstance(self.b, ImageObject):
            b = self.b.to_dict()
        else:
            b = self.b.to_dict()


        t = self.t

        morph: None | str | Unset
        if isinstance(self.morph, Unset):
            morph = UNSET
        elif isinstance(self.morph, str):
            morph = self.morph
        else:
            morph = self.morph


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
            "a": a,
            "b": b,
            "t": t,
        })
        if morph is not UNSET:
            field_dict["morph"] = morph

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        d = dict(src_dict)
        kind = cast(Literal['image'] , d.pop("kind"))
        if kind != 'image':
            raise ValueError(f"kind must match const 'image', got '{kind}'")

        def _parse_a(data: object) -> ImageObject | PngImage:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                a_type_0 = ImageObject.from_dict(data)



                return a_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            a_type_1 = PngImage.from_dict(data)



            return a_type_1

        a = _parse_a(d.pop("a"))


        def _parse_b(data: object) -> ImageObject | PngImage:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                b_type_0 = ImageObject.from_dict(data)



                return b_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            b_type_1 = PngImage.from_dict(data)



            return b_type_1

        b = _parse_b(d.pop("b"))


        t = d.pop("t")

        def _parse_morph(data: object) -> ImageMorph | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                morph_type_0 = check_image_morph(data)



                return morph_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(ImageMorph | None | Unset, data)

        morph = _parse_morph(d.pop("morph", UNSET))


        morph_image_request = cls(
            kind=kind,
            a=a,
            b=b,
            t=t,
            morph=morph,
        )

        return morph_image_request

