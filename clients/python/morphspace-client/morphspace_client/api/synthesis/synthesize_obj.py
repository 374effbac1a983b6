from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.problem import Problem
from ...models.synthesize_request import SynthesizeRequest
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: SynthesizeRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/spaces/{id}/synthesize/obj".format(id=quote(str(id), safe=""),),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | str | None:
    if response.status_code == 200:
        response_200 = response.text
        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 406:
        response_406 = Problem.from_dict(response.json())



        return response_406

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())



        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())



        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())



        return response_422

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | str]:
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
    body: SynthesizeRequest,

) -> Response[Problem | str]:
    """ The object at given weights or coordinates as Wavefront OBJ (mesh spaces; others answer 422 naming
    format).

     One point only (a batch of `points` is a 422); an `Accept` that does not admit model/obj is a 406.

    Args:
        id (str):
        body (SynthesizeRequest): Exactly one of weights (n, summing to 1), coordinates (n - 1, B0
            as zero) or modes (coefficients in standard deviations along the principal modes of
            getModes, as scalismo's and menpo's models take them: the point whose weights are the
            mean's 1/n each plus c_k times each mode's; for a linear space the object is mean + sum
            c_k sd_k direction_k; fewer coefficients than modes leave the rest at 0), or points, a
            batch of 1 to 4096 such points answered as SynthesisBatch (JSON only; errors name
            points[i].weights). In request bodies an optional field given as null means the field is
            absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | str]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: SynthesizeRequest,

) -> Problem | str | None:
    """ The object at given weights or coordinates as Wavefront OBJ (mesh spaces; others answer 422 naming
    format).

     One point only (a batch of `points` is a 422); an `Accept` that does not admit model/obj is a 406.

    Args:
        id (str):
        body (SynthesizeRequest): Exactly one of weights (n, summing to 1), coordinates (n - 1, B0
            as zero) or modes (coefficients in standard deviations along the principal modes of
            getModes, as scalismo's and menpo's models take them: the point whose weights are the
            mean's 1/n each plus c_k times each mode's; for a linear space the object is mean + sum
            c_k sd_k direction_k; fewer coefficients than modes leave the rest at 0), or points, a
            batch of 1 to 4096 such points answered as SynthesisBatch (JSON only; errors name
            points[i].weights). In request bodies an optional field given as null means the field is
            absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | str
     """


    return sync_detailed(
        id=id,
client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: SynthesizeRequest,

) -> Response[Problem | str]:
    """ The object at given weights or coordinates as Wavefront OBJ (mesh spaces; others answer 422 naming
    format).

     One point only (a batch of `points` is a 422); an `Accept` that does not admit model/obj is a 406.

    Args:
        id (str):
        body (SynthesizeRequest): Exactly one of weights (n, summing to 1), coordinates (n - 1, B0
            as zero) or modes (coefficients in standard deviations along the principal modes of
            getModes, as scalismo's and menpo's models take them: the point whose weights are the
            mean's 1/n each plus c_k times each mode's; for a linear space the object is mean + sum
            c_k sd_k direction_k; fewer coefficients than modes leave the rest at 0), or points, a
            batch of 1 to 4096 such points answered as SynthesisBatch (JSON only; errors name
            points[i].weights). In request bodies an optional field given as null means the field is
            absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | str]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: SynthesizeRequest,

) -> Problem | str | None:
    """ The object at given weights or coordinates as Wavefront OBJ (mesh spaces; others answer 422 naming
    format).

     One point only (a batch of `points` is a 422); an `Accept` that does not admit model/obj is a 406.

    Args:
        id (str):
        body (SynthesizeRequest): Exactly one of weights (n, summing to 1), coordinates (n - 1, B0
            as zero) or modes (coefficients in standard deviations along the principal modes of
            getModes, as scalismo's and menpo's models take them: the point whose weights are the
            mean's 1/n each plus c_k times each mode's; for a linear space the object is mean + sum
            c_k sd_k direction_k; fewer coefficients than modes leave the rest at 0), or points, a
            batch of 1 to 4096 such points answered as SynthesisBatch (JSON only; errors name
            points[i].weights). In request bodies an optional field given as null means the field is
            absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | str
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,

    )).parsed
