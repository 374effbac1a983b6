from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.job_status import check_job_status
from ..models.job_status import JobStatus
from ..types import UNSET, Unset
from typing import cast
from typing import Literal, cast
import datetime

if TYPE_CHECKING:
  from ..models.analysis_result import AnalysisResult
  from ..models.problem import Problem
  from ..models.progress import Progress
  from ..models.submitted_webhook import SubmittedWebhook





T = TypeVar("T", bound="Job")



@_attrs_define
class Job:
    """ 
        Attributes:
            id (str):
            type_ (Literal['analysis']):
            space_id (str):
            status (JobStatus):
            method (str): The method that runs (auto resolved at submission).
            progress (None | Progress):
            result (AnalysisResult | None):
            results (list[AnalysisResult | Problem] | None): A batch job's entries written so far, in input order (null for
                a job over one object, whose answer is `result`). They are written in chunks of about a second of computation
                each, so a crash loses at most the chunk in flight, and a resumed attempt continues after the last chunk
                written. A canceled or failed batch keeps the entries written before it ended.
            error (None | Problem):
            attempts (int):
            enqueued_at (datetime.datetime):
            started_at (datetime.datetime | None):
            finished_at (datetime.datetime | None):
            webhook (SubmittedWebhook | Unset): In the 202 of a submission with a one-off `webhook` only: its endpoint and
                signing secret, shown in this answer only (an idempotent replay of it omits `secret`).
     """

    id: str
    type_: Literal['analysis']
    space_id: str
    status: JobStatus
    method: str
    progress: None | Progress
    result: AnalysisResult | None
    results: list[AnalysisResult | Problem] | None
    error: None | Problem
    attempts: int
    enqueued_at: datetime.datetime
    started_at: datetime.datetime | None
    finished_at: datetime.datetime | None
    webhook: SubmittedWebhook | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.analysis_result import AnalysisResult # noqa: PLC0415
        from ..models.problem import Problem # noqa: PLC0415
        from ..models.progress import Progress # noqa: PLC0415
        from ..models.submitted_webhook import SubmittedWebhook # noqa: PLC0415
        id = self.id

        type_ = self.type_

        space_id = self.space_id

        status: str = self.status

        method = self.method

        progress: dict[str, Any] | None
        if isinstance(self.progress, Progress):
            progress = self.progress.to_dict()
        else:
            progress = self.progress

        result: dict[str, Any] | None
        if isinstance(self.result, AnalysisResult):
            result = self.result.to_dict()
        else:
            result = self.result

        results: list[dict[str, Any]] | None
        if isinstance(self.results, list):
            results = []
            for results_type_0_item_data in self.results:
                results_type_0_item: dict[str, Any]
                if isinstance(results_type_0_item_data, AnalysisResult):
                    results_type_0_item = results_type_0_item_data.to_dict()
                else:
                    results_type_0_item = results_type_0_item_data.to_dict()

                results.append(results_type_0_item)


        else:
            results = self.results

        error: dict[str, Any] | None
        if isinstance(self.error, Problem):
            error = self.error.to_dict()
        else:
            error = self.error

        attempts = self.attempts

        enqueued_at = self.enqueued_at.isoformat()

        started_at: None | str
        if isinstance(self.started_at, datetime.datetime):
            started_at = self.started_at.isoformat()
        else:
            started_at = self.started_at

        finished_at: None | str
        if isinstance(self.finished_at, datetime.datetime):
            finished_at = self.finished_at.isoformat()
        else:
            finished_at = self.finished_at

        webhook: dict[str, Any] | Unset = UNSET
        if not isinstance(self.webhook, Unset):
            webhook = self.webhook.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "id": id,
            "type": type_,
            "space_id": space_id,
            "status": status,
            "method": method,
            "progress": progress,
            "result": result,
            "results": results,
            "error": error,
            "attempts": attempts,
            "enqueued_at": enqueued_at,
            "started_at": started_at,
            "finished_at": finished_at,
        })
        if webhook is not UNSET:
            field_dict["webhook"] = webhook

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.analysis_result import AnalysisResult # noqa: PLC0415
        from ..models.problem import Problem # noqa: PLC0415
        from ..models.progress import Progress # noqa: PLC0415
        from ..models.submitted_webhook import SubmittedWebhook # noqa: PLC0415
        d = dict(src_dict)
        id = d.pop("id")

        type_ = cast(Literal['analysis'] , d.pop("type"))
        if type_ != 'analysis':
            raise ValueError(f"type must match const 'analysis', got '{type_}'")

        space_id = d.pop("space_id")

        status = check_job_status(d.pop("status"))




        method = d.pop("method")

        def _parse_progress(data: object) -> None | Progress:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                progress_type_0 = Progress.from_dict(data)



                return progress_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Progress, data)

        progress = _parse_progress(d.pop("progress"))


        def _parse_result(data: object) -> AnalysisResult | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                result_type_0 = AnalysisResult.from_dict(data)



                return result_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AnalysisResult | None, data)

        result = _parse_result(d.pop("result"))


        def _parse_results(data: object) -> list[AnalysisResult | Problem] | None:
            if data is None:
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                results_type_0 = []
                _results_type_0 = data
                for results_type_0_item_data in (_results_type_0):
                    def _parse_results_type_0_item(data: object) -> AnalysisResult | Problem:
                        try:
                            if not isinstance(data, dict):
                                raise TypeError()
                            componentsschemas_analysis_entry_type_0 = AnalysisResult.from_dict(data)



                            return componentsschemas_analysis_entry_type_0
                        except (TypeError, ValueError, AttributeError, KeyError):
                            pass
                        if not isinstance(data, dict):
                            raise TypeError()
                        componentsschemas_analysis_entry_type_1 = Problem.from_dict(data)



                        return componentsschemas_analysis_entry_type_1

                    results_type_0_item = _parse_results_type_0_item(results_type_0_item_data)

                    results_type_0.append(results_type_0_item)

                return results_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[AnalysisResult | Problem] | None, data)

        results = _parse_results(d.pop("results"))


        def _parse_error(data: object) -> None | Problem:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_0 = Problem.from_dict(data)



                return error_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Problem, data)

        error = _parse_error(d.pop("error"))


        attempts = d.pop("attempts")

        enqueued_at = datetime.datetime.fromisoformat(d.pop("enqueued_at"))




        def _parse_started_at(data: object) -> datetime.datetime | None:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                started_at_type_0 = datetime.datetime.fromisoformat(data)



                return started_at_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(datetime.datetime | None, data)

        started_at = _parse_started_at(d.pop("started_at"))


        def _parse_finished_at(data: object) -> datetime.datetime | None:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                finished_at_type_0 = datetime.datetime.fromisoformat(data)



                return finished_at_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(datetime.datetime | None, data)

        finished_at = _parse_finished_at(d.pop("finished_at"))


        _webhook = d.pop("webhook", UNSET)
        webhook: SubmittedWebhook | Unset
        if isinstance(_webhook,  Unset):
            webhook = UNSET
        else:
            webhook = SubmittedWebhook.from_dict(_webhook)




        job = cls(
            id=id,
            type_=type_,
            space_id=space_id,
            status=status,
            method=method,
            progress=progress,
            result=result,
            results=results,
            error=error,
            attempts=attempts,
            enqueued_at=enqueued_at,
            started_at=started_at,
            finished_at=finished_at,
            webhook=webhook,
        )


        job.additional_properties = d
        return job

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
