#!/usr/bin/env bash
# A mapping resumed on a "fresh machine" from its compact summaries alone (docs/workflow.md,
# "Resuming a mapping on another machine"). A small mapping (config/test-map.yaml with one
# proposal per round and a budget of 5 runs: 3 coarse, then 1, 1) runs the coarse round and
# round 1 (--stop-after 1); --save-summaries writes the compact set (no run file, packing,
# log or checkpoint); a fresh results directory gets only that set (--restore-summaries)
# and resumes. Asserted:
#   (a) nothing is made again for the finished runs: `snakemake -n` has nothing to do after
#       the restore, the resumed mapping runs jamsim (prepare, simulate) only for the new
#       run, and the restored classify/contacts/cost files are untouched;
#   (b) round 2 (the first decided after the restore) is byte-identical to the one the
#       original mapping, continued with all its files, decides;
#   (c) the final tables equal the original's (compare_tables.py: cost aside);
# and a run extended (`extend`) from a summarised run whose file is gone is made from its
# packing, prepared again, while the summarised runs stay summarised in runs.csv.
# usage: test_map_resume.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:-$REPO/build}" && pwd)
WORK=$(mktemp -d /tmp/jammap-resume.XXXXXX)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir "$WORK/a" "$WORK/b" "$WORK/c"
CONF=$WORK/resume.yaml
sed 's/^name: test-map/name: test-map-resume/; s/budget: {runs: 7}/budget: {runs: 5}/; s/^  batch: 2/  batch: 1/' \
  "$REPO/config/test-map.yaml" > "$CONF"
grep -q "budget: {runs: 5}" "$CONF" && grep -q "^  batch: 1" "$CONF" || fail "could not write the test config"
MAP=(/usr/bin/python3 "$REPO/workflow/scripts/map.py" --configfile "$CONF" --config build_dir="$BUILD")
SM=(/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$CONF" --config build_dir="$BUILD")
W=results/test-map/work
SAVED=$WORK/saved

# the original mapping: coarse round and round 1, then its compact set
cd "$WORK/a"
"${MAP[@]}" --cores 2 --stop-after 1 > first.log 2>&1 || { tail -40 first.log; fail "first invocation"; }
[ -e $W/map/round-1.json ] && [ ! -e $W/map/round-2.json ] || fail "expected rounds 0 and 1 recorded"
"${MAP[@]}" --save-summaries "$SAVED" > save.log 2>&1 || { cat save.log; fail "--save-summaries"; }
cat save.log
[ -z "$(find "$SAVED" -name '*.h5' -o -name '*.log' -o -name '*.tsv' -o -name '*state*')" ] \
  || fail "the saved set holds run files, logs, benchmarks or checkpoints"
/usr/bin/python3 - "$SAVED/SUMMARIES.json" <<'PY' || fail "manifest"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["runs"] == 4 and m["packings"] == 4 and not m["unfinished_runs"], m
assert 0 < m["bytes_per_run"] < m["run_file_bytes"] / m["runs"] / 10, m  # compact: < 1/10 of a run file
PY

# The fresh machine: only the saved set, restored into a new results directory (b), and
# resumed, beside the original continued with all its files (a) and an extension of a
# summarised run (c); the three side by side.
fresh() {
  cd "$WORK/b"
  "${MAP[@]}" --restore-summaries "$SAVED" > restore.log 2>&1 || { cat restore.log; fail "--restore-summaries"; }
  "${SM[@]}" -n map_runs all > dry.log 2>&1 || { cat dry.log; fail "dry run after the restore"; }
  grep -q "^map_runs\b" dry.log && fail "(a) after the restore, map_runs has work to do: $(cat dry.log)"
  if grep -Eq "^(rule|localrule) (prepare|simulate|classify|contacts|prepare_scene|run_scene)[: ]" dry.log; then
    fail "(a) finished runs would be made again: $(grep -E '^(rule|localrule) ' dry.log | sort | uniq -c)"
  fi
  "${MAP[@]}" --cores 2 > resumed.log 2>&1 || { tail -40 resumed.log; fail "the resumed mapping"; }
}
extension() {
  cd "$WORK/c"
  "${MAP[@]}" --restore-summaries "$SAVED" > restore.log 2>&1 || { cat restore.log; fail "--restore-summaries (c)"; }
  /usr/bin/python3 - $W/map/round-1.json $W/map/round-2.json <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r["round"] = 2
for t in r["targets"]:
    t["points"], t["extend"] = [], [{"phi": 0.6, "seed": 1, "t_max": 60.0}]
json.dump(r, open(sys.argv[2], "w"))
PY
  "${SM[@]}" --cores 2 map_runs results/test-map/tables/runs.csv > extend.log 2>&1 || { tail -40 extend.log; fail "the extension"; }
}
(cd "$WORK/a" && "${MAP[@]}" --cores 2 > continued.log 2>&1) & original=$!
(fresh) & resumed=$!
(extension) & extended=$!
wait $original || { tail -40 "$WORK/a/continued.log"; fail "the original mapping continued"; }
wait $resumed || exit 1
wait $extended || exit 1

cd "$WORK/b"
cmp "$WORK/a/$W/map/round-2.json" $W/map/round-2.json || fail "(b) round 2 of the resumed mapping differs from the original's"
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" "$WORK/a/results/test-map/tables" results/test-map/tables \
  || fail "(c) the resumed mapping's tables differ from the original's"
# jamsim ran in the resumed mapping only for the run of round 2 (its packing and the run)
sims=$(find $W/logs/simulate $W/logs/prepare -name '*.log' 2>/dev/null | wc -l)
[ "$sims" -eq 2 ] || fail "(a) the resumed mapping ran jamsim $sims times, expected 2 (round 2's packing and run)"
[ "$(find $W/runs -name '*.h5' | wc -l)" -eq 1 ] || fail "(a) run files made again"
(cd "$SAVED" && find . -type f ! -name SUMMARIES.json | while read -r f; do
   cmp -s "$f" "$WORK/b/$W/$f" || echo "$f"; done) > changed.txt
[ ! -s changed.txt ] || fail "(a) restored files changed: $(head -3 changed.txt)"
grep -q "summarised runs without a run file left out" $W/logs/figures/velocity_by_regime.log \
  || fail "the velocity figure does not say it left out the summarised runs"

cd "$WORK/c"
for rule in prepare simulate classify contacts; do
  n=$(grep -Ec "^rule $rule:" extend.log || true)
  [ "$n" -eq 1 ] || fail "the extension ran $n $rule jobs, expected 1"
done
[ -s $W/runs/draft-t60/phi~0.6/sigma~0.5/mu~0.8/seed~1.h5 ] || fail "the extended run file is missing"
/usr/bin/python3 - results/test-map/tables <<'PY' || fail "runs.csv with an extension of a summarised run"
import json, sys
import pandas as pd
d = sys.argv[1]
runs = pd.read_csv(f"{d}/runs.csv", comment="#")
prov = json.load(open(f"{d}/provenance.json"))
assert len(runs) == 4 and prov["superseded_runs"] == 1, (len(runs), prov)
assert runs[runs.phi == 0.6].t_max.tolist() == [60.0], runs
PY
echo "ok: resumed from $(find "$SAVED" -type f | wc -l) saved files, nothing made again, round 2 and the tables as the original's, an extension of a summarised run made"
