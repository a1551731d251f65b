#!/usr/bin/env bash
# The whole test suite: release build + tests, ASan+UBSan build + tests, and a brief run of
# every libFuzzer target. `scripts/test.sh --quick` runs the release tests only.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
[[ "${1:-}" == "--quick" ]] && quick=1

# The MCAP conformance test (ctest mcap_conformance) reads and writes files with the reference
# implementation, @mcap/core; CMake adds the test when tools/mcap-check/node_modules exists.
if command -v npm >/dev/null && [[ ! -d tools/mcap-check/node_modules ]]; then
  (cd tools/mcap-check && npm ci --no-audit --no-fund --silent)
fi
# The console page (web/dist) for the console_e2e test (ctest runs it when web/node_modules exists).
if command -v npm >/dev/null && [[ ! -d web/node_modules || ! -f web/dist/index.html ]]; then
  (cd web && npm ci --no-audit --no-fund --silent && npm run build --silent)
fi

scripts/build.sh release
ctest --preset release --parallel 2 --timeout 900
if ((quick)); then exit 0; fi

scripts/build.sh asan
ctest --preset asan --parallel 2 --timeout 1800

scripts/fuzz.sh "${MBL_FUZZ_SECONDS:-20}"
