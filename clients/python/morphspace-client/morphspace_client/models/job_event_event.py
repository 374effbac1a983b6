from typing import Literal

JobEventEvent = Literal['end', 'progress']

JOB_EVENT_EVENT_VALUES: set[JobEventEvent] = { 'end', 'progress',  }

def check_job_event_event(value: str) -> JobEventEvent:
    if value in JOB_EVENT_EVENT_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {JOB_EVENT_EVENT_VALUES!r}")
