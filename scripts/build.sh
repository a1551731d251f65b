#!/usr/bin/env bash
# Builds MBL with a CMake preset (release, debug, asan, fuzz), installing Debian packages first.
#   scripts/build.sh [PRESET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
shift || true
scripts/install-deps.sh
# npm packages (pinned by the package-lock files): the console page (web/, built by the mbl_web
# target) and the MCAP conformance check (tools/mcap-check). CMake adds the tests that need them
# when they are installed, so this comes before configuring.
if command -v npm >/dev/null; then
  for dir in web tools/mcap-check; do
    [[ -d $dir/node_modules ]] || (cd "$dir" && npm ci --no-audit --no-fund --silent)
  done
fi
# ccache: paths below the clone are hashed relative to it (another clone shares the objects), and
# the compiler's working directory (only in debug info) is not hashed.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
cmake --preset "$preset" >/dev/null
# Two cores and big translation units: two jobs, not more, keeps memory and the machine sane.
cmake --build --preset "$preset" --parallel "${MBL_JOBS:-2}" ${1:+--target "$@"}
