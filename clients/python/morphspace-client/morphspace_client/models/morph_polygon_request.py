from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.polygon_morph import check_polygon_morph
from ..models.polygon_morph import PolygonMorph
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast

if TYPE_CHECKING:
  from ..models.polygon_object import PolygonObject





T = TypeVar("T", bound="MorphPolygonRequest")



@_attrs_define
class MorphPolygonRequest:
    """ 
        Attributes:
            kind (Literal['polygon']):
            a (PolygonObject):
            b (PolygonObject):
            t (float):
            morph (None | PolygonMorph | Unset):  Default: 'linear'.
     """

    kind: Literal['polygon']
    a: PolygonObject
    b: PolygonObject
    t: float
    morph: None | PolygonMorph | Unset = 'linear'





    def to_dict(self) -> dict[str, Any]:
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        kind = self.kind

        a = self.a.to_dict()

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
        from ..models.polygon_object import PolygonObject # noqa: PLC0415
        d = dict(src_dict)
        kind = cast(Literal['polygon'] , d.pop("kind"))
        if kind != 'polygon':
            raise ValueError(f"kind must match const 'polygon', got '{kind}'")

        a = PolygonObject.from_dict(d.pop("a"))




        b = PolygonObject.from_dict(d.pop("b"))




        t = d.pop("t")

        def _parse_morph(data: object) -> None | PolygonMorph | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                morph_type_0 = check_polygon_morph(data)



                return morph_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PolygonMorph | Unset, data)

        morph = _parse_morph(d.pop("morph", UNSET))


        morph_polygon_request = cls(
            kind=kind,
            a=a,
            b=b,
            t=t,
            morph=morph,
        )

        return morph_polygon_request

