from typing import Literal

ProblemCode = Literal['bad_request', 'canceled', 'computation_too_long', 'compute_busy', 'idempotency_key_reused', 'internal', 'invalid_body', 'invalid_field', 'job_finished', 'malformed_json', 'method_not_allowed', 'method_not_applicable', 'morph_failed', 'non_finite_result', 'not_acceptable', 'not_found', 'payload_too_large', 'queue_full', 'rate_limited', 'request_in_progress', 'request_timeout', 'route_not_found', 'space_deleted', 'space_quota_exceeded', 'storage_unavailable', 'too_many_values', 'too_much_memory', 'unauthorized', 'unsupported_media_type', 'use_jobs', 'webhook_quota_exceeded']

PROBLEM_CODE_VALUES: set[ProblemCode] = { 'bad_request', 'canceled', 'computation_too_long', 'compute_busy', 'idempotency_key_reused', 'internal', 'invalid_body', 'invalid_field', 'job_finished', 'malformed_json', 'method_not_allowed', 'method_not_applicable', 'morph_failed', 'non_finite_result', 'not_acceptable', 'not_found', 'payload_too_large', 'queue_full', 'rate_limited', 'request_in_progress', 'request_timeout', 'route_not_found', 'space_deleted', 'space_quota_exceeded', 'storage_unavailable', 'too_many_values', 'too_much_memory', 'unauthorized', 'unsupported_media_type', 'use_jobs', 'webhook_quota_exceeded',  }

def check_problem_code(value: str) -> ProblemCode:
    if value in PROBLEM_CODE_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {PROBLEM_CODE_VALUES!r}")
