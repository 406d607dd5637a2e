#!/usr/bin/env bash
# SIGTERM, SIGINT and SIGHUP end jamsim cleanly (issue 19): one line saying what
# happened, exit 128 + the signal's number, no temporary or half-written file, and, when
# checkpoints are on, a final checkpoint from which --resume continues to the run an
# uninterrupted one writes (h5diff: same content).
#
# Each signal is sent once the process has shown it is running (its first checkpoint,
# or a moment into the preparation), so the test does not depend on the machine's
# speed; a process that ends before the signal lands fails the test.
set -euo pipefail
jamsim=$1
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
cd "$work"
cat > scene.json <<'SCENE'
{"system": {"box": [6, 6, 5], "phi": 0.64, "seed": 3},
 "prepare": {"t_grow": 1, "t_relax_max": 1},
 "protocol": {"type": "constant", "sigma": 0.5},
 "stop": {"t_max": 4.0},
 "output": {"series_interval": 0.01, "snapshot_interval": 0.5, "checkpoint_interval": 0.25}}
SCENE
sed 's/, "checkpoint_interval": 0.25//' scene.json > no_checkpoints.json
fail() { echo "FAIL: $*"; exit 1; }
# Job control on: a non-interactive shell starts background jobs with SIGINT ignored,
# and jamsim (rightly) leaves an ignored signal ignored.
set -m
# Waits until process $1 catches signal number $2 (its handler is installed): a signal
# sent earlier would meet the default action, and the test would depend on the speed.
wait_for_handler() {
  local mask
  while kill -0 "$1" 2>/dev/null; do
    mask=$(sed -n 's/^SigCgt:[[:space:]]*//p' /proc/"$1"/status 2>/dev/null || echo 0)
    (( (16#${mask:-0} >> ($2 - 1)) & 1 )) && return 0
    sleep 0.01
  done
  return 1
}
no_temporaries() { ! ls ./*.tmp.* >/dev/null 2>&1 || fail "$1: temporary file left: $(ls ./*.tmp.*)"; }

"$jamsim" prepare scene.json -o pack.h5 > /dev/null
"$jamsim" run scene.json --from pack.h5 -o reference.h5 > /dev/null

# SIGTERM (a batch system's time limit) with checkpoints on.
"$jamsim" run scene.json --from pack.h5 -o cut.h5 > /dev/null 2> err & pid=$!
while kill -0 $pid 2>/dev/null && [ ! -e cut.state.h5 ]; do sleep 0.01; done
first=$(stat -c '%i %Y.%y' cut.state.h5)
kill -TERM $pid
rc=0; wait $pid || rc=$?
[ "$rc" -eq 143 ] || { cat err; fail "SIGTERM: exit $rc, expected 143"; }
[ "$(wc -l < err)" -eq 1 ] || { cat err; fail "SIGTERM: expected one line on stderr"; }
grep -q "interrupted by SIGTERM at t = .*checkpoint cut.state.h5 written: rerun with --resume" err ||
  { cat err; fail "SIGTERM: the message does not say what happened"; }
[ ! -e cut.h5 ] || fail "SIGTERM: a run file was written"
[ "$(stat -c '%i %Y.%y' cut.state.h5)" != "$first" ] || fail "SIGTERM: no final checkpoint written"
no_temporaries SIGTERM
step=$(sed -n 's/.*(step \([0-9]*\) of.*/\1/p' err)
"$jamsim" run scene.json --from pack.h5 --resume -o cut.h5 > resumed.txt
grep -q "resumed at step $step)" resumed.txt || fail "resume did not start at the signal's step $step: $(cat resumed.txt)"
h5diff -q reference.h5 cut.h5 || fail "the resumed run differs from the uninterrupted one"
[ ! -e cut.state.h5 ] || fail "checkpoint left after completion"

# SIGINT (Ctrl-C) without checkpoints: nothing is left, and the message says so.
"$jamsim" run no_checkpoints.json --from pack.h5 -o plain.h5 > progress.txt 2> err & pid=$!
wait_for_handler $pid 2 || fail "SIGINT: jamsim ended before catching SIGINT"
sleep 0.2
kill -INT $pid
rc=0; wait $pid || rc=$?
[ "$rc" -eq 130 ] || { cat err; fail "SIGINT: exit $rc, expected 130"; }
grep -q "interrupted by SIGINT .*no checkpoint" err || { cat err; fail "SIGINT: the message does not say what happened"; }
[ ! -e plain.h5 ] && [ ! -e plain.state.h5 ] || fail "SIGINT: a file was left"
no_temporaries SIGINT

# SIGHUP during a preparation.
"$jamsim" prepare scene.json -o packing.h5 > /dev/null 2> err & pid=$!
wait_for_handler $pid 1 || fail "SIGHUP: jamsim ended before catching SIGHUP"
kill -HUP $pid
rc=0; wait $pid || rc=$?
[ "$rc" -eq 129 ] || { cat err; fail "SIGHUP: exit $rc, expected 129"; }
grep -q "interrupted by SIGHUP during the preparation" err || { cat err; fail "SIGHUP: the message does not say what happened"; }
[ ! -e packing.h5 ] || fail "SIGHUP: a packing was left"
no_temporaries SIGHUP
# A signal ignored at start stays ignored (nohup): the run completes.
nohup "$jamsim" run no_checkpoints.json --from pack.h5 -o nohup.h5 > /dev/null 2>&1 & pid=$!
sleep 0.5
kill -HUP $pid 2>/dev/null || true
rc=0; wait $pid || rc=$?
[ "$rc" -eq 0 ] && [ -e nohup.h5 ] || fail "under nohup, SIGHUP ended the run (exit $rc)"
echo "signals: TERM 143 (checkpoint, resumed at step $step, identical), INT 130, HUP 129; nothing left behind"
