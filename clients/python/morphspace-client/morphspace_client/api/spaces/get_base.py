from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.image_object import ImageObject
from ...models.mesh_object import MeshObject
from ...models.obj_mesh import ObjMesh
from ...models.ply_mesh import PlyMesh
from ...models.png_image import PngImage
from ...models.polygon_object import PolygonObject
from ...models.problem import Problem
from ...models.vector_object import VectorObject
from typing import cast



def _get_kwargs(
    id: str,
    index: int,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/spaces/{id}/bases/{index}".format(id=quote(str(id), safe=""),index=quote(str(index), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem | None:
    if response.status_code == 200:
        def _parse_response_200(data: object) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_0 = VectorObject.from_dict(data)



                return componentsschemas_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_1 = ImageObject.from_dict(data)



                return componentsschemas_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_2 = PngImage.from_dict(data)



                return componentsschemas_object_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_3 = PolygonObject.from_dict(data)



                return componentsschemas_object_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_4 = MeshObject.from_dict(data)



                return componentsschemas_object_type_4
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_object_type_5 = ObjMesh.from_dict(data)



                return componentsschemas_object_type_5
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_object_type_6 = PlyMesh.from_dict(data)



            return componentsschemas_object_type_6

        response_200 = _parse_response_200(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> Response[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem]:
    """ One base object of a space, aligned as the space holds it.

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
index=index,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem | None:
    """ One base object of a space, aligned as the space holds it.

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem
     """


    return sync_detailed(
        id=id,
index=index,
client=client,

    ).parsed

async def asyncio_detailed(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> Response[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem]:
    """ One base object of a space, aligned as the space holds it.

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem]
     """


    kwargs = _get_kwargs(
        id=id,
index=index,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    index: int,
    *,
    client: AuthenticatedClient | Client,

) -> ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem | None:
    """ One base object of a space, aligned as the space holds it.

    Args:
        id (str):
        index (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ImageObject | MeshObject | ObjMesh | PlyMesh | PngImage | PolygonObject | VectorObject | Problem
     """


    return (await asyncio_detailed(
        id=id,
index=index,
client=client,

    )).parsed
