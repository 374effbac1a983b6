from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.computing import Computing
from ...models.problem import Problem
from ...models.space_properties import SpaceProperties
from typing import cast



def _get_kwargs(
    id: str,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/spaces/{id}/properties".format(id=quote(str(id), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Computing | Problem | SpaceProperties | None:
    if response.status_code == 200:
        response_200 = SpaceProperties.from_dict(response.json())



        return response_200

    if response.status_code == 202:
        response_202 = Computing.from_dict(response.json())



        return response_202

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Computing | Problem | SpaceProperties]:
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

) -> Response[Computing | Problem | SpaceProperties]:
    """ The morph's properties on this space (seed 5.1, 5.12 to 5.14), checked on sampled triples.

     The identities m(A, B, 0) = A and m(A, B, 1) = B, linearity (5.12), distributivity (5.13) and
    compositionability (5.6, 5.7), each as the largest residual over 24 seeded triples of bases and
    syntheses at random weights, with parameters drawn from [-0.5, 1.5], divided by the largest distance
    between two bases. A property holds where its residual is at most its `tolerance`; the space is neat
    (5.14) where linearity and distributivity hold. `at` says where the residual was largest: the triple
    and the parameters, enough to recompute it with /v1/morph. Computed once per space however many ask,
    in at most half of the compute pool, and kept; a request waits --derived-wait seconds for it, then
    answers 202 (ask again at Location after Retry-After, which joins the same computation). A
    computation nobody asks for in --derived-linger seconds is canceled.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Computing | Problem | SpaceProperties]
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

) -> Computing | Problem | SpaceProperties | None:
    """ The morph's properties on this space (seed 5.1, 5.12 to 5.14), checked on sampled triples.

     The identities m(A, B, 0) = A and m(A, B, 1) = B, linearity (5.12), distributivity (5.13) and
    compositionability (5.6, 5.7), each as the largest residual over 24 seeded triples of bases and
    syntheses at random weights, with parameters drawn from [-0.5, 1.5], divided by the largest distance
    between two bases. A property holds where its residual is at most its `tolerance`; the space is neat
    (5.14) where linearity and distributivity hold. `at` says where the residual was largest: the triple
    and the parameters, enough to recompute it with /v1/morph. Computed once per space however many ask,
    in at most half of the compute pool, and kept; a request waits --derived-wait seconds for it, then
    answers 202 (ask again at Location after Retry-After, which joins the same computation). A
    computation nobody asks for in --derived-linger seconds is canceled.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Computing | Problem | SpaceProperties
     """


    return sync_detailed(
        id=id,
client=client,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> Response[Computing | Problem | SpaceProperties]:
    """ The morph's properties on this space (seed 5.1, 5.12 to 5.14), checked on sampled triples.

     The identities m(A, B, 0) = A and m(A, B, 1) = B, linearity (5.12), distributivity (5.13) and
    compositionability (5.6, 5.7), each as the largest residual over 24 seeded triples of bases and
    syntheses at random weights, with parameters drawn from [-0.5, 1.5], divided by the largest distance
    between two bases. A property holds where its residual is at most its `tolerance`; the space is neat
    (5.14) where linearity and distributivity hold. `at` says where the residual was largest: the triple
    and the parameters, enough to recompute it with /v1/morph. Computed once per space however many ask,
    in at most half of the compute pool, and kept; a request waits --derived-wait seconds for it, then
    answers 202 (ask again at Location after Retry-After, which joins the same computation). A
    computation nobody asks for in --derived-linger seconds is canceled.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Computing | Problem | SpaceProperties]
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

) -> Computing | Problem | SpaceProperties | None:
    """ The morph's properties on this space (seed 5.1, 5.12 to 5.14), checked on sampled triples.

     The identities m(A, B, 0) = A and m(A, B, 1) = B, linearity (5.12), distributivity (5.13) and
    compositionability (5.6, 5.7), each as the largest residual over 24 seeded triples of bases and
    syntheses at random weights, with parameters drawn from [-0.5, 1.5], divided by the largest distance
    between two bases. A property holds where its residual is at most its `tolerance`; the space is neat
    (5.14) where linearity and distributivity hold. `at` says where the residual was largest: the triple
    and the parameters, enough to recompute it with /v1/morph. Computed once per space however many ask,
    in at most half of the compute pool, and kept; a request waits --derived-wait seconds for it, then
    answers 202 (ask again at Location after Retry-After, which joins the same computation). A
    computation nobody asks for in --derived-linger seconds is canceled.

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Computing | Problem | SpaceProperties
     """


    return (await asyncio_detailed(
        id=id,
client=client,

    )).parsed
