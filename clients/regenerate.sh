#!/usr/bin/env bash
# The committed clients, generated from openapi.yaml: the Python package
# (openapi-python-client 0.29.1 with clients/python/config.yaml, in
# clients/python/morphspace-client) and the TypeScript types
# (openapi-typescript 7.13.0, clients/typescript/src/schema.d.ts, used with
# openapi-fetch). Run it after changing openapi.yaml. With --check nothing is
# written: it fails if a generator warns or if what it makes differs from
# what is committed (crates/server/tests/integration/clients.rs runs that).
# openapi-generator (openapi-generator-cli 7.26.0, its python and
# typescript-fetch targets) is a third generator, not committed: with
# --check its output must import (Python) and compile (TypeScript, into
# clients/typescript/og/src/gen), and with --check URL its end-to-end flows
# (clients/openapi-generator/e2e.py, clients/typescript/og/src/e2e.ts) run
# against the service at URL.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-write}
url=${2:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

openapi-python-client generate --path openapi.yaml --config clients/python/config.yaml \
  --meta pdm --output-path "$tmp/py" > "$tmp/py.log" 2>&1 || { cat "$tmp/py.log"; exit 1; }
(cd clients/typescript && npx --no-install openapi-typescript ../../openapi.yaml \
  --default-non-nullable false -o "$tmp/schema.d.ts") > "$tmp/ts.log" 2>&1 || { cat "$tmp/ts.log"; exit 1; }
# datamodel-code-generator (pydantic models, not committed): the spec must
# give it no warning and no numbered class name (Kind1, Status1, ...).
datamodel-codegen --input openapi.yaml --input-file-type openapi --output "$tmp/models.py" \
  --output-model-type pydantic_v2.BaseModel --formatters builtin > "$tmp/dm.log" 2>&1 || { cat "$tmp/dm.log"; exit 1; }
if grep -nE '^class [A-Za-z_]+[0-9]+\(' "$tmp/models.py" >> "$tmp/dm.log"; then
  echo "datamodel-code-generator made numbered classes:"
  cat "$tmp/dm.log"
  exit 1
fi
for gen in py ts dm; do
  if grep -qiE "warn|error" "$tmp/$gen.log"; then
    echo "the $gen generator warned on openapi.yaml:"
    cat "$tmp/$gen.log"
    exit 1
  fi
done

# openapi-generator warns of much it handles (3.1 in beta, reserved words
# renamed); what must not happen is a file written twice.
og_ts=clients/typescript/og/src/gen
# The jar the pip package bundles, run with the machine's Java (its console
# script may not be on PATH where pip installed it).
og_jar=$(python3 -c 'import openapi_generator_cli as m, os; print(os.path.join(os.path.dirname(m.__file__), "openapi-generator.jar"))')
for target in python typescript-fetch; do
  out="$tmp/og-$target"
  java -jar "$og_jar" generate -i openapi.yaml -g "$target" -o "$out" \
    --additional-properties=packageName=morphspace_openapi > "$tmp/og-$target.log" 2>&1 ||
    { cat "$tmp/og-$target.log"; exit 1; }
  if grep -qE "FILEPATH_COLLISION|\[main\] ERROR" "$tmp/og-$target.log"; then
    echo "openapi-generator ($target) collided or failed on openapi.yaml:"
    grep -E "FILEPATH_COLLISION|ERROR" "$tmp/og-$target.log"
    exit 1
  fi
done
python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import morphspace_openapi" "$tmp/og-python"
rm -rf "$og_ts" clients/typescript/og/dist
cp -r "$tmp/og-typescript-fetch" "$og_ts"
clients/typescript/node_modules/.bin/tsc -p clients/typescript/og
if [ -n "$url" ]; then
  python3 clients/openapi-generator/e2e.py "$tmp/og-python" "$url"
  node clients/typescript/og/dist/e2e.js "$url"
fi

if [ "$mode" = --check ]; then
  if ! diff -ru -x __pycache__ clients/python/morphspace-client "$tmp/py" ||
     ! diff -u clients/typescript/src/schema.d.ts "$tmp/schema.d.ts"; then
    echo "the committed clients differ from what openapi.yaml generates: run bash clients/regenerate.sh"
    exit 1
  fi
  echo "clients match openapi.yaml; no generator warned"
else
  rm -rf clients/python/morphspace-client
  cp -r "$tmp/py" clients/python/morphspace-client
  cp "$tmp/schema.d.ts" clients/typescript/src/schema.d.ts
fi
