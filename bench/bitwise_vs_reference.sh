#!/usr/bin/env bash
# Bitwise check of a refactoring against a reference build (docs/architecture.md):
#   bench/bitwise_vs_reference.sh OLD_JAMSIM OLD_JAMANA NEW_JAMSIM NEW_JAMANA
# Both jamsims write the same small scenes (packings, jammed and flowing runs, mu = 0
# and 0.8, 1 and 2 threads, a rotate and a cycle protocol); each pair of files must be
# identical under h5diff but for /jammap/timing (wall clock) and the two attributes
# that name the writer's source revision (/h5md/creator version, /parameters git_sha),
# which bench/normalise_revision.c sets to "REVISION" in copies first (h5diff 1.10
# cannot exclude attributes). Both jamanas then analyse the same files, and their
# outputs must be byte-identical. Exit 0 if everything matched, 1 otherwise.
set -uo pipefail
if [ $# -ne 4 ]; then
  echo "usage: $0 OLD_JAMSIM OLD_JAMANA NEW_JAMSIM NEW_JAMANA" >&2
  exit 2
fi
OLD_SIM=$(realpath "$1"); OLD_ANA=$(realpath "$2"); NEW_SIM=$(realpath "$3"); NEW_ANA=$(realpath "$4")
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/jammap_bitwise.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
mkdir -p old new scenes norm out
h5cc -o normalise "$HERE/normalise_revision.c" || { echo "cannot build normalise_revision.c" >&2; exit 2; }
failures=0

# ---- scenes -----------------------------------------------------------------------
# Draft fidelity (k_n = 2e4, dt = t_c/25), an 8 x 8 x 6 slab: a few thousand steps each.
scene() {  # name phi mu protocol-json [t_max]
  cat > "scenes/$1.json" <<JSON
{"fidelity": "draft", "system": {"box": [8, 8, 6], "phi": $2, "seed": 7}, "contact": {"mu": $3},
 "prepare": {"t_grow": 2, "t_relax_max": 2}, "protocol": $4,
 "stop": {"t_max": ${5:-2}}, "output": {"series_interval": 0.01, "snapshot_interval": 0.5}}
JSON
}
# Packings (prepared frictionless whatever the scene's mu).
scene dense   0.64 0   '{"type": "constant", "sigma": 0.002}'
scene loose   0.50 0   '{"type": "constant", "sigma": 0.002}'
# Jammed: a small stress on the dense packing; flowing: a large one on the loose packing.
scene jammed_mu0    0.64 0   '{"type": "constant", "sigma": 0.002}'
scene jammed_mu08   0.64 0.8 '{"type": "constant", "sigma": 0.002}'
scene flowing_mu0   0.50 0   '{"type": "constant", "sigma": 0.5}'
scene flowing_mu08  0.50 0.8 '{"type": "constant", "sigma": 0.5}'
scene rotate_mu08   0.64 0.8 '{"type": "rotate", "sigma": 0.002, "delta_sigma": 0.001, "t_settle": 0.2, "t_ramp": 0.2, "t_hold": 0.5, "period": 1, "turns": 1}'
scene cycle_mu08    0.64 0.8 '{"type": "cycle", "sigma_max": 0.05, "rate": 0.05}'
# A run that prepares its own packing (no --from), and a protocol number its type ignores.
scene self_prepared 0.60 0.8 '{"type": "ramp", "sigma": 0.1, "rate": 0.2, "turns": 3}' 1

# Each jamsim runs in its own directory with the same relative paths, so that the
# paths a run file records (summary.source) are the same text.
run_both() {  # label, then jamsim arguments (output: LABEL.h5 in the side's directory)
  local label=$1; shift
  (cd old && "$OLD_SIM" "$@" -o "$label.h5" 2> "../out/$label.old.err") ||
    { echo "FAIL $label: old jamsim failed"; failures=$((failures + 1)); return; }
  (cd new && "$NEW_SIM" "$@" -o "$label.h5" 2> "../out/$label.new.err") ||
    { echo "FAIL $label: new jamsim failed"; failures=$((failures + 1)); return; }
  cp "old/$label.h5" "norm/$label.old.h5"; cp "new/$label.h5" "norm/$label.new.h5"
  ./normalise "norm/$label.old.h5" "norm/$label.new.h5"
  local report
  report=$(h5diff --exclude-path /jammap/timing "norm/$label.old.h5" "norm/$label.new.h5" 2>&1)
  local rc=$?
  if [ $rc -eq 0 ]; then
    echo "ok   h5diff $label"
  else
    echo "FAIL h5diff $label (rc $rc)"; echo "$report" | head -20
    failures=$((failures + 1))
  fi
}

echo "== jamsim: old $OLD_SIM vs new $NEW_SIM"
for p in dense loose; do
  run_both "packing_$p" prepare "../scenes/$p.json"
done
run_both packing_dense_threads2 prepare ../scenes/dense.json --threads 2
for threads in 1 2; do
  for r in jammed_mu0 jammed_mu08; do run_both "${r}_t$threads" run "../scenes/$r.json" --from packing_dense.h5 --threads $threads; done
  for r in flowing_mu0 flowing_mu08; do run_both "${r}_t$threads" run "../scenes/$r.json" --from packing_loose.h5 --threads $threads; done
done
run_both rotate_mu08 run ../scenes/rotate_mu08.json --from packing_dense.h5
run_both cycle_mu08 run ../scenes/cycle_mu08.json --from packing_dense.h5
run_both self_prepared run ../scenes/self_prepared.json
# A run from a run file (its final state), as the experiments start.
run_both from_run run ../scenes/jammed_mu08.json --from jammed_mu08_t1.h5

# ---- jamana: both versions on the same files --------------------------------------
echo "== jamana: old $OLD_ANA vs new $NEW_ANA, on the new engine's files and on the old's"
analyse_both() {  # label, then jamana arguments
  local label=$1; shift
  local key="out/ana_${label//[^A-Za-z0-9]/_}"
  "$OLD_ANA" "$@" > "$key.old" 2>&1; local rc_old=$?
  "$NEW_ANA" "$@" > "$key.new" 2>&1; local rc_new=$?
  if [ $rc_old -eq $rc_new ] && cmp -s "$key.old" "$key.new"; then
    echo "ok   jamana $label (exit $rc_new, $(wc -c < "$key.new") bytes)"
  else
    echo "FAIL jamana $label (exit old $rc_old, new $rc_new)"; diff "$key.old" "$key.new" | head -10
    failures=$((failures + 1))
  fi
}
for side in new old; do
  runs=()
  for threads in 1 2; do
    for r in jammed_mu0 jammed_mu08 flowing_mu0 flowing_mu08; do runs+=("$side/${r}_t$threads.h5"); done
  done
  for f in "${runs[@]}" "$side/self_prepared.h5" "$side/from_run.h5"; do
    analyse_both "classify $f" classify "$f"
    analyse_both "contacts $f" contacts "$f"
  done
  analyse_both "hessian $side/jammed_mu08_t1.h5" hessian "$side/jammed_mu08_t1.h5" --modes 4
  analyse_both "hessian $side/jammed_mu0_t1.h5" hessian "$side/jammed_mu0_t1.h5" --modes 4
  analyse_both "response $side/rotate_mu08.h5" response "$side/rotate_mu08.h5"
  analyse_both "cycle $side/cycle_mu08.h5" cycle "$side/cycle_mu08.h5"
  analyse_both "phase $side/*" phase "${runs[@]}"
  analyse_both "repro $side/jammed_mu08_t1 vs t2" repro "$side/jammed_mu08_t1.h5" "$side/jammed_mu08_t2.h5"
  analyse_both "contacts $side/packing_dense" contacts "$side/packing_dense.h5"
done
# jamana's own reproducibility check across the two engines (revision attributes normalised).
analyse_both "repro old vs new jammed_mu08_t1" repro norm/jammed_mu08_t1.old.h5 norm/jammed_mu08_t1.new.h5
analyse_both "repro old vs new rotate_mu08" repro norm/rotate_mu08.old.h5 norm/rotate_mu08.new.h5

if [ $failures -eq 0 ]; then
  echo "== all identical"
  exit 0
fi
echo "== $failures difference(s)"
exit 1
