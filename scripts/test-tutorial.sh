#!/usr/bin/env bash
# docs/extending.md, followed as a newcomer would (ctest's `tutorial`): its `sh` blocks run in
# order, in one shell, from the source tree, with HOME a scratch directory (so nothing is written
# into the clone); `mbl console` runs with --exit-after 1 --port 0. Every `cpp` block must be
# examples/hello-module/hello.cc's code word for word.
#   scripts/test-tutorial.sh WORK_DIR
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/.." && pwd)"
page="$source_dir/docs/extending.md"
work=$1
rm -rf "$work"
mkdir -p "$work/home"

# The cpp blocks are the example's code.
awk '/^```cpp$/ {on = 1; n++; next} /^```$/ {on = 0} on {print > (dir "/block-" n ".cpp")}' dir="$work" "$page"
for block in "$work"/block-*.cpp; do
  [[ -e "$block" ]] || break
  # (perl-base is in every Debian: an exact substring test of the whole block)
  if ! perl -0777 -e 'open(B, $ARGV[0]) or die; open(F, $ARGV[1]) or die; exit(index(<F>, <B>) < 0)' \
       "$block" "$source_dir/examples/hello-module/hello.cc"; then
    echo "error: $page: this cpp block is not in examples/hello-module/hello.cc:" >&2
    cat "$block" >&2
    exit 1
  fi
done

# The sh blocks, as one script.
{
  echo 'set -euxo pipefail'
  awk '/^```sh$/ {on = 1; next} /^```$/ {on = 0} on {print}' "$page" |
    sed -E 's/^(mbl console .*)$/\1 --exit-after 1 --port 0/'
} > "$work/tutorial.sh"
launcher=()
if command -v ccache > /dev/null; then launcher=(CMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cd "$source_dir"
start=$(date +%s)
env HOME="$work/home" "${launcher[@]}" bash "$work/tutorial.sh"
echo "the tutorial ran in $(($(date +%s) - start)) s"
