from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.problem_code import check_problem_code
from ..models.problem_code import ProblemCode
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Problem")



@_attrs_define
class Problem:
    """ 
        Attributes:
            type_ (str):
            title (str):
            status (int):
            detail (str):
            code (ProblemCode): Stable machine-readable error code; each has one HTTP status: bad_request 400,
                malformed_json 400, unauthorized 401, space_quota_exceeded 403, webhook_quota_exceeded 403, not_found 404,
                route_not_found 404, method_not_allowed 405, not_acceptable 406, canceled 409, space_deleted 409, job_finished
                409, request_in_progress 409, payload_too_large 413, too_many_values 413, too_much_memory 413,
                unsupported_media_type 415, invalid_body 422, invalid_field 422, idempotency_key_reused 422,
                method_not_applicable 422, morph_failed 422, non_finite_result 422, use_jobs 422, computation_too_long 422,
                rate_limited 429, queue_full 429, internal 500, storage_unavailable 503, request_timeout 503, compute_busy 503.
            field (str | Unset): The offending input, such as bases[3].values.
     """

    type_: str
    title: str
    status: int
    detail: str
    code: ProblemCode
    field: str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        type_ = self.type_

        title = self.title

        status = self.status

        detail = self.detail

        code: str = self.code

        field = self.field


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "type": type_,
            "title": title,
            "status": status,
            "detail": detail,
            "code": code,
        })
        if field is not UNSET:
            field_dict["field"] = field

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        type_ = d.pop("type")

        title = d.pop("title")

        status = d.pop("status")

        detail = d.pop("detail")

        code = check_problem_code(d.pop("code"))




        field = d.pop("field", UNSET)

        problem = cls(
            type_=type_,
            title=title,
            status=status,
            detail=detail,
            code=code,
            field=field,
        )


        problem.additional_properties = d
        return problem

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
