#!/usr/bin/env bash
# A run killed with SIGKILL leaves no final file or a complete one, and `--resume`
# continues it from its last checkpoint to the same physics content as an uninterrupted
# run. Also: two runs of the same scene have the same content and the same size.
#
# What makes this test able to fail:
# - each kill lands right after a *new* checkpoint has appeared (polled, so the test
#   does not depend on the machine's speed), and each killed process must have died of
#   the kill (exit 137): a resume that crashes on its own fails the test;
# - the final, completed resume must report the step it resumed at, > 0 and below the
#   run's last step, and must have simulated fewer steps than the whole run: a --resume
#   that ignored the checkpoint and restarted would fail here even though its output
#   would be identical (the engine is deterministic).
set -euo pipefail
jamsim=$1
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
cd "$work"
cat > scene.json <<'SCENE'
{"system": {"box": [8, 8, 6], "phi": 0.64, "seed": 2},
 "prepare": {"t_grow": 2, "t_relax_max": 3},
 "protocol": {"type": "constant", "sigma": 0.5},
 "stop": {"t_max": 8.0},
 "output": {"series_interval": 0.01, "snapshot_interval": 0.5, "checkpoint_interval": 0.25}}
SCENE

fail() { echo "FAIL: $*"; exit 1; }

"$jamsim" run scene.json -o full.h5
"$jamsim" run scene.json -o again.h5
h5diff -q full.h5 again.h5 || fail "two runs differ"
[ "$(stat -c %s full.h5)" = "$(stat -c %s again.h5)" ] || fail "two runs differ in size"

# The identity of the checkpoint file: it is replaced by a rename, so a new checkpoint
# is a new inode (or, on a filesystem that reuses inodes, a new modification time).
checkpoint_id() { stat -c '%i %Y.%y' cut.state.h5 2>/dev/null || echo none; }

kills=0
delays=(0 0.05 0.13)  # after the new checkpoint: some kills land inside the next write
for round in 1 2 3; do
  before=$(checkpoint_id)
  "$jamsim" run scene.json --resume -o cut.h5 2>/dev/null & pid=$!
  # Wait for this process to write a checkpoint of its own, then kill it.
  while kill -0 "$pid" 2>/dev/null && [ "$(checkpoint_id)" = "$before" ]; do sleep 0.01; done
  sleep "${delays[$((round - 1))]}"
  kill -9 "$pid" 2>/dev/null || true
  rc=0; wait "$pid" || rc=$?
  if [ "$rc" -eq 0 ]; then break; fi  # it finished before the kill landed
  [ "$rc" -eq 137 ] || fail "round $round: jamsim exited $rc on its own (not by the kill)"
  kills=$((kills + 1))
  [ -e cut.state.h5 ] || fail "round $round: no checkpoint after the kill"
  if [ -e cut.h5 ]; then
    # Whatever moment the kill hit, a file at the final path is complete.
    h5diff -q full.h5 cut.h5 || fail "corrupt output after kill"
    break
  fi
done
[ "$kills" -ge 1 ] || fail "no kill landed while a checkpoint existed"

if [ ! -e cut.h5 ]; then
  "$jamsim" run scene.json --resume -o cut.h5
  # The completing process must have started from a checkpoint, not from scratch.
  /usr/bin/python3 - <<'PY' || fail "the completing --resume did not continue from the checkpoint"
import json, sys
with open("cut.timing.json") as f:  # jamsim's wall clock, beside the run file
    timing = json.load(f)
resumed, simulated = timing.get("resumed_at_step"), timing["steps"]
with open("full.timing.json") as f:
    total = json.load(f)["steps"]
print(f"resumed at step {resumed}, simulated {simulated} of {total} steps")
sys.exit(0 if resumed is not None and 0 < resumed < total and simulated < total else 1)
PY
fi
h5diff -q full.h5 cut.h5 || fail "resumed run differs"
[ ! -e cut.state.h5 ] || fail "checkpoint left after completion"
echo "kill_and_resume: $kills kills, each after a new checkpoint; resumed output identical in content"
