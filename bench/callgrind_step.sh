#!/usr/bin/env bash
# Instruction (and optionally simulated cache-miss) counts of `Simulation::step`, which,
# unlike times, do not depend on the machine's load (docs/architecture.md, "Speed, third
# round"). Prints one line per thread.
#   bench/callgrind_step.sh JAMSIM SCENE.json STATE.h5 [THREADS [cache]]
# THREADS > 1: each thread's instructions inside its steps (JAMMAP_SPIN_US=0, so that
# waiting is sleeping, not counted spinning), to compare with one
# thread's: the work's own 2-thread ceiling is instructions(1) / max over threads.
# `cache`: also simulate this machine's L1d (48 KB) and L2 (1 MB, as callgrind's LL).
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 JAMSIM SCENE.json STATE.h5 [THREADS [cache]]" >&2
  exit 2
fi
jamsim=$(realpath "$1"); scene=$(realpath "$2"); state=$(realpath "$3"); threads=${4:-1}; mode=${5:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/jammap_callgrind.XXXXXX")
trap 'rm -rf "$work"' EXIT
opts=(--tool=callgrind --collect-atstart=no --callgrind-out-file="$work/cg.out")
if [ "$mode" = cache ]; then opts+=(--cache-sim=yes --I1=32768,8,64 --D1=49152,12,64 --LL=1048576,8,64); fi
if [ "$threads" -gt 1 ]; then
  opts+=(--separate-threads=yes "--toggle-collect=jammap::ThreadTeam::run<jammap::Simulation::steps_with*")
  export JAMMAP_SPIN_US=0  # the engine's barrier sleeps at once: waiting is not counted
else
  opts+=("--toggle-collect=jammap::Simulation::steps(*")
fi
(cd "$work" && valgrind "${opts[@]}" "$jamsim" run "$scene" --threads "$threads" --from "$state" -o out.h5 > log 2>&1) ||
  { cat "$work/log" >&2; exit 1; }
# With --separate-threads: cg.out-01 (thread 1), cg.out-02, ...; cg.out itself is empty.
for f in "$work"/cg.out*; do
  totals=$(callgrind_annotate "$f" 2>/dev/null | grep -m1 "PROGRAM TOTALS" | sed 's/ *PROGRAM TOTALS.*//' || true)
  case "$totals" in *[0-9]*) echo "$(basename "$f"): $totals" ;; esac
done
echo "(events: $(callgrind_annotate "$(ls "$work"/cg.out* | tail -1)" 2>/dev/null | grep -m1 '^Events shown' | sed 's/Events shown: *//' || true))"
