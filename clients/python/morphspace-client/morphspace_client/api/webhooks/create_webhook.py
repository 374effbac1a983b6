from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.problem import Problem
from ...models.webhook_created import WebhookCreated
from ...models.webhook_request import WebhookRequest
from typing import cast



def _get_kwargs(
    *,
    body: WebhookRequest,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/webhooks",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | WebhookCreated | None:
    if response.status_code == 201:
        response_201 = WebhookCreated.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | WebhookCreated]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: WebhookRequest,

) -> Response[Problem | WebhookCreated]:
    """ Register an endpoint for signed job events; its secret is shown here only.

     Events (WebhookEvent, a thin event: fetch the job for its result) are POSTed per the Standard
    Webhooks specification: headers `webhook-id` (the same on every retry of one delivery: deduplicate
    by it), `webhook-timestamp` (Unix seconds) and `webhook-signature` (`v1,` and the base64 HMAC-
    SHA256, keyed by the base64 after `whsec_`, over `id.timestamp.body`). The event is written in the
    transaction that ends the job (a transactional outbox), so it survives crashes and restarts; it is
    delivered at least once. A non-2xx answer or none within 10 s is retried with exponential backoff
    from 1 s (doubling, at most 1 h, jitter +-50%) for --webhook-retry-seconds (default a day); up to 3
    redirects are followed. An endpoint whose attempts fail --webhook-disable-after times in a row
    (default 100) is disabled and says why. By default deliveries go only to public addresses: loopback,
    private, shared, link-local (cloud metadata), multicast and reserved ranges are refused in the URL
    and after DNS resolution, also on redirects; --webhook-allow-private lifts that for tests and
    private deployments.

    Args:
        body (WebhookRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | WebhookCreated]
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
    body: WebhookRequest,

) -> Problem | WebhookCreated | None:
    """ Register an endpoint for signed job events; its secret is shown here only.

     Events (WebhookEvent, a thin event: fetch the job for its result) are POSTed per the Standard
    Webhooks specification: headers `webhook-id` (the same on every retry of one delivery: deduplicate
    by it), `webhook-timestamp` (Unix seconds) and `webhook-signature` (`v1,` and the base64 HMAC-
    SHA256, keyed by the base64 after `whsec_`, over `id.timestamp.body`). The event is written in the
    transaction that ends the job (a transactional outbox), so it survives crashes and restarts; it is
    delivered at least once. A non-2xx answer or none within 10 s is retried with exponential backoff
    from 1 s (doubling, at most 1 h, jitter +-50%) for --webhook-retry-seconds (default a day); up to 3
    redirects are followed. An endpoint whose attempts fail --webhook-disable-after times in a row
    (default 100) is disabled and says why. By default deliveries go only to public addresses: loopback,
    private, shared, link-local (cloud metadata), multicast and reserved ranges are refused in the URL
    and after DNS resolution, also on redirects; --webhook-allow-private lifts that for tests and
    private deployments.

    Args:
        body (WebhookRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | WebhookCreated
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: WebhookRequest,

) -> Response[Problem | WebhookCreated]:
    """ Register an endpoint for signed job events; its secret is shown here only.

     Events (WebhookEvent, a thin event: fetch the job for its result) are POSTed per the Standard
    Webhooks specification: headers `webhook-id` (the same on every retry of one delivery: deduplicate
    by it), `webhook-timestamp` (Unix seconds) and `webhook-signature` (`v1,` and the base64 HMAC-
    SHA256, keyed by the base64 after `whsec_`, over `id.timestamp.body`). The event is written in the
    transaction that ends the job (a transactional outbox), so it survives crashes and restarts; it is
    delivered at least once. A non-2xx answer or none within 10 s is retried with exponential backoff
    from 1 s (doubling, at most 1 h, jitter +-50%) for --webhook-retry-seconds (default a day); up to 3
    redirects are followed. An endpoint whose attempts fail --webhook-disable-after times in a row
    (default 100) is disabled and says why. By default deliveries go only to public addresses: loopback,
    private, shared, link-local (cloud metadata), multicast and reserved ranges are refused in the URL
    and after DNS resolution, also on redirects; --webhook-allow-private lifts that for tests and
    private deployments.

    Args:
        body (WebhookRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | WebhookCreated]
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
    body: WebhookRequest,

) -> Problem | WebhookCreated | None:
    """ Register an endpoint for signed job events; its secret is shown here only.

     Events (WebhookEvent, a thin event: fetch the job for its result) are POSTed per the Standard
    Webhooks specification: headers `webhook-id` (the same on every retry of one delivery: deduplicate
    by it), `webhook-timestamp` (Unix seconds) and `webhook-signature` (`v1,` and the base64 HMAC-
    SHA256, keyed by the base64 after `whsec_`, over `id.timestamp.body`). The event is written in the
    transaction that ends the job (a transactional outbox), so it survives crashes and restarts; it is
    delivered at least once. A non-2xx answer or none within 10 s is retried with exponential backoff
    from 1 s (doubling, at most 1 h, jitter +-50%) for --webhook-retry-seconds (default a day); up to 3
    redirects are followed. An endpoint whose attempts fail --webhook-disable-after times in a row
    (default 100) is disabled and says why. By default deliveries go only to public addresses: loopback,
    private, shared, link-local (cloud metadata), multicast and reserved ranges are refused in the URL
    and after DNS resolution, also on redirects; --webhook-allow-private lifts that for tests and
    private deployments.

    Args:
        body (WebhookRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | WebhookCreated
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
