from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.create_image_space import CreateImageSpace
from ...models.create_mesh_space import CreateMeshSpace
from ...models.create_polygon_space import CreatePolygonSpace
from ...models.create_vector_space import CreateVectorSpace
from ...models.problem import Problem
from ...models.space import Space
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    *,
    body: CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace,
    idempotency_key: str | Unset = UNSET,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(idempotency_key, Unset):
        headers["Idempotency-Key"] = idempotency_key



    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/spaces",
    }

    
    if isinstance(body, CreateVectorSpace):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, CreateImageSpace):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, CreatePolygonSpace):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()


    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | Space | None:
    if response.status_code == 201:
        response_201 = Space.from_dict(response.json())



        return response_201

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())



        return response_403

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | Space]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace,
    idempotency_key: str | Unset = UNSET,

) -> Response[Problem | Space]:
    """ Register a space from its bases.

    Args:
        idempotency_key (str | Unset):
        body (CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace): The
            bases are objects of the space's kind, all of one size (and, for meshes and polygons, one
            connectivity).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Space]
     """


    kwargs = _get_kwargs(
        body=body,
idempotency_key=idempotency_key,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient | Client,
    body: CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace,
    idempotency_key: str | Unset = UNSET,

) -> Problem | Space | None:
    """ Register a space from its bases.

    Args:
        idempotency_key (str | Unset):
        body (CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace): The
            bases are objects of the space's kind, all of one size (and, for meshes and polygons, one
            connectivity).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Space
     """


    return sync_detailed(
        client=client,
body=body,
idempotency_key=idempotency_key,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace,
    idempotency_key: str | Unset = UNSET,

) -> Response[Problem | Space]:
    """ Register a space from its bases.

    Args:
        idempotency_key (str | Unset):
        body (CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace): The
            bases are objects of the space's kind, all of one size (and, for meshes and polygons, one
            connectivity).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Space]
     """


    kwargs = _get_kwargs(
        body=body,
idempotency_key=idempotency_key,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace,
    idempotency_key: str | Unset = UNSET,

) -> Problem | Space | None:
    """ Register a space from its bases.

    Args:
        idempotency_key (str | Unset):
        body (CreateImageSpace | CreateMeshSpace | CreatePolygonSpace | CreateVectorSpace): The
            bases are objects of the space's kind, all of one size (and, for meshes and polygons, one
            connectivity).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Space
     """


    return (await asyncio_detailed(
        client=client,
body=body,
idempotency_key=idempotency_key,

    )).parsed
