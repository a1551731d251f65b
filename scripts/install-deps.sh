#!/usr/bin/env bash
# Installs every Debian package MBL needs to build, test and benchmark.
# Idempotent; run as root on Debian 12 (it runs `apt-get update` itself when a package is missing).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  ccache                              # rebuilds (and the builds of other clones) compile only what changed
  clang libclang-rt-14-dev            # libFuzzer targets and sanitizer runtimes
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  libbox2d-dev                        # physics (2.4.1)
  libopencv-core-dev libopencv-imgproc-dev
  libpng-dev libzstd-dev
  libturbojpeg0-dev                   # the camera's JPEGs in recordings (src/core/jpeg.h)
  zlib1g-dev                          # MCAP CRCs (src/record)
  nodejs                              # @mcap/core conformance check (tools/mcap-check; npm ci in scripts/test.sh)
  gnuplot-nox                         # mbl learn experiment plots
  libcivetweb-dev                     # mbl console: HTTP + WebSocket server (src/console)
  cyclonedds-dev cyclonedds-tools     # ROS 2 over DDS: mbl run --robot ros2, mbl serve --ros2 (src/ros2)
  libopenmpi-dev openmpi-bin         # mpirun -n N mbl eval: evaluations on MPI ranks (src/batch)
  chromium                            # the console page's end-to-end test (web/test/e2e.mjs)
)

# npm for the conformance check: Debian's package, unless an npm is already there (NodeSource's
# nodejs bundles one and conflicts with Debian's npm).
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
