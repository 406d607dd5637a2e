#!/usr/bin/env bash
# A dry run of config/paper.yaml lists the expected number of jobs:
#   per run (phi, sigma, mu, seed): run_scene, simulate, classify, contacts   4
#   per packing (phi, seed): prepare_scene, prepare                           2
#   per (sigma, mu): fit_table and fit for two laws                           4
#   once: phase_list, phase, runs_table, phase_tables, 4 figures, all         9
# usage: test_paper_dryrun.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
WORK=$(mktemp -d /tmp/jammap-wf.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
expected=$(/usr/bin/python3 - "$REPO/config/paper.yaml" <<'PY'
import sys, yaml
g = yaml.safe_load(open(sys.argv[1]))["grid"]
seeds = len(g["seeds"]) if isinstance(g["seeds"], list) else g["seeds"]["count"]
phi, sigma, mu = len(g["phi"]), len(g["sigma"]), len(g["mu"])
print(4 * phi * sigma * mu * seeds + 2 * phi * seeds + 4 * sigma * mu + 9)
PY
)
/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/paper.yaml" \
  --config build_dir="$BUILD" -n --quiet > dry.log 2>&1 || { cat dry.log; exit 1; }
total=$(awk '$1 == "total" {print $2; exit}' dry.log)
[ "$total" = "$expected" ] || { echo "FAIL: paper grid dry run lists ${total:-no} jobs, expected $expected"; cat dry.log; exit 1; }
sims=$(awk '$1 == "simulate" {print $2; exit}' dry.log)

# Batched (batch.seeds = 4): 10 seeds make chunks of 4, 4 and 2 per (phi, sigma, mu);
# simulate becomes unbatch per run plus one simulate_batch per chunk.
printf 'batch: {seeds: 4}\n' > batch.yaml
/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/paper.yaml" batch.yaml \
  --config build_dir="$BUILD" -n --quiet > batch.log 2>&1 || { cat batch.log; exit 1; }
batches=$(awk '$1 == "simulate_batch" {print $2; exit}' batch.log)
unbatch=$(awk '$1 == "unbatch" {print $2; exit}' batch.log)
expected_batches=$(/usr/bin/python3 - "$REPO/config/paper.yaml" <<'PY'
import math, sys, yaml
g = yaml.safe_load(open(sys.argv[1]))["grid"]
seeds = len(g["seeds"]) if isinstance(g["seeds"], list) else g["seeds"]["count"]
print(len(g["phi"]) * len(g["sigma"]) * len(g["mu"]) * math.ceil(seeds / 4))
PY
)
[ "$batches" = "$expected_batches" ] && [ "$unbatch" = "$sims" ] || {
  echo "FAIL: batched dry run: ${batches:-no} simulate_batch (expected $expected_batches), ${unbatch:-no} unbatch (expected $sims)"
  cat batch.log; exit 1; }
echo "test_paper_dryrun: ok ($total jobs, $sims simulations; batched by 4: $batches jamsim processes)"
