#!/usr/bin/env bash
# The paper's experiments resumed from their compact summaries alone (docs/workflow.md,
# "Resuming the experiments on another machine"). A tiny experiments config (6x6x6 D slab,
# 3 rotate runs with a threshold state and a Hessian, 3 cycle runs, 1 constant run, 2
# packings) runs the `experiments` target; `experiments_summaries.py save` writes the
# compact set (no run file, packing, log or checkpoint); then
#   (a) in place: the run files and packings deleted, the set restored, `snakemake -n` has
#       no job that makes a run, a packing or a run's analysis, the second pass makes no run
#       file or packing, a third dry run has nothing to do, and every table and the
#       comparison page equal the first pass's (compare_tables.py: cost aside);
#   (b) a fresh results directory with only the set: the same dry run; `tables` there makes
#       the tables and the page (no run file) equal to the first pass's;
#   (c) a config whose cycle protocol differs (t_after): restored, its cycle runs are made
#       again and nothing else (a summarised run is one whose scene is this config's);
#       `tables` refuses it (exit 2, naming a run to make) and makes nothing;
#   (d) bad input: a missing set, a changed file, a manifest that is not JSON, a set of
#       another config (another box: no run shares its scene), a save over a directory that
#       is not a set: one line, exit 2, nothing copied.
# usage: test_experiments_resume.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "${1:-$REPO/build}" && pwd)
WORK=$(mktemp -d /tmp/jammap-expresume.XXXXXX)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$WORK"
cat > tiny.yaml <<'YAML'
name: tiny-resume
results: results/tiny
fidelity: draft
t_max: 5
grid: {phi: [0.64], sigma: [0.5], mu: [0.8], seeds: [1]}
scene:
  system: {box: [6, 6, 6]}
fit: {bootstrap: 20}
resources: {runtime: 5}
experiments:
  note: "tiny CI config: 6x6x6 D slab, seconds-long runs; tests resuming, not the physics"
  hessian: {phi: [0.64], rattler_min_contacts: [2]}
  response:
    sigma: 0.01
    seeds: [1]
    t_settle: 4
    settle: {until: arrested, max: 8, displacement: 1.0e-2, duration: 2}
    t_ramp: 1
    t_hold: 7
    period: 8
    t_after: 2
    smooth: 1
    paths: {phi: [0.64], delta_sigma: 1.0e-4}
    threshold: {phi: [0.64], delta_sigma: [1.0e-3]}
    open: {phi: [0.64], delta_sigma: 1.0e-4}
    rate_check: {phi: [0.64], delta_sigma: 1.0e-4}
  cycle:
    seeds: [1]
    t_ramp: 3
    t_after: 11
    sweeps:
      - {sigma_max: 5.0e-3, phi: [0.62, 0.64]}
    rate_check: {sigma_max: 5.0e-3, phi: [0.64]}
YAML
sed 's/^    t_after: 11$/    t_after: 12/' tiny.yaml > other.yaml
sed 's/box: \[6, 6, 6\]/box: [5, 5, 5]/' tiny.yaml > alien.yaml
grep -q "t_after: 12" other.yaml && grep -q "box: \[5, 5, 5\]" alien.yaml || fail "could not write the other configs"
SM=(/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --config build_dir="$BUILD")
ES=(/usr/bin/python3 "$REPO/workflow/scripts/experiments_summaries.py")
W=results/tiny/work
SAVED=$WORK/saved
# the rules that make a run, a packing or a run's analysis: none may run for a summarised run
MAKERS='^(rule|localrule) (rotate|rotate_settled|rotate_settled_scene|cycle|simulate|prepare|rotate_scene|cycle_scene|run_scene|prepare_scene|response|rotate_settle|response_threshold|hessian|cycle_analysis|contacts)[: ]'

# the first pass, and its compact set
mkdir a && cd a
"${SM[@]}" --configfile ../tiny.yaml --cores 2 experiments > first.log 2>&1 || { tail -40 first.log; fail "first pass"; }
mkdir -p ../first && cp -r results/tiny/tables ../first/ && mkdir ../first/page && cp results/tiny/paper-comparison.md ../first/page/
"${ES[@]}" save --dir "$SAVED" --configfile ../tiny.yaml --config build_dir="$BUILD" --cores 2 > save.log 2>&1 \
  || { cat save.log; fail "save"; }
cat save.log
[ -z "$(find "$SAVED" -name '*.h5' -o -name '*.log' -o -name '*.tsv' -o -name '*state*' -o -name '*timing*')" ] \
  || fail "the saved set holds run files, logs, benchmarks, timings or checkpoints"
