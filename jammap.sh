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
          libgsl-dev libspectra-dev libgtest-dev libgmock-dev libbenchmark-dev python3 python3-h5py python3-numpy
          lammps snakemake python3-pandas python3-matplotlib python3-ase
          qemu-user  # tests/stability/vectorised_clones.sh runs jamsim on other CPU models
          slurm-wlm munge)  # the one-node SLURM test (ctest workflow.slurm)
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
  # The main job (config/default.yaml): the phase diagram at mu = 0.8, mapped in rounds
  # (workflow/scripts/map.py, docs/workflow.md "Mapping") to the tables and figures in
  # results/. Incremental: a finished mapping has nothing left to do.
  /usr/bin/python3 workflow/scripts/map.py --profile workflow/profiles/local --cores "$JOBS"
  echo "jammap: tables in results/tables/, figures in results/figures/" >&2
}

case "${1:-}" in
  setup) install_packages; build ;;
  run) install_packages; build; run_main_job ;;
  test)
    install_packages
    build
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    # The unit and stability tests again under AddressSanitizer + UBSan, and the fuzz test
    # (tests/fuzz: mutated scenes and run files; it sets its own ASAN/UBSAN options).
    # -g1: line tables only (ASan's reports still name file:line), a faster build.
    cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
      -DJAMMAP_SANITIZE=ON >/dev/null
    cmake --build "$ASAN_DIR" -j "$JOBS" --target unit_tests stability_tests jamsim jamana
    # Four long runs are left to the Release pass: they step the same code as the shorter
    # runs ASan does check, 10x slower under it (~440 s of CI's CPU); see docs/fuzz.md.
    ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$JOBS" -L 'unit|stability|fuzz' \
        -E '^(EarlyStop[.](StoppedRunIsThePrefixOfTheFullRun|SettleUntilArrestedStartsThePerturbationOnlyAfterArrest)|HardCases[.]StepNearStabilityLimitFrictional|HardCases[.]StepNearStabilityLimitFrictionless)$'
    ;;
  *) echo "usage: $0 run|test|setup" >&2; exit 2 ;;
esac
