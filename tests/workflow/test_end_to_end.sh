#!/usr/bin/env bash
# config/test.yaml end to end (6 short runs), then: tables sane and equal to the committed
# expected tables (tests/workflow/expected/test, cost and versions aside: compare_tables.py),
# a second dry run has nothing to do, one more seed schedules only the new runs, the repro
# target passes.
# usage: test_end_to_end.sh BUILD_DIR
#        JAMMAP_UPDATE_EXPECTED=1 test_end_to_end.sh BUILD_DIR   (after a change that alters
#        the engine's results: rewrites the expected tables; say why in the commit)
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
SM=(/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" --config build_dir="$BUILD")
WORK=$(mktemp -d /tmp/jammap-wf.XXXXXX)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$WORK"' EXIT
cd "$WORK"

"${SM[@]}" --profile "$REPO/workflow/profiles/local" --cores 2 > run.log 2>&1 || { tail -60 run.log; exit 1; }
/usr/bin/python3 "$REPO/tests/workflow/check_tables.py" results/test --config "$REPO/config/test.yaml"
EXPECTED=$REPO/tests/workflow/expected/test
if [ -n "${JAMMAP_UPDATE_EXPECTED:-}" ]; then
  rm -rf "$EXPECTED" && mkdir -p "$EXPECTED" && cp results/test/tables/*.csv results/test/tables/*.md \
    results/test/tables/*.json results/test/tables/*.yaml "$EXPECTED"/
  echo "test_end_to_end: expected tables rewritten in $EXPECTED"
fi
# The engine is deterministic for a build and thread count: the same regimes, t_jam, lines
# as committed. A difference here is a change of results (or a CPU on which the engine's
# vectorised clones round differently: the first differing rows are printed).
/usr/bin/python3 "$REPO/workflow/scripts/compare_tables.py" --ignore-versions "$EXPECTED" results/test/tables \
  || { echo "FAIL: config/test.yaml's tables differ from the committed $EXPECTED"; exit 1; }

"${SM[@]}" -n > dry.log 2>&1
grep -q "Nothing to be done" dry.log || { echo "FAIL: second dry run has work to do"; cat dry.log; exit 1; }

# Incremental: a third seed adds 3 runs (one per phi, in a new batch "seeds~3") and their
# 3 packings, nothing else is simulated again.
printf 'grid: {phi: [0.56, 0.6, 0.64], sigma: [0.5], mu: [0.8], seeds: [1, 2, 3]}\n' > more.yaml
/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" more.yaml \
  --config build_dir="$BUILD" -n > more.log 2>&1 || { cat more.log; exit 1; }
for rule in simulate_batch unbatch prepare classify contacts; do
  n=$(awk -v r=$rule '$1 == r {print $2; exit}' more.log)
  [ "$n" = 3 ] || { echo "FAIL: adding a seed schedules ${n:-0} $rule jobs, expected 3"; cat more.log; exit 1; }
done

/usr/bin/snakemake repro -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/test.yaml" --cores 2 --config build_dir="$BUILD" > repro.log 2>&1 || { echo "FAIL: repro target"; tail -40 repro.log; exit 1; }
grep -q '"identical": true' results/test/repro/report.json || { echo "FAIL: repro report"; cat results/test/repro/report.json; exit 1; }
echo "test_end_to_end: ok"
