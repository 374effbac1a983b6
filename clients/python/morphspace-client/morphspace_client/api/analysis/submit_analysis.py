from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.annealing_analysis import AnnealingAnalysis
from ...models.auto_analysis import AutoAnalysis
from ...models.cyclic_analysis import CyclicAnalysis
from ...models.gauss_newton_analysis import GaussNewtonAnalysis
from ...models.job import Job
from ...models.least_squares_analysis import LeastSquaresAnalysis
from ...models.problem import Problem
from ...models.projection_analysis import ProjectionAnalysis
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis | LeastSquaresAnalysis | ProjectionAnalysis,
    idempotency_key: str | Unset = UNSET,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key



    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/spaces/{id}/analyses".format(id=quote(str(id), safe=""),),
    }

    
    if isinstance(body, AutoAnalysis):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, LeastSquaresAnalysis):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, ProjectionAnalysis):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, CyclicAnalysis):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, AnnealingAnalysis):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()


    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Job | Problem | None:
    if response.status_code == 202:
        response_202 = Job.from_dict(response.json())



        return response_202

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())



        return response_409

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Job | Problem]:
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
    body: AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis | LeastSquaresAnalysis | ProjectionAnalysis,
    idempotency_key: str | Unset = UNSET,

) -> Response[Job | Problem]:
    """ Enqueue an analysis job for an object of the space's kind.

    Args:
        id (str):
        idempotency_key (str | Unset):
        body (AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis |
            LeastSquaresAnalysis | ProjectionAnalysis): Exactly one of `object`, or `objects`: a batch
            of 1 to --max-batch (default 10000) objects, whose values together are bounded by --max-
            space-values. In a batch, an object that is not an object of the space's kind fails the
            request (422 naming objects[i]); one that is but does not fit the space (another size,
            other faces) fails its own entry (a Problem naming objects[i]), not the batch, and so does
            one whose analysis fails. In request bodies an optional field given as null means the
            field is absent. Each method is its own schema, told apart by `method`: a `const` in each,
            absent or null in AutoAnalysis only, so exactly one matches (no `discriminator` keyword,
            which would make `method` required where the service takes its absence for `auto`). Each
            has the options that method takes; the defaults given are the service's, so a client may
            send them. An option the method does not take is a 422 naming it.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Job | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,
idempotency_key=idempotency_key,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis | LeastSquaresAnalysis | ProjectionAnalysis,
    idempotency_key: str | Unset = UNSET,

) -> Job | Problem | None:
    """ Enqueue an analysis job for an object of the space's kind.

    Args:
        id (str):
        idempotency_key (str | Unset):
        body (AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis |
            LeastSquaresAnalysis | ProjectionAnalysis): Exactly one of `object`, or `objects`: a batch
            of 1 to --max-batch (default 10000) objects, whose values together are bounded by --max-
            space-values. In a batch, an object that is not an object of the space's kind fails the
            request (422 naming objects[i]); one that is but does not fit the space (another size,
            other faces) fails its own entry (a Problem naming objects[i]), not the batch, and so does
            one whose analysis fails. In request bodies an optional field given as null means the
            field is absent. Each method is its own schema, told apart by `method`: a `const` in each,
            absent or null in AutoAnalysis only, so exactly one matches (no `discriminator` keyword,
            which would make `method` required where the service takes its absence for `auto`). Each
            has the options that method takes; the defaults given are the service's, so a client may
            send them. An option the method does not take is a 422 naming it.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Job | Problem
     """


    return sync_detailed(
        id=id,
client=client,
body=body,
idempotency_key=idempotency_key,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis | LeastSquaresAnalysis | ProjectionAnalysis,
    idempotency_key: str | Unset = UNSET,

) -> Response[Job | Problem]:
    """ Enqueue an analysis job for an object of the space's kind.

    Args:
        id (str):
        idempotency_key (str | Unset):
        body (AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis |
            LeastSquaresAnalysis | ProjectionAnalysis): Exactly one of `object`, or `objects`: a batch
            of 1 to --max-batch (default 10000) objects, whose values together are bounded by --max-
            space-values. In a batch, an object that is not an object of the space's kind fails the
            request (422 naming objects[i]); one that is but does not fit the space (another size,
            other faces) fails its own entry (a Problem naming objects[i]), not the batch, and so does
            one whose analysis fails. In request bodies an optional field given as null means the
            field is absent. Each method is its own schema, told apart by `method`: a `const` in each,
            absent or null in AutoAnalysis only, so exactly one matches (no `discriminator` keyword,
            which would make `method` required where the service takes its absence for `auto`). Each
            has the options that method takes; the defaults given are the service's, so a client may
            send them. An option the method does not take is a 422 naming it.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Job | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
body=body,
idempotency_key=idempotency_key,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    body: AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis | LeastSquaresAnalysis | ProjectionAnalysis,
    idempotency_key: str | Unset = UNSET,

) -> Job | Problem | None:
    """ Enqueue an analysis job for an object of the space's kind.

    Args:
        id (str):
        idempotency_key (str | Unset):
        body (AnnealingAnalysis | AutoAnalysis | CyclicAnalysis | GaussNewtonAnalysis |
            LeastSquaresAnalysis | ProjectionAnalysis): Exactly one of `object`, or `objects`: a batch
            of 1 to --max-batch (default 10000) objects, whose values together are bounded by --max-
            space-values. In a batch, an object that is not an object of the space's kind fails the
            request (422 naming objects[i]); one that is but does not fit the space (another size,
            other faces) fails its own entry (a Problem naming objects[i]), not the batch, and so does
            one whose analysis fails. In request bodies an optional field given as null means the
            field is absent. Each method is its own schema, told apart by `method`: a `const` in each,
            absent or null in AutoAnalysis only, so exactly one matches (no `discriminator` keyword,
            which would make `method` required where the service takes its absence for `auto`). Each
            has the options that method takes; the defaults given are the service's, so a client may
            send them. An option the method does not take is a 422 naming it.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Job | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,
idempotency_key=idempotency_key,

    )).parsed
