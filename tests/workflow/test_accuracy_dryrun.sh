#!/usr/bin/env bash
# The accuracy study's DAG (config/accuracy.yaml and the cluster config): the expected
# number of simulations per level, and a knob list without the reference value is refused
# with the key's name.
# usage: test_accuracy_dryrun.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
WORK=$(mktemp -d /tmp/jammap-acc.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail=0
for cfg in accuracy accuracy-cluster; do
  /usr/bin/snakemake accuracy -s "$REPO/workflow/Snakefile" --configfile "$REPO/config/$cfg.yaml" \
    --config build_dir="$BUILD" -n --quiet > "$cfg.log" 2>&1 || { cat "$cfg.log"; exit 1; }
  # Expected counts from the config: every non-reference value of a simulated knob is one
  # static run, and at the phase level one run per grid point.
  read -r static phase contact <<<"$(/usr/bin/python3 - "$REPO/config/$cfg.yaml" <<'PY'
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))
levels, g = c["accuracy"]["levels"], c["grid"]
seeds = len(g["seeds"]) if isinstance(g["seeds"], list) else g["seeds"]["count"]
runs = len(g["phi"]) * len(g["sigma"]) * len(g["mu"]) * seeds
sim = ("dt_over_tc", "k_n", "skin", "box", "preset")
static = 1 + sum(len(v) - 1 for k, v in levels.get("static", {}).items())
phase = runs * sum(len(v) - 1 for k, v in levels.get("phase", {}).items() if k in sim)
contact = 2 * (1 + sum(len(v) - 1 for v in levels.get("contact", {}).values()))
print(static, phase, contact)
PY
)"
  got_static=$(awk '$1 == "acc_static_run" {print $2}' "$cfg.log")
  got_phase=$(awk '$1 == "acc_phase_run" {print $2}' "$cfg.log")
  got_contact=$(awk '$1 == "acc_collision" {print $2}' "$cfg.log")
  if [ "$got_static" = "$static" ] && [ "$got_phase" = "$phase" ] && [ "$got_contact" = "$contact" ]; then
    echo "ok $cfg: $static static, $phase phase, $contact collision runs"
  else
    echo "FAIL $cfg: static ${got_static:-0}/$static, phase ${got_phase:-0}/$phase, collisions ${got_contact:-0}/$contact"
    cat "$cfg.log"; fail=1
  fi
done

sed 's/      dt_over_tc: \[0.04, 0.02, 0.01\]/      dt_over_tc: [0.04, 0.01]/' "$REPO/config/accuracy.yaml" > bad.yaml
if /usr/bin/snakemake accuracy -s "$REPO/workflow/Snakefile" --configfile bad.yaml --config build_dir="$BUILD" -n > bad.log 2>&1; then
  echo "FAIL: a knob list without the reference value was accepted"; fail=1
elif grep -q "accuracy.levels.phase.dt_over_tc: must contain the reference value" bad.log; then
  echo "ok bad knob list: $(grep -o 'accuracy.levels.phase.dt_over_tc: [^(]*' bad.log | head -1)"
else
  echo "FAIL: bad knob list error does not name the key"; cat bad.log; fail=1
fi
exit $fail
