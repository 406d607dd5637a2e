#!/usr/bin/env bash
# A bad config fails on load, before any job runs, with a message naming the key.
# usage: test_bad_config.sh BUILD_DIR
set -uo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
WORK=$(mktemp -d /tmp/jammap-wf.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail=0
base='name: bad
results: out
fidelity: draft
t_max: 10'
grid='grid: {phi: [0.6], sigma: [0.5], mu: [0.8], seeds: [1]}'

# expect NAME YAML EXPECTED_TEXT
expect() {
  printf '%s\n' "$2" > "$1.yaml"
  if /usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$1.yaml" --config build_dir="$BUILD" \
       --cores 1 > "$1.log" 2>&1; then
    echo "FAIL $1: accepted"; fail=1; return
  fi
  if ! grep -qF -- "$3" "$1.log"; then
    echo "FAIL $1: the message does not name '$3':"; grep -i "error\|invalid" "$1.log" | head -5; fail=1; return
  fi
  if [ -e out ]; then echo "FAIL $1: a job ran (out/ exists)"; fail=1; rm -rf out; return; fi
  echo "ok $1: $(grep -o 'invalid config: .*' "$1.log" | head -1)"
}

expect unknown_top "$base
$grid
t_maxx: 5" "t_maxx: unknown key"
expect unknown_grid "$base
grid: {phi: [0.6], sigma: [0.5], mu: [0.8], seeds: [1], phii: [1]}" "grid.phii: unknown key"
expect wrong_type "name: bad
results: out
t_max: ten
$grid" "t_max:"
expect empty_grid "$base
grid: {phi: [], sigma: [0.5], mu: [0.8], seeds: [1]}" "grid.phi: expected a non-empty list"
expect bad_phi "$base
grid: {phi: [0.6, 0.8], sigma: [0.5], mu: [0.8], seeds: [1]}" "grid.phi[1]:"
expect bad_fidelity "name: bad
results: out
fidelity: fast
$grid" "fidelity:"
expect missing_seeds "$base
grid: {phi: [0.6], sigma: [0.5], mu: [0.8]}" "grid.seeds: required key missing"
expect bad_seed_count "$base
grid: {phi: [0.6], sigma: [0.5], mu: [0.8], seeds: {first: 1, count: 0}}" "grid.seeds.count:"
expect grid_key_in_scene "$base
$grid
scene: {contact: {mu: 0.3}}" "scene:"
expect bad_scene_value "$base
$grid
scene: {contact: {k_nn: 1}}" "contact.k_nn: unknown key"
expect bad_classify_flag "$base
$grid
classify: {block_time: 2}" "classify.block_time: unknown key"

# The mapping mode (docs/workflow.md, Mapping)
map='map:
  precision: 0.002
  budget: {runs: 20}
  coarse: {phi: [0.56, 0.6, 0.64], seeds: 1}
  targets: [{sigma: 0.5, mu: 0.8, phi: [0.55, 0.65]}]'
expect map_precision_zero "$base
${map/precision: 0.002/precision: 0}" "map.precision: expected a number > 0"
expect map_precision_negative "$base
${map/precision: 0.002/precision: -0.001}" "map.precision: expected a number > 0"
expect map_budget_runs_small "$base
${map/runs: 20/runs: 2}" "map.budget.runs: 2 is smaller than the coarse start"
expect map_budget_cpu_small "$base
${map/runs: 20/cpu_seconds: 1}" "map.budget.cpu_seconds: 1 is smaller than the coarse start"
expect map_budget_shape "$base
${map/runs: 20/runs: 20, cpu_seconds: 5}" "map.budget: expected {runs: N} or {cpu_seconds: S}"
expect map_phi_outside "$base
${map/0.55, 0.65/0.55, 0.8}" "map.targets[0].phi[1]: 0.8 is greater than or equal to the maximum of 0.74"
expect map_phi_zero "$base
${map/0.55, 0.65/0, 0.65}" "map.targets[0].phi[0]:"
expect map_phi_empty "$base
${map/0.55, 0.65/0.6, 0.6}" "map.targets[0].phi: expected [lo, hi] with 0 < lo < hi < 0.74"
expect map_key_on_grid_config "$base
$grid
precision: 0.002" "precision: a mapping key, expected under a map: section"
expect map_key_in_grid "$base
grid: {phi: [0.6], sigma: [0.5], mu: [0.8], seeds: [1], budget: {runs: 3}}" "grid.budget: a mapping key"
expect map_and_grid "$base
$grid
$map" "map: a mapping config takes its points from its rounds; expected no grid"
# the driver refuses the same way: one line, exit != 0, nothing run
printf '%s\n' "$base
${map/0.55, 0.65/0.6, 0.6}" > driver.yaml
if /usr/bin/python3 "$REPO/workflow/scripts/map.py" --configfile driver.yaml --config build_dir="$BUILD" --cores 1 \
     > driver.log 2>&1; then
  echo "FAIL map_driver: accepted"; fail=1
elif [ "$(wc -l < driver.log)" -ne 1 ] || ! grep -qF "map.targets[0].phi: expected [lo, hi]" driver.log; then
  echo "FAIL map_driver: expected one line naming map.targets[0].phi, got:"; head -5 driver.log; fail=1
elif [ -e out ]; then
  echo "FAIL map_driver: something ran (out/ exists)"; fail=1
else
  echo "ok map_driver: $(cat driver.log)"
fi
exit $fail