/usr/bin/python3 - "$SAVED/SUMMARIES.json" <<'PY' || fail "manifest"
import json, sys
m = json.load(open(sys.argv[1]))
assert m["runs"] == {"rotate": 3, "cycle": 3, "runs": 1} and m["packings"] == 2 and m["thresholds"] == 1, m
assert not m["unfinished_runs"] and m["config_name"] == "tiny-resume", m
assert 0 < m["bytes_per_run"] < m["run_file_bytes"] / 7 / 10, m  # compact: < 1/10 of a run file
PY
[ -s "$SAVED/hessian/draft/phi~0.64/sigma~0.01/dsigma~0.0001/period~8/mu~0.8/seed~1/rattler~2.json" ] \
  || fail "the Hessian of the summarised run is not in the set"

# (a) in place: run files and packings gone, the set restored, the experiments again
# (the settled states of the shared settles too: like run files, the set does not hold them)
[ -n "$(find $W/settled -name '*.h5')" ] || fail "the first pass left no settled state (jamsim settle)"
find $W/rotate $W/cycle $W/runs $W/packings $W/settled -name '*.h5' -o -name '*.timing.json' | xargs rm -f
"${ES[@]}" restore --dir "$SAVED" --configfile ../tiny.yaml --config build_dir="$BUILD" > restore.log 2>&1 \
  || { cat restore.log; fail "(a) restore in place"; }
"${SM[@]}" --configfile ../tiny.yaml -n experiments > dry.log 2>&1 || { cat dry.log; fail "(a) dry run after the restore"; }
if grep -Eq "$MAKERS" dry.log; then
  fail "(a) finished runs or their analyses would be made again: $(grep -E '^(rule|localrule) ' dry.log | sort | uniq -c)"
fi
"${SM[@]}" --configfile ../tiny.yaml --cores 2 experiments > second.log 2>&1 || { tail -40 second.log; fail "(a) second pass"; }
[ -z "$(find $W -name '*.h5')" ] || fail "(a) run files or packings made again: $(find $W -name '*.h5' | head -3)"
"${SM[@]}" --configfile ../tiny.yaml -n experiments > again.log 2>&1
grep -q "Nothing to be done" again.log || { cat again.log; fail "(a) a third dry run has work to do"; }
mkdir -p ../second && cp -r results/tiny/tables ../second/ && mkdir ../second/page && cp results/tiny/paper-comparison.md ../second/page/
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" ../first/tables ../second/tables || fail "(a) the tables differ"
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" ../first/page ../second/page || fail "(a) the comparison page differs"
# the packings' phi scales came from their summaries (the packing files are gone), not NaN
/usr/bin/python3 -c "
import sys, pandas as pd
r = pd.read_csv('../second/tables/cycle_runs.csv', comment='#')
ok = r.phi_bulk.notna().all() and r.phi_outer_centres.between(0.3, 0.8).all()
# and each run's start state (normal stress, contacts at t = 0) came from its summary
ok = ok and r.start_normal_stress.notna().all() and (r.start_normal_stress >= 0).all() and r.start_contacts.notna().all()
sys.exit(0 if ok else 1)" || fail "(a) cycle_runs.csv lacks the packings' phi scales or the runs' start states after the restore"
(cd ../first && find . -type f | sort | while read -r f; do cmp -s "$f" "../second/$f" || echo "$f"; done) > ../bytes.txt
echo "tables not byte-identical (cost lines aside they are equal): $(wc -l < ../bytes.txt) $(tr '\n' ' ' < ../bytes.txt)"
grep -q "summarised runs without a run file not drawn" $W/logs/experiments/force_network.log \
  || fail "(a) the force-network figure does not say it left out the summarised run"
(cd "$SAVED" && find . -type f ! -name SUMMARIES.json | while read -r f; do cmp -s "$f" "$WORK/a/$W/$f" || echo "$f"; done) > ../changed.txt
[ ! -s ../changed.txt ] || fail "(a) restored files changed: $(head -3 ../changed.txt)"
echo "ok (a): restored in place, nothing made again, tables and page equal"

# (b) a fresh results directory: only the set
mkdir ../b && cd ../b
"${ES[@]}" restore --dir "$SAVED" --configfile ../tiny.yaml --config build_dir="$BUILD" > restore.log 2>&1 \
  || { cat restore.log; fail "(b) restore into a fresh directory"; }
"${SM[@]}" --configfile ../tiny.yaml -n experiments > dry.log 2>&1 || { cat dry.log; fail "(b) dry run"; }
if grep -Eq "$MAKERS" dry.log; then
  fail "(b) finished runs or their analyses would be made again: $(grep -E '^(rule|localrule) ' dry.log | sort | uniq -c)"
