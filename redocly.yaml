# The lint of openapi.yaml: Redocly's recommended rules, every warning an
# error, and a few more. Run by crates/server/tests/integration/contract.rs
# (tests/web/node_modules/.bin/redocly lint openapi.yaml). The one exception,
# in .redocly.lint-ignore.yaml: the four operational GETs (healthz, readyz,
# metrics, openapi.yaml) are outside /v1 and its auth and rate limit, and have
# no 4xx answer to document.
extends:
  - recommended-strict
rules:
  no-unused-components: error
  operation-operationId: error
  operation-tag-defined: error
  tag-description: error
  no-invalid-media-type-examples: error
  no-invalid-schema-examples: error
