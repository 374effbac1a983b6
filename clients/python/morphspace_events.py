"""Server-sent events of a morphspace job, as they come.

The generated client (morphspace-client, rewritten by clients/regenerate.sh)
reads `/v1/jobs/{id}/events` as one text body once the stream ends; this
module, beside it and not generated, iterates the events while the job runs:

    from morphspace_client import Client
    from morphspace_events import job_events

    for event in job_events(client, job_id):
        print(event.event, event.job.status, event.job.progress)

Each event is a `JobEvent`: its name (`progress` or `end`), its id where the
server sends one, and its data parsed as the generated `Job` model. The
iterator ends after the `end` event (the finished job with its results).
Comments (the server's keep-alives) are skipped; a line is decoded as the
SSE specification says (`field: value`, one leading space dropped, `data`
lines joined by newlines).
"""

import json
from dataclasses import dataclass
from typing import Iterator, Optional

from morphspace_client import AuthenticatedClient, Client
from morphspace_client.models import Job


@dataclass
class JobEvent:
    event: str
    job: Job
    id: Optional[str] = None


def _events(lines: Iterator[str]) -> Iterator[tuple[str, str, Optional[str]]]:
    name, data, ident = "message", [], None
    for line in lines:
        if line == "":
            if data:
                yield name, "\n".join(data), ident
            name, data, ident = "message", [], None
            continue
        if line.startswith(":"):
            continue
        field, _, value = line.partition(":")
        value = value[1:] if value.startswith(" ") else value
        if field == "event":
            name = value
        elif field == "data":
            data.append(value)
        elif field == "id":
            ident = value
    if data:
        yield name, "\n".join(data), ident


def job_events(client: Client | AuthenticatedClient, job_id: str, timeout: float = 300.0) -> Iterator[JobEvent]:
    """The job's events as the server sends them, up to and including `end`."""
    http = client.get_httpx_client()
    with http.stream("GET", f"/v1/jobs/{job_id}/events", headers={"accept": "text/event-stream"},
                     timeout=timeout) as r:
        r.raise_for_status()
        for name, data, ident in _events(r.iter_lines()):
            yield JobEvent(event=name, job=Job.from_dict(json.loads(data)), id=ident)
            if name == "end":
                return
