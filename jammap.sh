#!/usr/bin/env bash
# jammap's entry point: set up (Debian packages + build), then run the main job or the tests.
#   ./jammap.sh run     set up, then run the default job (results in results/)
#   ./jammap.sh test    set up, then build and run every test
#   ./jammap.sh setup   set up only
set -euo pipefail
cd "$(dirname "$0")"

# Debian 12 packages the build, the tests and the workflow need. Nothing else is
# downloaded: no PyPI, no fetch at build time.
PACKAGES=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev hdf5-tools nlohmann-json3-dev
          libgsl-dev libgtest-dev libgmock-dev libbenchmark-dev python3 python3-h5py python3-numpy
          lammps)
BUILD_DIR=${JAMMAP_BUILD_DIR:-build}
ASAN_DIR=${JAMMAP_ASAN_DIR:-build-asan}
JOBS=${JAMMAP_JOBS:-$(nproc)}

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "jammap: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

run_main_job() {
  # Until the workflow lands, the main job is one prepared-and-sheared slab
  # (examples/shear.json) and a printed summary of its run file.
  mkdir -p results/runs
  "$BUILD_DIR/engine/jamsim" run examples/shear.json -o results/runs/shear.h5
  /usr/bin/python3 scripts/summarize_run.py results/runs/shear.h5
}

case "${1:-}" in
  setup) install_packages; build ;;
  run) install_packages; build; run_main_job ;;
  test)
    install_packages
    build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    # The unit and stability tests again under AddressSanitizer + UBSan.
    cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DJAMMAP_SANITIZE=ON >/dev/null
    cmake --build "$ASAN_DIR" -j "$JOBS" --target unit_tests stability_tests jamsim
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$JOBS" -L 'unit|stability'
    ;;
  *) echo "usage: $0 run|test|setup" >&2; exit 2 ;;
esac
