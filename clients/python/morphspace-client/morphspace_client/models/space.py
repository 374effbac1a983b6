from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.align import Align
from ..models.align import check_align
from ..models.kind import check_kind
from ..models.kind import Kind
from typing import cast
import datetime

if TYPE_CHECKING:
  from ..models.alignment import Alignment
  from ..models.quality import Quality





T = TypeVar("T", bound="Space")



@_attrs_define
class Space:
    """ 
        Attributes:
            id (str):
            name (None | str):
            kind (Kind):
            morph (str):
            distance (str):
            base_count (int):
            dimension (int):
            object_size (int):
            linear (bool):
            quality (Quality):
            align (Align): none, or pca: each polygon or mesh base moved to its centroid and principal axes (seed 5.6).
            alignment (list[Alignment] | None):
            created_at (datetime.datetime):
     """

    id: str
    name: None | str
    kind: Kind
    morph: str
    distance: str
    base_count: int
    dimension: int
    object_size: int
    linear: bool
    quality: Quality
    align: Align
    alignment: list[Alignment] | None
    created_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.alignment import Alignment # noqa: PLC0415
        from ..models.quality import Quality # noqa: PLC0415
        id = self.id

        name: None | str
        name = self.name

        kind: str = self.kind

        morph = self.morph

        distance = self.distance

        base_count = self.base_count

        dimension = self.dimension

        object_size = self.object_size

        linear = self.linear

        quality = self.quality.to_dict()

        align: str = self.align

        alignment: list[dict[str, Any]] | None
        if isinstance(self.alignment, list):
            alignment = []
            for alignment_type_0_item_data in self.alignment:
                alignment_type_0_item = alignment_type_0_item_data.to_dict()
                alignment.append(alignment_type_0_item)


        else:
            alignment = self.alignment

        created_at = self.created_at.isoformat()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "id": id,
            "name": name,
            "kind": kind,
            "morph": morph,
            "distance": distance,
            "base_count": base_count,
            "dimension": dimension,
            "object_size": object_size,
            "linear": linear,
            "quality": quality,
            "align": align,
            "alignment": alignment,
            "created_at": created_at,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.alignment import Alignment # noqa: PLC0415
        from ..models.quality import Quality # noqa: PLC0415
        d = dict(src_dict)
        id = d.pop("id")

        def _parse_name(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        name = _parse_name(d.pop("name"))


        kind = check_kind(d.pop("kind"))




        morph = d.pop("morph")

        distance = d.pop("distance")

        base_count = d.pop("base_count")

        dimension = d.pop("dimension")

        object_size = d.pop("object_size")

        linear = d.pop("linear")

        quality = Quality.from_dict(d.pop("quality"))




        align = check_align(d.pop("align"))




        def _parse_alignment(data: object) -> list[Alignment] | None:
            if data is None:
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                alignment_type_0 = []
                _alignment_type_0 = data
                for alignment_type_0_item_data in (_alignment_type_0):
                    alignment_type_0_item = Alignment.from_dict(alignment_type_0_item_data)



                    alignment_type_0.append(alignment_type_0_item)

                return alignment_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[Alignment] | None, data)

        alignment = _parse_alignment(d.pop("alignment"))


        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))




        space = cls(
            id=id,
            name=name,
            kind=kind,
            morph=morph,
            distance=distance,
            base_count=base_count,
            dimension=dimension,
            object_size=object_size,
            linear=linear,
            quality=quality,
            align=align,
            alignment=alignment,
            created_at=created_at,
        )


        space.additional_properties = d
        return space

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
