#!/usr/bin/env bash
# The style and static checks: every C++ file formatted as .clang-format says, and clang-tidy's
# checks (.clang-tidy) clean over every translation unit of the release build.
#   scripts/lint.sh           both (clang-tidy takes about 7 minutes on two cores)
#   scripts/lint.sh --format  the format check only (seconds)
# Fix the format with: git ls-files '*.cc' '*.h' | grep -v ^web/ | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h' | grep -v '^web/')
clang-format --dry-run -Werror "${files[@]}"
echo "lint: ${#files[@]} files formatted as .clang-format says"
[[ "${1:-}" == "--format" ]] && exit 0
[[ -f build/release/compile_commands.json ]] || scripts/build.sh release
# GCC-only warning flags in the compile commands are not clang-tidy's business.
run-clang-tidy -p build/release -j "${MBL_JOBS:-2}" -quiet -extra-arg=-Wno-unknown-warning-option \
  "$PWD/(src|bench|fuzz)/.*\.cc$" >build/release/clang-tidy.log 2>&1 || {
  grep -E "(warning|error): " build/release/clang-tidy.log | sort -u | head -50
  echo "lint: clang-tidy found problems (all of them: build/release/clang-tidy.log)"
  exit 1
}
echo "lint: clang-tidy clean"
