from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.animate_request import AnimateRequest
from ...models.animation import Animation
from ...models.problem import Problem
from typing import cast



def _get_kwargs(
    id: str,
    *,
    body: AnimateRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/spaces/{id}/animate".format(id=quote(str(id), safe=""),),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Animation | Problem | None:
    if response.status_code == 200:
        response_200 = Animation.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Animation | Problem]:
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
    body: AnimateRequest,

) -> Response[Animation | Problem]:
    """ Frames along a curve through keyframes (seed 5.6).

     The curve runs through the keyframes in coordinate space, linearly or
    by Catmull-Rom (cubic Hermite with chord tangents, for uneven key
    times), and is sampled at `frames` evenly spaced times over the span
    of the key times, ends included (or `fps` frames per second of that
    span; default 30 per second). A frame at a key time is exactly the
    synthesis at that key. At most 1000 frames and 2^23 values in all.
    JSON is the canonical answer. An image space also answers an animated PNG (image/apng), a polygon
    space an SMIL
    animation (image/svg+xml) and a mesh space glTF 2.0 (model/gltf-binary: a weights channel over morph
    targets, or
    baked frames for non-linear spaces), chosen by `Accept` or by `?format=json|png|svg|glb` (which
    wins), as for
    synthesize; each also has its own operation (animatePng, animateSvg, animateGlb).

    Args:
        id (str):
        body (AnimateRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Animation | Problem]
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
    body: AnimateRequest,

) -> Animation | Problem | None:
    """ Frames along a curve through keyframes (seed 5.6).

     The curve runs through the keyframes in coordinate space, linearly or
    by Catmull-Rom (cubic Hermite with chord tangents, for uneven key
    times), and is sampled at `frames` evenly spaced times over the span
    of the key times, ends included (or `fps` frames per second of that
    span; default 30 per second). A frame at a key time is exactly the
    synthesis at that key. At most 1000 frames and 2^23 values in all.
    JSON is the canonical answer. An image space also answers an animated PNG (image/apng), a polygon
    space an SMIL
    animation (image/svg+xml) and a mesh space glTF 2.0 (model/gltf-binary: a weights channel over morph
    targets, or
    baked frames for non-linear spaces), chosen by `Accept` or by `?format=json|png|svg|glb` (which
    wins), as for
    synthesize; each also has its own operation (animatePng, animateSvg, animateGlb).

    Args:
        id (str):
        body (AnimateRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Animation | Problem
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
    body: AnimateRequest,

) -> Response[Animation | Problem]:
    """ Frames along a curve through keyframes (seed 5.6).

     The curve runs through the keyframes in coordinate space, linearly or
    by Catmull-Rom (cubic Hermite with chord tangents, for uneven key
    times), and is sampled at `frames` evenly spaced times over the span
    of the key times, ends included (or `fps` frames per second of that
    span; default 30 per second). A frame at a key time is exactly the
    synthesis at that key. At most 1000 frames and 2^23 values in all.
    JSON is the canonical answer. An image space also answers an animated PNG (image/apng), a polygon
    space an SMIL
    animation (image/svg+xml) and a mesh space glTF 2.0 (model/gltf-binary: a weights channel over morph
    targets, or
    baked frames for non-linear spaces), chosen by `Accept` or by `?format=json|png|svg|glb` (which
    wins), as for
    synthesize; each also has its own operation (animatePng, animateSvg, animateGlb).

    Args:
        id (str):
        body (AnimateRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Animation | Problem]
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
    body: AnimateRequest,

) -> Animation | Problem | None:
    """ Frames along a curve through keyframes (seed 5.6).

     The curve runs through the keyframes in coordinate space, linearly or
    by Catmull-Rom (cubic Hermite with chord tangents, for uneven key
    times), and is sampled at `frames` evenly spaced times over the span
    of the key times, ends included (or `fps` frames per second of that
    span; default 30 per second). A frame at a key time is exactly the
    synthesis at that key. At most 1000 frames and 2^23 values in all.
    JSON is the canonical answer. An image space also answers an animated PNG (image/apng), a polygon
    space an SMIL
    animation (image/svg+xml) and a mesh space glTF 2.0 (model/gltf-binary: a weights channel over morph
    targets, or
    baked frames for non-linear spaces), chosen by `Accept` or by `?format=json|png|svg|glb` (which
    wins), as for
    synthesize; each also has its own operation (animatePng, animateSvg, animateGlb).

    Args:
        id (str):
        body (AnimateRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Animation | Problem
     """


    return (await asyncio_detailed(
        id=id,
client=client,
body=body,

    )).parsed
