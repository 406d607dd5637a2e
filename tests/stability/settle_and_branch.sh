#!/usr/bin/env bash
# One settle, many delta_sigma (docs/architecture.md): `jamsim settle` runs a rotate scene's
# gated settle to its end and writes the state there; `jamsim run --settled` continues it
# under any delta_sigma and schedule. Asserts:
# - a run continued from the shared state is h5diff-identical to the same scene run on its
#   own, for the delta_sigma the state was settled with, for another one, and for another
#   one with another schedule (t_ramp, t_hold, period, turns, t_max), with a settle
#   that ends by the arrest test after t_settle, with one that runs to settle.max, with
#   the settle's last step a snapshot and a checkpoint step, on two threads, and for a run
#   whose stop.t_max lies less than a series interval after t_settle;
# - it simulated only the steps after the settle (its timing names the state and the step);
# - refusals, one line each, nothing written: a scene that differs in more than
#   delta_sigma and the schedule (sigma; t_settle), a settle that does not wait for the arrest test, a checkpoint whose settle
#   has not ended, --from with --settled, a different --threads.
set -euo pipefail
jamsim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }

# the schedule after the settle (delta_sigma's ramp, the turns, the run's end), and another
SCHEDULE='"t_ramp":1,"t_hold":5,"period":6,"turns":1},"stop":{"t_max":13}'
SCHEDULE2='"t_ramp":2,"t_hold":6,"period":3,"turns":2},"stop":{"t_max":14}'
scene() {  # [SCHEDULE=...] scene DELTA_SIGMA SIGMA BAND MAX [CHECKPOINT_INTERVAL [SNAPSHOT_INTERVAL]]
  printf '{"contact":{"mu":0.8},"fidelity":"draft","protocol":{"type":"rotate","sigma":%s,"delta_sigma":%s,"t_settle":2,"settle":{"until":"arrested","displacement":%s,"duration":1,"max":%s},'"$SCHEDULE"',"output":{"checkpoint_interval":%s,"snapshot_interval":%s},"system":{"box":[6,6,5],"phi":0.64,"seed":3},"prepare":{"t_grow":2,"t_relax_max":3}}\n' \
    "$2" "$1" "$3" "$4" "${5:-0}" "${6:-0}"
}
"$jamsim" prepare <(scene 1e-4 0.01 1e-2 6) -o packing.h5 > /dev/null

one_case() {  # one_case NAME SIGMA BAND MAX CHECKPOINT_INTERVAL SNAPSHOT_INTERVAL THREADS
  local name=$1 sigma=$2 band=$3 max=$4 checkpoints=$5 snapshots=$6 threads=$7
  scene 1e-4 "$sigma" "$band" "$max" "$checkpoints" "$snapshots" > a.json
  scene 3e-3 "$sigma" "$band" "$max" "$checkpoints" "$snapshots" > b.json
  SCHEDULE=$SCHEDULE2 scene 3e-3 "$sigma" "$band" "$max" "$checkpoints" "$snapshots" > c.json
  local T=(--threads "$threads") x
  for x in a b c; do "$jamsim" run $x.json --from packing.h5 "${T[@]}" -o $x.h5 > /dev/null; done
  rm -f state*
  "$jamsim" settle a.json --from packing.h5 "${T[@]}" -o state.h5 > settle.log
  grep -q "jamsim settle: wrote state.h5" settle.log || fail "$name: $(cat settle.log)"
  [ "$(ls state*)" = state.h5 ] || fail "$name: settle wrote more than its state: $(ls state*)"
  for x in a b c; do
    "$jamsim" run $x.json --settled state.h5 "${T[@]}" -o $x-shared.h5 > /dev/null
    h5diff -q $x.h5 $x-shared.h5 || fail "$name: $x continued from the shared settle differs from $x run on its own"
  done
  /usr/bin/python3 - "$name" <<'PY' || fail "$name: the continued runs did not start at the settle's end"
import json, sys
for x in "bc":
    own, shared = (json.load(open(f)) for f in (f"{x}.timing.json", f"{x}-shared.timing.json"))
    step = shared["settled_at_step"]
    assert shared["settled_state"] == "state.h5" and 0 < step < own["steps"], shared
    assert shared["steps"] == own["steps"] - step, (x, shared["steps"], own["steps"], step)
summary = json.loads(__import__("h5py").File("b.h5")["jammap"].attrs["summary"])
settle_end, arrested = summary["settle_end"], summary["settle_arrested"]
# the settle ended by the arrest test well after t_settle = 2, or at settle.max
if sys.argv[1].startswith("arrested"):
    assert arrested and 2.5 < settle_end < 7.9, (arrested, settle_end)
else:
    assert not arrested and abs(settle_end - 5) < 0.02, (arrested, settle_end)
print(f"{sys.argv[1]}: settle ended at t = {settle_end:.4g}, continued from step {step} of {own['steps']}")
PY
}
one_case arrested 0.02 1e-4 8 0 0 1
one_case at_max 0.02 1e-9 5 0 0 1
# the arrested settle's last step (8192 here) on a snapshot step (every 1024) and a periodic
# checkpoint step (every 2048), with two threads
dt=$(/usr/bin/python3 -c 'import h5py, json; print(repr(json.loads(h5py.File("b.h5")["jammap"].attrs["summary"])["dt"]))')
every() { /usr/bin/python3 -c "print(repr($1 * $dt))"; }
one_case arrested_outputs 0.02 1e-4 8 "$(every 2048)" "$(every 1024)" 2
/usr/bin/python3 -c 'import json; t = json.load(open("b-shared.timing.json")); assert t["settled_at_step"] % 2048 == 0, t' \
  || fail "the third case's settle did not end on a checkpoint step"

