#!/usr/bin/env bash
# A size distribution as a scene value of the workflow (docs/workflow.md, "scene"): a
# bidisperse config passes the load-time jamsim check and dry-runs with the usual job
# count; its generated scenes (only the scene-writing rules run, no jamsim job) carry the
# distribution into the packing and the run; a bad ratio fails on load naming the field.
# usage: test_sizes_dryrun.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
WORK=$(mktemp -d /tmp/jammap-wf.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
config() {  # NAME RATIO
  cat > "$1.yaml" <<YAML
name: sizes
results: out
fidelity: draft
t_max: 10
grid: {phi: [0.6, 0.64], sigma: [0.5], mu: [0.8], seeds: [1, 2]}
scene:
  system: {box: [6, 6, 6], size_distribution: bidisperse, small_fraction: 0.5, size_ratio: $2}
YAML
}
snake() { /usr/bin/snakemake -s "$REPO/workflow/Snakefile" --configfile "$@" --config build_dir="$BUILD"; }

config good 1.4
snake good.yaml -n --quiet > dry.log 2>&1 || { echo "FAIL: the bidisperse config does not dry-run"; cat dry.log; exit 1; }
# 4 per run, 2 per packing, 4 per (sigma, mu), 9 once (test_paper_dryrun.sh)
expected=$((4 * 2 * 2 + 2 * 2 * 2 + 4 + 9))
total=$(awk '$1 == "total" {print $2; exit}' dry.log)
[ "$total" = "$expected" ] || { echo "FAIL: dry run lists ${total:-no} jobs, expected $expected"; cat dry.log; exit 1; }

snake good.yaml --cores 1 --until prepare_scene run_scene > scenes.log 2>&1 || { echo "FAIL: scene rules"; cat scenes.log; exit 1; }
/usr/bin/python3 - out <<'PY'
import glob, json, sys
prep = sorted(glob.glob(sys.argv[1] + "/**/prepare.json", recursive=True))
runs = sorted(glob.glob(sys.argv[1] + "/**/run.json", recursive=True))
assert len(prep) == 4 and len(runs) == 4, (prep, runs)
for path in prep + runs:
    s = json.load(open(path))["system"]
    got = (s.get("size_distribution"), s.get("small_fraction"), s.get("size_ratio"))
    assert got == ("bidisperse", 0.5, 1.4), (path, got)
print("scenes: %d packings and %d runs bidisperse 50:50 at 1.4" % (len(prep), len(runs)))
PY
[ -z "$(find out -name '*.h5' 2>/dev/null)" ] || { echo "FAIL: a jamsim job ran"; exit 1; }

rm -rf out
config bad 0.9
if snake bad.yaml -n --quiet > bad.log 2>&1; then echo "FAIL: size_ratio 0.9 accepted"; exit 1; fi
grep -qF "system.size_ratio: expected a number in [1, 10], got 0.9" bad.log ||
  { echo "FAIL: the message does not name system.size_ratio"; grep -i "invalid" bad.log | head -3; exit 1; }
echo "test_sizes_dryrun: ok ($total jobs; $(grep -o 'invalid config: .*' bad.log | head -1))"
