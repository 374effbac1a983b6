from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.computing import Computing
from ...models.problem import Problem
from ...models.space_modes import SpaceModes
from typing import cast



def _get_kwargs(
    id: str,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/spaces/{id}/modes".format(id=quote(str(id), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Computing | Problem | SpaceModes | None:
    if response.status_code == 200:
        response_200 = SpaceModes.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Computing | Problem | SpaceModes]:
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

) -> Response[Computing | Problem | SpaceModes]:
    """ The principal modes of the space's bases (seed 5.6), as menpo's and scalismo's shape models give
    them.

     The PCA of the bases' values about their mean: the thin SVD of the centred bases, variances s_k^2 /
    (n - 1) largest first (numpy's and scikit-learn's convention), each mode's fraction of the total and
    the cumulative fraction, and each mode's unit direction as an object of the space's kind (the sign
    makes its entry of largest magnitude positive). Modes below rounding are left out, so at most n - 1
    remain. Exact for a linear space (`exact`), whose points are the mean plus a combination of the
    directions; for a non-linear morph the space is curved and the modes are those of its bases as
    points, a linear approximation near their mean. Computed once per space and kept, as the properties
    are (202 while it runs past --derived-wait).

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Computing | Problem | SpaceModes]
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

) -> Computing | Problem | SpaceModes | None:
    """ The principal modes of the space's bases (seed 5.6), as menpo's and scalismo's shape models give
    them.

     The PCA of the bases' values about their mean: the thin SVD of the centred bases, variances s_k^2 /
    (n - 1) largest first (numpy's and scikit-learn's convention), each mode's fraction of the total and
    the cumulative fraction, and each mode's unit direction as an object of the space's kind (the sign
    makes its entry of largest magnitude positive). Modes below rounding are left out, so at most n - 1
    remain. Exact for a linear space (`exact`), whose points are the mean plus a combination of the
    directions; for a non-linear morph the space is curved and the modes are those of its bases as
    points, a linear approximation near their mean. Computed once per space and kept, as the properties
    are (202 while it runs past --derived-wait).

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Computing | Problem | SpaceModes
     """


    return sync_detailed(
        id=id,
client=client,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,

) -> Response[Computing | Problem | SpaceModes]:
    """ The principal modes of the space's bases (seed 5.6), as menpo's and scalismo's shape models give
    them.

     The PCA of the bases' values about their mean: the thin SVD of the centred bases, variances s_k^2 /
    (n - 1) largest first (numpy's and scikit-learn's convention), each mode's fraction of the total and
    the cumulative fraction, and each mode's unit direction as an object of the space's kind (the sign
    makes its entry of largest magnitude positive). Modes below rounding are left out, so at most n - 1
    remain. Exact for a linear space (`exact`), whose points are the mean plus a combination of the
    directions; for a non-linear morph the space is curved and the modes are those of its bases as
    points, a linear approximation near their mean. Computed once per space and kept, as the properties
    are (202 while it runs past --derived-wait).

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Computing | Problem | SpaceModes]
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

) -> Computing | Problem | SpaceModes | None:
    """ The principal modes of the space's bases (seed 5.6), as menpo's and scalismo's shape models give
    them.

     The PCA of the bases' values about their mean: the thin SVD of the centred bases, variances s_k^2 /
    (n - 1) largest first (numpy's and scikit-learn's convention), each mode's fraction of the total and
    the cumulative fraction, and each mode's unit direction as an object of the space's kind (the sign
    makes its entry of largest magnitude positive). Modes below rounding are left out, so at most n - 1
    remain. Exact for a linear space (`exact`), whose points are the mean plus a combination of the
    directions; for a non-linear morph the space is curved and the modes are those of its bases as
    points, a linear approximation near their mean. Computed once per space and kept, as the properties
    are (202 while it runs past --derived-wait).

    Args:
        id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Computing | Problem | SpaceModes
     """


    return (await asyncio_detailed(
        id=id,
client=client,

    )).parsed
