#!/usr/bin/env bash
# Kolsky quick start on Debian 12. Two sub-commands:
#   ./quickstart.sh run    install what is missing, build, run the main job
#   ./quickstart.sh test   install what is missing, build, run every test
# Extra arguments after `run` go to kolsky (e.g. --set Output/Folder=x).
set -euo pipefail
cd "$(dirname "$0")"

# The paper's Test 1, or with KOLSKY_MAIN_JOB another file; a tree without it runs a bar scene.
MAIN_JOB=${KOLSKY_MAIN_JOB:-}
if [ -z "$MAIN_JOB" ]; then
  for candidate in params/shpb-granite-test1.prm params/bar-wave-axisymmetric.prm params/bar-wave-fem1d.prm; do
    if [ -f "$candidate" ]; then MAIN_JOB=$candidate; break; fi
  done
fi
BUILD_DIR=${KOLSKY_BUILD_DIR:-build}
JOBS=${KOLSKY_JOBS:-$(nproc)}

PACKAGES="cmake make g++ git libdeal.ii-dev libeigen3-dev libopencv-dev libhdf5-dev libgtest-dev
          openmpi-bin hdf5-tools python3 python3-numpy python3-h5py python3-matplotlib"

install_missing() {
  local missing=() p
  for p in $PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "quickstart: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  run)
    shift
    install_missing
    build
    echo "quickstart: running $MAIN_JOB"
    "$BUILD_DIR/src/kolsky" "$MAIN_JOB" "$@"
    ;;
  test)
    install_missing
    build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  *)
    echo "usage: $0 run [kolsky options] | test" >&2
    exit 2
    ;;
esac
