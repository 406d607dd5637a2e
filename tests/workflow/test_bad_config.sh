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
exit $fail