fi
grep -Eq "^(rule|localrule) (response_tables|cycle_tables|cycle_fit)[: ]" dry.log || fail "(b) the tables would not be made: $(cat dry.log)"
echo "ok (b): a fresh directory restored, only tables, fits and figures to make"
# ... and `tables` makes them (no jamsim: --allowed-rules), equal to the first pass's
"${ES[@]}" tables --dir "$SAVED" --configfile ../tiny.yaml --config build_dir="$BUILD" --cores 2 > tables.log 2>&1 \
  || { cat tables.log; fail "(b) tables"; }
[ -z "$(find $W -name '*.h5')" ] || fail "(b) tables made run files or packings: $(find $W -name '*.h5' | head -3)"
mkdir -p ../third/page && cp -r results/tiny/tables ../third/ && cp results/tiny/paper-comparison.md ../third/page/
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" ../first/tables ../third/tables || fail "(b) tables: the tables differ"
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" ../first/page ../third/page || fail "(b) tables: the page differs"
echo "ok (b): tables made the tables and the page from the set alone, equal to the first pass's"

# (c) the cycle protocol changed: restored, its cycle runs are made again, nothing else
mkdir ../c && cd ../c
"${ES[@]}" restore --dir "$SAVED" --configfile ../other.yaml --config build_dir="$BUILD" > restore.log 2>&1 \
  || { cat restore.log; fail "(c) restore under the changed protocol"; }
grep -q "3 runs of the set were made from another scene .* made again" restore.log || { cat restore.log; fail "(c) restore message"; }
"${SM[@]}" --configfile ../other.yaml -n experiments > dry.log 2>&1 || { cat dry.log; fail "(c) dry run"; }
[ "$(grep -Ec '^rule cycle:' dry.log)" -eq 3 ] || fail "(c) expected the 3 cycle runs of the changed protocol made again: $(grep -E '^(rule|localrule) ' dry.log | sort | uniq -c)"
if grep -Eq "^rule (rotate|rotate_settled|response|rotate_settle|response_threshold|hessian|simulate|contacts):" dry.log; then
  fail "(c) rotate or constant runs would be made again: $(grep -E '^(rule|localrule) ' dry.log | sort | uniq -c)"
fi
echo "ok (c): a changed protocol makes its 3 runs again, the other runs stay summarised"
# `tables` cannot make them without jamsim: refused, naming a missing run, nothing made
set +e; "${ES[@]}" tables --dir "$SAVED" --configfile ../other.yaml --config build_dir="$BUILD" --cores 2 > tables.log 2>&1
rc=$?; set -e
[ "$rc" -eq 2 ] || { cat tables.log; fail "(c) tables with 3 runs to make: exit $rc, expected 2"; }
grep -q "3 of the config's runs are in neither .* (first cycle/draft/phi~0.6.*): the campaign is not finished" tables.log \
  || { cat tables.log; fail "(c) tables: the refusal does not name the missing runs"; }
[ ! -e results/tiny/tables ] && [ -z "$(find $W -name '*.h5')" ] || fail "(c) tables made something before refusing"
echo "ok (c): tables refused: $(tail -1 tables.log)"

# (d) bad input: one line naming the problem, exit 2, nothing copied
mkdir ../d && cd ../d
expect_refusal() {  # NAME PATTERN ARGS...
  local name=$1 pattern=$2; shift 2
  set +e; "${ES[@]}" "$@" --config build_dir="$BUILD" > "$name.log" 2>&1; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { cat "$name.log"; fail "(d) $name: exit $rc, expected 2"; }
  [ "$(wc -l < "$name.log")" -eq 1 ] || { cat "$name.log"; fail "(d) $name: expected one line"; }
  grep -q -- "$pattern" "$name.log" || { cat "$name.log"; fail "(d) $name: the message does not say '$pattern'"; }
  [ ! -e results/tiny/work ] || fail "(d) $name: files were copied"
  echo "ok (d) $name: $(cat "$name.log")"
}
expect_refusal missing "no SUMMARIES.json" restore --dir "$WORK/nothing-here" --configfile ../tiny.yaml
cp -r "$SAVED" changed && echo '{"truncated": ' > "changed/summary/cycle/draft/phi~0.62/sigma_m~0.005/ramp~3/mu~0.8/seed~1.json"
expect_refusal changed "not the ones saved" restore --dir changed --configfile ../tiny.yaml
cp -r "$SAVED" badmanifest && echo "not json" > badmanifest/SUMMARIES.json
expect_refusal manifest "not a readable manifest" restore --dir badmanifest --configfile ../tiny.yaml
expect_refusal other "none of its runs is a run of config" restore --dir "$SAVED" --configfile ../alien.yaml
mkdir notaset && touch notaset/x
expect_refusal save-over "not a saved summary set" save --dir notaset --configfile ../tiny.yaml --cores 1
echo "test_experiments_resume: ok"
