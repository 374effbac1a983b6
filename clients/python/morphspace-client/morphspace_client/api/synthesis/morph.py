from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.morph_image_request import MorphImageRequest
from ...models.morph_mesh_request import MorphMeshRequest
from ...models.morph_polygon_request import MorphPolygonRequest
from ...models.morph_result import MorphResult
from ...models.morph_vector_request import MorphVectorRequest
from ...models.problem import Problem
from typing import cast



def _get_kwargs(
    *,
    body: MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/morph",
    }

    
    if isinstance(body, MorphVectorRequest):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, MorphImageRequest):
        _kwargs["json"] = body.to_dict()
    elif isinstance(body, MorphPolygonRequest):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()


    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> MorphResult | Problem | None:
    if response.status_code == 200:
        response_200 = MorphResult.from_dict(response.json())



        return response_200

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())



        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[MorphResult | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest,

) -> Response[MorphResult | Problem]:
    """ One two-object morph m(A, B, t), t any real number.

    Args:
        body (MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest):
            m(a, b, t) for two objects of one kind and size; t may be any real number.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MorphResult | Problem]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient | Client,
    body: MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest,

) -> MorphResult | Problem | None:
    """ One two-object morph m(A, B, t), t any real number.

    Args:
        body (MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest):
            m(a, b, t) for two objects of one kind and size; t may be any real number.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MorphResult | Problem
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest,

) -> Response[MorphResult | Problem]:
    """ One two-object morph m(A, B, t), t any real number.

    Args:
        body (MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest):
            m(a, b, t) for two objects of one kind and size; t may be any real number.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MorphResult | Problem]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest,

) -> MorphResult | Problem | None:
    """ One two-object morph m(A, B, t), t any real number.

    Args:
        body (MorphImageRequest | MorphMeshRequest | MorphPolygonRequest | MorphVectorRequest):
            m(a, b, t) for two objects of one kind and size; t may be any real number.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MorphResult | Problem
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
