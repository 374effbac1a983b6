from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.job_event_event import check_job_event_event
from ..models.job_event_event import JobEventEvent
from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="JobEvent")



@_attrs_define
class JobEvent:
    """ One server-sent event of a job's stream; `data` is a Job as JSON.

        Attributes:
            data (str):
            event (JobEventEvent | Unset):
            id (str | Unset):
            retry (int | Unset):
     """

    data: str
    event: JobEventEvent | Unset = UNSET
    id: str | Unset = UNSET
    retry: int | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        data = self.data

        event: str | Unset = UNSET
        if not isinstance(self.event, Unset):
            event = self.event


        id = self.id

        retry = self.retry


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "data": data,
        })
        if event is not UNSET:
            field_dict["event"] = event
        if id is not UNSET:
            field_dict["id"] = id
        if retry is not UNSET:
            field_dict["retry"] = retry

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        data = d.pop("data")

        _event = d.pop("event", UNSET)
        event: JobEventEvent | Unset
        if isinstance(_event,  Unset):
            event = UNSET
        else:
            event = check_job_event_event(_event)




        id = d.pop("id", UNSET)

        retry = d.pop("retry", UNSET)

        job_event = cls(
            data=data,
            event=event,
            id=id,
            retry=retry,
        )


        job_event.additional_properties = d
        return job_event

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
