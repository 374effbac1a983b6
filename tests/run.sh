#!/usr/bin/env bash
# Every test, on a fresh machine: installs what the suite drives where it is
# missing, then runs the workspace's tests on SQLite and the integration
# tests again on PostgreSQL. With MORPHSPACE_REQUIRE_TOOLS=1 (set here) a
# missing tool fails its test instead of skipping it. Installing uses pip,
# npm and (for Chromium and PostgreSQL, only where they are missing) apt,
# which needs root. The README's test command and .ci/run both call this.
set -euo pipefail
cd "$(dirname "$0")/.."

# Tools the test suite drives: schemathesis against the running service,
# Debian's Chromium driven by playwright-core for the explorer, and the Khronos
# glTF validator (npm, from the lock file). With MORPHSPACE_REQUIRE_TOOLS=1 a
# missing tool fails its test instead of skipping it.
# Python: schemathesis; the Python client's generator and what its end-to-end
# script reads renditions with (clients/python/requirements.txt, pinned).
python_tools="schemathesis==4.32.5 $(grep -v '^#' clients/python/requirements.txt | tr '\n' ' ')"
if ! python3 - $python_tools <<'PY' 2>/dev/null
import importlib.metadata as m, sys
sys.exit(any(m.version(p.split("==")[0]) != p.split("==")[1] for p in sys.argv[1:]))
PY
then
  python3 -m pip install --quiet --disable-pip-version-check $python_tools
fi
if [ ! -x /usr/bin/chromium ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q chromium >/dev/null 2>&1 || {
    apt-get update -q >/dev/null && apt-get install -y -q chromium >/dev/null
  }
fi
# npm ci wipes node_modules: only when the lock file is newer than them.
# tests/web: the explorer's browser test, glTF validation and the spec's lint;
# clients/typescript: the TypeScript client's generator and end-to-end script.
for pkg in tests/web clients/typescript; do
  if [ ! $pkg/node_modules/.package-lock.json -nt $pkg/package-lock.json ]; then
    npm ci --prefix $pkg --no-audit --no-fund --silent
  fi
done
# PostgreSQL for the PostgreSQL backend's tests: the server on 127.0.0.1:5432
# where one runs (trust auth, as on this project's machines); otherwise
# Debian's, installed and started here with trust for local TCP.
if ! { command -v pg_isready >/dev/null && pg_isready -q -h 127.0.0.1 -p 5432; }; then
  export DEBIAN_FRONTEND=noninteractive
  if ! command -v pg_ctlcluster >/dev/null; then
    apt-get install -y -q postgresql >/dev/null 2>&1 || {
      apt-get update -q >/dev/null && apt-get install -y -q postgresql >/dev/null
    }
  fi
  ver=$(ls /usr/lib/postgresql | sort -V | tail -1)
  [ -d "/etc/postgresql/$ver/main" ] || pg_createcluster "$ver" main >/dev/null
  sed -i -E 's/^(host[[:space:]]+all[[:space:]]+all[[:space:]]+(127\.0\.0\.1\/32|::1\/128)[[:space:]]+)[a-z0-9-]+/\1trust/' \
    "/etc/postgresql/$ver/main/pg_hba.conf"
  pg_ctlcluster "$ver" main restart || pg_ctlcluster "$ver" main start
  for _ in $(seq 30); do pg_isready -q -h 127.0.0.1 -p 5432 && break; sleep 1; done
fi
# MORPHSPACE_REQUIRE_TOOLS=0 lets a test whose tool is missing skip; each
# skip is listed in the summary below.
export MORPHSPACE_REQUIRE_TOOLS=${MORPHSPACE_REQUIRE_TOOLS:-1}
rm -f target/skipped-tests.txt

# Each phase runs to its end even when one fails; its output is kept in
# target/test-logs, and the last line says what ran, failed and skipped.
mkdir -p target/test-logs
failed=0
phase() {
  local name=$1; shift
  echo "== $name: $*"
  set +e
  "$@" 2>&1 | tee "target/test-logs/$name.log"
  local rc=${PIPESTATUS[0]}
  set -e
  [ "$rc" -eq 0 ] || failed=1
}
phase sqlite cargo test --workspace --no-fail-fast
MORPHSPACE_TEST_DATABASE=postgres phase postgres cargo test --workspace --no-fail-fast --test integration

if [ -s target/skipped-tests.txt ]; then
  echo "SKIPPED, for want of a tool:"
  sed 's/^/  /' target/skipped-tests.txt
fi
python3 tests/summary.py target/test-logs/sqlite.log target/test-logs/postgres.log \
  --skipped target/skipped-tests.txt --failed "$failed"
