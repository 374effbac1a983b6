# openapi-python-client 0.29.1 settings for the committed client in
# clients/python/morphspace-client. The binary and text renditions are read
# as bytes and text: the generator knows application/octet-stream and text/*
# only, and each rendition has its own operation, so nothing else is lost.
project_name_override: morphspace-client
package_name_override: morphspace_client
post_hooks: []
# Enums as typing.Literal: callers write "arap" and channels=1, as in JSON.
literal_enums: true
content_type_overrides:
  image/png: application/octet-stream
  image/apng: application/octet-stream
  model/gltf-binary: application/octet-stream
  model/obj: text/plain
  image/svg+xml: text/plain
  application/yaml: text/plain