# a run that ends soon after its settle: stop.t_max - t_settle = 0.3 tau, below one series
# interval (1 tau), and a settle that runs to settle.max = 6.5 (between two rows). The settle
# ends at the row of t ~ 7 whatever stop.t_max is, so this scene run on its own completes, and
# is the run continued from a state settled with stop.t_max = 13
scene 1e-4 0.02 1e-9 6.5 | sed 's/"output":{/"output":{"series_interval":1,/' > long.json
sed 's/"t_max":13/"t_max":2.3/' long.json > brief.json
"$jamsim" settle long.json --from packing.h5 -o long-state.h5 > settle.log || fail "brief: $(cat settle.log)"
grep -Eq "the settle ended at t = (6\.99[0-9]*|7) tau" settle.log || fail "brief: the settle did not end at the row of t = 7: $(cat settle.log)"
"$jamsim" run brief.json --from packing.h5 -o brief.h5 > brief.log 2>&1 || fail "brief: run on its own: $(cat brief.log)"
"$jamsim" run brief.json --settled long-state.h5 -o brief-shared.h5 > brief.log 2>&1 || fail "brief: continued: $(cat brief.log)"
h5diff -q brief.h5 brief-shared.h5 || fail "brief: continued from the shared settle differs from the run on its own"
echo "brief: a run 0.3 tau longer than t_settle settled to t ~ 7 and ended 0.3 tau later, alike both ways"

refuse() {  # refuse WHAT EXPECTED_TEXT COMMAND...
  local what=$1 text=$2; shift 2
  rm -f out.h5
  if "$@" > refuse.log 2>&1; then fail "$what accepted"; fi
  [ "$(wc -l < refuse.log)" = 1 ] || fail "$what: not one line: $(cat refuse.log)"
  grep -qF -- "$text" refuse.log || fail "$what: $(cat refuse.log)"
  [ ! -e out.h5 ] || fail "$what: wrote out.h5"
  echo "ok refused $what: $(cat refuse.log)"
}
# (state.h5 is the third case's: two threads; other.json differs from a.json in sigma alone)
scene 1e-4 0.03 1e-4 8 "$(every 2048)" "$(every 1024)" > other.json
[ "$(diff <(tr , '\n' < a.json) <(tr , '\n' < other.json) | grep -c '^>')" = 1 ] || fail "other.json differs in more than sigma"
refuse "another sigma" "settled state of a different scene" "$jamsim" run other.json --settled state.h5 -o out.h5
sed 's/"t_settle":2,/"t_settle":1,/' a.json > early.json  # t_settle: when the arrest test may end the settle
refuse "another t_settle" "may differ only in protocol.delta_sigma, t_ramp, t_hold, period, turns and stop.t_max" \
  "$jamsim" run early.json --settled state.h5 -o out.h5
sed 's/"until":"arrested"/"until":"time"/' a.json > timed.json
sed 's/"t_max":13/"t_max":2/' a.json > ends.json
refuse "a settle scene that ends with its settle" "stop.t_max: jamsim settle needs a number > protocol.t_settle = 2" \
  "$jamsim" settle ends.json --from packing.h5 -o out.h5
refuse "a timed settle" "no settle that waits for the arrest test" "$jamsim" settle timed.json --from packing.h5 -o out.h5
refuse "--from and --settled" "--from and --settled both given" "$jamsim" run a.json --from packing.h5 --settled state.h5 -o out.h5
refuse "another --threads" "settled with --threads 2" "$jamsim" run a.json --settled state.h5 --threads 1 -o out.h5
# a checkpoint of a run still settling: the fault hook ends it (exit 3) at t ~ 1.3 tau, the
# checkpoint of t = 0.5 kept, its settle (band 1e-9: never quiet) not ended
scene 1e-4 0.02 1e-9 5 0.5 > slow.json
rc=0; JAMMAP_FAULT_NAN_AT_STEP=2000 "$jamsim" run slow.json --from packing.h5 -o slow.h5 > /dev/null 2>&1 || rc=$?
[ "$rc" = 3 ] && [ -e slow.state.h5 ] || fail "no checkpoint to test with (exit $rc)"
refuse "an unsettled checkpoint" "not a settled state" "$jamsim" run slow.json --settled slow.state.h5 -o out.h5
echo "settle_and_branch: ok"
