#!/usr/bin/env bash
# The SDK as a user meets it (ctest's sdk_example): install MBL from BUILD_DIR into a scratch
# prefix, build examples/hello-module against that install alone, and run the example's tests.
#   scripts/test-sdk-example.sh BUILD_DIR WORK_DIR [BUILD_TYPE] [EXTRA_CXX_FLAGS]
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/.." && pwd)"
build_dir=$1 work=$2 build_type=${3:-Release} flags=${4:-}
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$source_dir/examples/hello-module" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON "${launcher[@]}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log"
# Built against the install only: no include path into MBL's source tree.
if grep -E -- "-(I|isystem) ?$source_dir/(src|include)" "$work/build/compile_commands.json"; then
  echo "error: the example's build reaches into MBL's source tree" >&2
  exit 1
fi
cmake --build "$work/build"
ctest --test-dir "$work/build" --output-on-failure
