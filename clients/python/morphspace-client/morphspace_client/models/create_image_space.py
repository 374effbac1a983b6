from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.distance import check_distance
from ..models.distance import Distance
from ..models.image_morph import check_image_morph
from ..models.image_morph import ImageMorph
from ..models.no_align import check_no_align
from ..models.no_align import NoAlign
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.image_object import ImageObject
  from ..models.png_image import PngImage





T = TypeVar("T", bound="CreateImageSpace")



@_attrs_define
class CreateImageSpace:
    """ 
        Attributes:
            kind (Literal['image']):
            bases (list[ImageObject | PngImage]):
            name (None | str | Unset):
            morph (ImageMorph | None | Unset):  Default: 'linear'.
            distance (Distance | None | Unset):  Default: 'l2'.
            align (NoAlign | None | Unset):  Default: 'none'.
     """

    kind: Literal['image']
    bases: list[ImageObject | PngImage]
    name: None | str | Unset = UNSET
    morph: ImageMorph | None | Unset = 'linear'
    distance: Distance | None | Unset = 'l2'
    align: NoAlign | None | Unset = 'none'





    def to_dict(self) -> dict[str, Any]:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        kind = self.kind

        bases = []
        for bases_item_data in self.bases:
            bases_item: dict[str, Any]
            if isinstance(bases_item_data, ImageObject):
                bases_item = bases_item_data.to_dict()
            else:
                bases_item = bases_item_data.to_dict()

            bases.append(bases_item)



        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        morph: None | str | Unset
        if isinstance(self.morph, Unset):
            morph = UNSET
        elif isinstance(self.morph, str):
            morph = self.morph
        else:
            morph = self.morph

        distance: None | str | Unset
        if isinstance(self.distance, Unset):
            distance = UNSET
        elif isinstance(self.distance, str):
            distance = self.distance
        else:
            distance = self.distance

        align: None | str | Unset
        if isinstance(self.align, Unset):
            align = UNSET
        elif isinstance(self.align, str):
            align = self.align
        else:
            align = self.align


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "kind": kind,
            "bases": bases,
        })
        if name is not UNSET:
            field_dict["name"] = name
        if morph is not UNSET:
            field_dict["morph"] = morph
        if distance is not UNSET:
            field_dict["distance"] = distance
        if align is not UNSET:
            field_dict["align"] = align

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.image_object import ImageObject # noqa: PLC0415
        from ..models.png_image import PngImage # noqa: PLC0415
        d = dict(src_dict)
        kind = cast(Literal['image'] , d.pop("kind"))
        if kind != 'image':
            raise ValueError(f"kind must match const 'image', got '{kind}'")

        bases = []
        _bases = d.pop("bases")
        for bases_item_data in (_bases):
            def _parse_bases_item(data: object) -> ImageObject | PngImage:
                try:
                    if not isinstance(data, dict):
                        raise TypeError()
                    bases_item_type_0 = ImageObject.from_dict(data)



                    return bases_item_type_0
                except (TypeError, ValueError, AttributeError, KeyError):
                    pass
                if not isinstance(data, dict):
                    raise TypeError()
                bases_item_type_1 = PngImage.from_dict(data)



                return bases_item_type_1

            bases_item = _parse_bases_item(bases_item_data)

            bases.append(bases_item)


        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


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


        def _parse_distance(data: object) -> Distance | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                distance_type_0 = check_distance(data)



                return distance_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Distance | None | Unset, data)

        distance = _parse_distance(d.pop("distance", UNSET))


        def _parse_align(data: object) -> NoAlign | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                align_type_0 = check_no_align(data)



                return align_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(NoAlign | None | Unset, data)

        align = _parse_align(d.pop("align", UNSET))


        create_image_space = cls(
            kind=kind,
            bases=bases,
            name=name,
            morph=morph,
            distance=distance,
            align=align,
        )

        return create_image_space

