#!/usr/bin/env bash
# A run killed with SIGKILL at any moment leaves no final file or a complete one,
# and `--resume` finishes it with the same physics content as an uninterrupted run.
# Also: two runs of the same scene have the same content and the same size
# (only the wall-clock group /jammap/timing differs).
set -euo pipefail
jamsim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat > scene.json <<'SCENE'
{"system": {"box": [8, 8, 6], "phi": 0.64, "seed": 2},
 "prepare": {"t_grow": 2, "t_relax_max": 3},
 "protocol": {"type": "constant", "sigma": 0.5},
 "stop": {"t_max": 8.0},
 "output": {"series_interval": 0.01, "snapshot_interval": 0.5, "checkpoint_interval": 0.25}}
SCENE

"$jamsim" run scene.json -o full.h5
"$jamsim" run scene.json -o again.h5
h5diff -q --exclude-path /jammap/timing full.h5 again.h5 || { echo "FAIL: two runs differ"; exit 1; }
[ "$(stat -c %s full.h5)" = "$(stat -c %s again.h5)" ] || { echo "FAIL: two runs differ in size"; exit 1; }

kills=0
for delay in 0.3 0.9 1.4 0.6 1.1 1.7 0.4 1.3 2.0 0.8 2.5 3.0 4.0 6.0 9.0; do
  "$jamsim" run scene.json --resume -o cut.h5 2>/dev/null & pid=$!
  sleep "$delay"
  if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
  wait "$pid" 2>/dev/null || true
  if [ -e cut.h5 ]; then
    # Whatever moment the kill hit, a file at the final path is complete.
    h5diff -q --exclude-path /jammap/timing full.h5 cut.h5 || { echo "FAIL: corrupt output after kill"; exit 1; }
    break
  fi
done
[ -e cut.h5 ] || "$jamsim" run scene.json --resume -o cut.h5
h5diff -q --exclude-path /jammap/timing full.h5 cut.h5 || { echo "FAIL: resumed run differs"; exit 1; }
[ ! -e cut.state.h5 ] || { echo "FAIL: checkpoint left after completion"; exit 1; }
[ "$kills" -ge 3 ] || { echo "FAIL: the test killed the run only $kills times"; exit 1; }
echo "kill_and_resume: $kills kills, resumed output identical in content"
