#!/usr/bin/env bash
# Two runs of one scene with the same build and thread count write the same bytes
# (issue 17, item 3): a hash of the run file (as Snakemake, DVC or AiiDA take) is a
# reproducibility check. The wall clock goes beside the run file (RUN.timing.json),
# where it cannot shift the layout; it must be there, and differ in nothing but time.
set -euo pipefail
jamsim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat > scene.json <<'SCENE'
{"system": {"box": [5, 5, 4], "phi": 0.64, "seed": 4},
 "prepare": {"t_grow": 0.5, "t_relax_max": 0.5},
 "protocol": {"type": "constant", "sigma": 0.5},
 "stop": {"t_max": 0.5},
 "output": {"series_interval": 0.01, "snapshot_interval": 0.25, "checkpoint_interval": 0.25}}
SCENE
fail() { echo "FAIL: $*"; exit 1; }
hash() { sha256sum "$1" | cut -d' ' -f1; }

"$jamsim" prepare scene.json -o p-a.h5 > /dev/null
"$jamsim" prepare scene.json -o p-b.h5 > /dev/null
[ "$(hash p-a.h5)" = "$(hash p-b.h5)" ] || fail "two packings differ in bytes"
for threads in 1 2; do
  "$jamsim" run scene.json --threads $threads --from p-a.h5 -o r$threads-a.h5 > /dev/null
  "$jamsim" run scene.json --threads $threads --from p-a.h5 -o r$threads-b.h5 > /dev/null
  [ "$(hash r$threads-a.h5)" = "$(hash r$threads-b.h5)" ] || fail "two runs ($threads threads) differ in bytes"
  for f in p-a r$threads-a; do
    /usr/bin/python3 -c "import json, sys; t = json.load(open(sys.argv[1])); assert t['wall_seconds'] > 0" \
      $f.timing.json || fail "$f.timing.json: no wall clock beside the run file"
  done
  echo "threads $threads: run $(hash r$threads-a.h5 | head -c 12), identical"
done
# No wall clock inside: the file holds nothing that changes from one run to the next.
! h5ls -r r1-a.h5 | grep -q "^/jammap/timing" || fail "/jammap/timing is still in the run file"
echo "byte_identical: same bytes per thread count (1 and 2), timing in RUN.timing.json"
