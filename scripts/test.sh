#!/usr/bin/env bash
# The whole test suite: release build + tests, the style and static checks (scripts/lint.sh),
# ASan+UBSan build + tests, ThreadSanitizer on the threaded code's tests, and a brief run of every
# libFuzzer target. `scripts/test.sh --quick` runs the release tests and the format check only.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
[[ "${1:-}" == "--quick" ]] && quick=1

# (scripts/build.sh installs the npm packages the conformance and console tests need.)
scripts/build.sh release
ctest --preset release --output-on-failure --parallel 2 --timeout 900
if ((quick)); then
  scripts/lint.sh --format
  exit 0
fi
scripts/lint.sh

scripts/build.sh asan
ctest --preset asan --output-on-failure --parallel 2 --timeout 1800

# The code that runs on other threads under ThreadSanitizer: a late camera frame's rendering, the
# recorder's writer (Ros2Image records through it), the console server's connections, and the
# threads of a batch (mbl eval --jobs).
scripts/build.sh tsan mbl_core_test physics_test perception_sim_test record_test mbl_foxglove_server_test mbl_batch_test
ctest --preset tsan --output-on-failure --parallel 2 --timeout 900 -R '^(BackgroundJob|SharedPool|SimRobot|PerceptionSim|Ros2Image|FoxgloveServer|Batch)\.'

scripts/fuzz.sh "${MBL_FUZZ_SECONDS:-20}"
