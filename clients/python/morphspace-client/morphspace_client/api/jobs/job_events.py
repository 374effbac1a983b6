from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.job_event import JobEvent
from ...models.problem import Problem
from typing import cast



def _get_kwargs(
    id: str,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/jobs/{id}/events".format(id=quote(str(id), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> JobEvent | str | Problem | None:
    if response.status_code == 200:
        def _parse_response_200(data: object) -> JobEvent | str:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                response_200_type_0 = JobEvent.from_dict(data)



                return response_200_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobEvent | str, data)

        response_200 = _parse_response_200(response.text)

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())



        return response_429

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())



        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[JobEvent | str | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> Response[JobEvent | str | Problem]:
    """ Server-sent events of a job's progress, ending with its final state.

     Each `progress` event carries the Job (as JSON) when its status or
    progress changed, with `results` null: a batch's entries come once,
    in the `end` event, which carries the finished Job with all of them,
    after which the stream closes. Progress is written at most every 0.5 s.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobEvent | str | Problem]
     """


    kwargs = _get_kwargs(
        id=id,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> JobEvent | str | Problem | None:
    """ Server-sent events of a job's progress, ending with its final state.

     Each `progress` event carries the Job (as JSON) when its status or
    progress changed, with `results` null: a batch's entries come once,
    in the `end` event, which carries the finished Job with all of them,
    after which the stream closes. Progress is written at most every 0.5 s.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobEvent | str | Problem
     """


    return sync_detailed(
        id=id,
client=client,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> Response[JobEvent | str | Problem]:
    """ Server-sent events of a job's progress, ending with its final state.

     Each `progress` event carries the Job (as JSON) when its status or
    progress changed, with `results` null: a batch's entries come once,
    in the `end` event, which carries the finished Job with all of them,
    after which the stream closes. Progress is written at most every 0.5 s.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[JobEvent | str | Problem]
     """


    kwargs = _get_kwargs(
        id=id,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> JobEvent | str | Problem | None:
    """ Server-sent events of a job's progress, ending with its final state.

     Each `progress` event carries the Job (as JSON) when its status or
    progress changed, with `results` null: a batch's entries come once,
    in the `end` event, which carries the finished Job with all of them,
    after which the stream closes. Progress is written at most every 0.5 s.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        JobEvent | str | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,

    )).parsed
