from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.job_status import check_job_status
from ..models.job_status import JobStatus
from typing import cast
import datetime






T = TypeVar("T", bound="WebhookEventData")



@_attrs_define
class WebhookEventData:
    """ 
        Attributes:
            id (str): The job; GET /v1/jobs/{id} for its result.
            space_id (str):
            status (JobStatus):
            method (str):
            finished_at (datetime.datetime):
     """

    id: str
    space_id: str
    status: JobStatus
    method: str
    finished_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        id = self.id

        space_id = self.space_id

        status: str = self.status

        method = self.method

        finished_at = self.finished_at.isoformat()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "id": id,
            "space_id": space_id,
            "status": status,
            "method": method,
            "finished_at": finished_at,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        id = d.pop("id")

        space_id = d.pop("space_id")

        status = check_job_status(d.pop("status"))




        method = d.pop("method")

        finished_at = datetime.datetime.fromisoformat(d.pop("finished_at"))




        webhook_event_data = cls(
            id=id,
            space_id=space_id,
            status=status,
            method=method,
            finished_at=finished_at,
        )


        webhook_event_data.additional_properties = d
        return webhook_event_data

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
