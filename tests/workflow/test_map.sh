#!/usr/bin/env bash
# The mapping mode end to end on config/test-map.yaml (3 coarse runs + 2 rounds of 2, 30 tau
# on a 6 x 6 x 6 D slab): a dry run makes nothing; rounds are recorded; an interrupted mapping resumed, and a
# mapping whose rounds are recomputed from the same finished runs, propose the same
# points; a second invocation of a finished mapping has nothing to do; a sigma added later
# starts with its coarse points and every finished run is reused.
# usage: test_map.sh BUILD_DIR     (exit 77 = skipped: this jamana has no `propose`)
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:-$REPO/build}" && pwd)
WORK=$(mktemp -d /tmp/jammap-map.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
MAP=(/usr/bin/python3 "$REPO/workflow/scripts/map.py" --configfile "$REPO/config/test-map.yaml"
     --config build_dir="$BUILD" --cores 2)
R=results/test-map/work/map
fail() { echo "FAIL: $*"; exit 1; }

# 0. a dry run (Snakemake's -n, passed through) lists round 0's runs and makes none
"${MAP[@]}" -n > dry.log 2>&1 || { cat dry.log; fail "dry run"; }
grep -q "map: dry run: the runs of round 0" dry.log || fail "dry run did not say what it shows"
[ -z "$(find results -name '*.h5' 2>/dev/null)" ] || fail "the dry run made run files"
[ ! -e $R/round-1.json ] || fail "the dry run decided a round"

# 1. interrupted after round 1 has run
"${MAP[@]}" --stop-after 1 > first.log 2>&1 || { cat first.log; fail "first invocation"; }
[ -e $R/round-0.json ] && [ -e $R/round-1.json ] || fail "rounds 0 and 1 not recorded"
[ ! -e $R/round-2.json ] || fail "round 2 recorded although stopped after round 1"
cp $R/round-1.json interrupted-round-1.json

# 2. resumed to the end
"${MAP[@]}" > resume.log 2>&1 || { cat resume.log; fail "resumed invocation"; }
grep -q "map: stop after round" resume.log || fail "no stop reason printed"
cmp -s interrupted-round-1.json $R/round-1.json || fail "resuming changed round 1"
last=$(ls $R/round-*.json | sed 's/.*round-//; s/.json//' | sort -n | tail -1)
[ "$last" -ge 2 ] || fail "fewer than 3 rounds recorded"
python3 - "$R/round-$last.json" <<'PY' || fail "last round has no stop"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["stop"] and r["stop"]["why"] in ("budget", "precision", "max_rounds", "stalled"), r["stop"]
assert all(not t["points"] for t in r["targets"])
PY
for f in results/test-map/tables/map_rounds.csv results/test-map/tables/map_lines.csv \
         results/test-map/tables/phase_lines.csv results/test-map/figures/convergence.png; do
  [ -s "$f" ] || fail "$f missing"
done
runs=$(grep -vc '^#' results/test-map/tables/runs.csv); [ "$runs" -eq 8 ] || fail "runs.csv: $((runs - 1)) runs, expected 7"

# 3. the same finished runs propose the same points: drop rounds >= 1 and decide again
mkdir saved && cp $R/round-*.json saved/
rm $R/round-[1-9]*.json
"${MAP[@]}" > again.log 2>&1 || { cat again.log; fail "recomputing rounds"; }
for f in saved/round-*.json; do cmp -s "$f" "$R/$(basename "$f")" || fail "$(basename "$f") differs when recomputed"; done
if grep -q "^rule simulate\|^rule prepare" again.log; then fail "recomputing rounds ran jamsim again"; fi

# 4. a second invocation of a finished mapping has nothing to do
touch -d '2000-01-01' $R/round-*.json
"${MAP[@]}" > second.log 2>&1 || { cat second.log; fail "second invocation"; }
grep -q "map: finished in round $last" second.log || fail "second invocation did not say it was finished"
[ -z "$(find $R -name 'round-*.json' -newer "$REPO/config/test-map.yaml")" ] || fail "second invocation wrote a round"
if grep -q "^rule \|^localrule " second.log; then fail "second invocation ran jobs: $(grep '^rule \|^localrule ' second.log | sort | uniq -c)"; fi
/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test-map.yaml" --config build_dir="$BUILD" -n \
  | grep -q "Nothing to be done" || fail "snakemake -n has jobs after a finished mapping"

# 5. a sigma added later: its coarse start in the next round, every finished run reused
sed 's/budget: {runs: 7}/budget: {runs: 10}/; s/^    - {sigma: 0.5, mu: 0.8, phi: \[0.55, 0.65\]}/&\n    - {sigma: 0.3, mu: 0.8, phi: [0.55, 0.65]}/' \
  "$REPO/config/test-map.yaml" > two.yaml
grep -q "sigma: 0.3" two.yaml || fail "could not write the two-target config"
find results/test-map/work/runs -name '*.h5' -printf '%p %T@\n' | sort > runs-before.txt
/usr/bin/python3 "$REPO/workflow/scripts/map.py" --configfile two.yaml --config build_dir="$BUILD" --cores 2 > two.log 2>&1 \
  || { cat two.log; fail "adding a sigma"; }
find results/test-map/work/runs -name '*.h5' -printf '%p %T@\n' | sort > runs-after.txt
[ -z "$(comm -23 runs-before.txt runs-after.txt)" ] || fail "a finished run was made again or removed after adding a sigma"
# (round $last only recorded the stop, which the new settings decide again: it becomes the next round)
python3 - $R/round-$last.json <<'PY' || fail "the added sigma's coarse start is not in the next round"
import json, sys
r = json.load(open(sys.argv[1]))
new = [t for t in r["targets"] if t["sigma"] == 0.3]
old = [t for t in r["targets"] if t["sigma"] == 0.5]
assert new and new[0]["reason"] == "coarse start" and new[0]["points"], r
assert old and old[0]["lines"], r  # the finished sigma was estimated from its finished runs
PY
echo "ok: $((last + 1)) rounds, resume and recompute propose the same points, second invocation does nothing, an added sigma reuses every run"
