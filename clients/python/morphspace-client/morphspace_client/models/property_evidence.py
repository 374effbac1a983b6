from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.property_evidence_parameters import PropertyEvidenceParameters
  from ..models.sampled_base import SampledBase
  from ..models.sampled_synthesis import SampledSynthesis





T = TypeVar("T", bound="PropertyEvidence")



@_attrs_define
class PropertyEvidence:
    """ The sample with the largest residual. identity: d(m(A,B,0), A) and d(m(A,B,1), B). linearity x, y, z: m(m(A,B,x),
    m(A,B,y), z) against m(A, B, x + z(y - x)). distributivity x, z: m(m(A,B,x), m(A,C,x), z) against m(A, m(B,C,z), x).
    compositionability tau, s, side: the distance from the line of (A, B) to m(A,C',s) (side 0) or m(C',B,s) (side 1),
    C' = m(A,B,tau).

        Attributes:
            sample (int):
            a (SampledBase | SampledSynthesis): A base by index, or the synthesis at weights drawn in the simplex.
            b (SampledBase | SampledSynthesis): A base by index, or the synthesis at weights drawn in the simplex.
            c (SampledBase | SampledSynthesis): A base by index, or the synthesis at weights drawn in the simplex.
            parameters (PropertyEvidenceParameters):
     """

    sample: int
    a: SampledBase | SampledSynthesis
    b: SampledBase | SampledSynthesis
    c: SampledBase | SampledSynthesis
    parameters: PropertyEvidenceParameters
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.property_evidence_parameters import PropertyEvidenceParameters # noqa: PLC0415
        from ..models.sampled_base import SampledBase # noqa: PLC0415
        from ..models.sampled_synthesis import SampledSynthesis # noqa: PLC0415
        sample = self.sample

        a: dict[str, Any]
        if isinstance(self.a, SampledBase):
            a = self.a.to_dict()
        else:
            a = self.a.to_dict()


        b: dict[str, Any]
        if isinstance(self.b, SampledBase):
            b = self.b.to_dict()
        else:
            b = self.b.to_dict()


        c: dict[str, Any]
        if isinstance(self.c, SampledBase):
            c = self.c.to_dict()
        else:
            c = self.c.to_dict()


        parameters = self.parameters.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "sample": sample,
            "a": a,
            "b": b,
            "c": c,
            "parameters": parameters,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.property_evidence_parameters import PropertyEvidenceParameters # noqa: PLC0415
        from ..models.sampled_base import SampledBase # noqa: PLC0415
        from ..models.sampled_synthesis import SampledSynthesis # noqa: PLC0415
        d = dict(src_dict)
        sample = d.pop("sample")

        def _parse_a(data: object) -> SampledBase | SampledSynthesis:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sampled_object_type_0 = SampledBase.from_dict(data)



                return componentsschemas_sampled_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_sampled_object_type_1 = SampledSynthesis.from_dict(data)



            return componentsschemas_sampled_object_type_1

        a = _parse_a(d.pop("a"))


        def _parse_b(data: object) -> SampledBase | SampledSynthesis:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sampled_object_type_0 = SampledBase.from_dict(data)



                return componentsschemas_sampled_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_sampled_object_type_1 = SampledSynthesis.from_dict(data)



            return componentsschemas_sampled_object_type_1

        b = _parse_b(d.pop("b"))


        def _parse_c(data: object) -> SampledBase | SampledSynthesis:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_sampled_object_type_0 = SampledBase.from_dict(data)



                return componentsschemas_sampled_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_sampled_object_type_1 = SampledSynthesis.from_dict(data)



            return componentsschemas_sampled_object_type_1

        c = _parse_c(d.pop("c"))


        parameters = PropertyEvidenceParameters.from_dict(d.pop("parameters"))




        property_evidence = cls(
            sample=sample,
            a=a,
            b=b,
            c=c,
            parameters=parameters,
        )


        property_evidence.additional_properties = d
        return property_evidence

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
