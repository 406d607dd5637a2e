#!/usr/bin/env bash
# The paper's experiments (workflow/rules/experiments.smk):
#  1. dry runs of the `experiments`, `fragility`, `cycles` and `force_network` targets for
#     config/experiments{,-paper,-probe}.yaml list exactly the jobs
#     experiment_jobs.py expects (per rule and in total);
#  2. a bad `experiments:` key, and holds too short for the smoothing, fail on load naming the key;
#  3. a tiny config (6x6x6 D slab, 9 short runs) runs end to end: every table has its
#     provenance header, every figure is a PNG, the comparison page has the Hessian row,
#     and a second dry run has nothing to do.  ~1-2 min on 2 cores.
# usage: test_experiments.sh BUILD_DIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${1:-$REPO/build}
WORK=$(mktemp -d /tmp/jammap-exp.XXXXXX)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
SM=(/usr/bin/snakemake -s "$REPO/workflow/Snakefile" --config build_dir="$BUILD")

# 1. job counts of the dry runs
# (the stage-1 and cluster variants of experiments-paper: only the target each is run with)
for cfg_targets in "experiments:experiments fragility cycles force_network" \
    "experiments-paper:experiments fragility cycles force_network" "experiments-paper-stage1:cycles" \
    "experiments-paper-cluster:experiments" "experiments-probe:experiments fragility cycles force_network"; do
  cfg=${cfg_targets%%:*}
  for target in ${cfg_targets#*:}; do
    "${SM[@]}" --configfile "$REPO/config/$cfg.yaml" -n "$target" --quiet > "dry-$cfg-$target.log" 2>&1 \
      || { cat "dry-$cfg-$target.log"; exit 1; }
    /usr/bin/python3 "$REPO/tests/workflow/experiment_jobs.py" "$REPO/config/$cfg.yaml" "$target" > "want-$cfg-$target.txt"
    awk 'NF == 4 && $2 ~ /^[0-9]+$/ {print $1, $2}' "dry-$cfg-$target.log" | sort > "got-$cfg-$target.txt"
    sort "want-$cfg-$target.txt" > want.sorted
    if ! diff want.sorted "got-$cfg-$target.txt" > diff.txt; then
      echo "FAIL: $cfg $target: job counts differ (< expected, > dry run)"; cat diff.txt; exit 1
    fi
    echo "ok dry run $cfg $target: $(awk '$1 == "total" {print $2}' "got-$cfg-$target.txt") jobs"
  done
done

# 2. a bad key under experiments: names it, runs nothing
sed 's/    period: 50 /    perod: 50 /' "$REPO/config/experiments.yaml" > bad.yaml
grep -q "perod" bad.yaml
if "${SM[@]}" --configfile bad.yaml -n experiments > bad.log 2>&1; then echo "FAIL: bad key accepted"; exit 1; fi
grep -qF "experiments.response.perod: unknown key" bad.log || { echo "FAIL: message does not name the key"; cat bad.log; exit 1; }
echo "ok bad key: $(grep -o 'invalid config: .*' bad.log | head -1)"
# ... and holds too short for `jamana response --smooth` are refused, naming the key
sed 's/    t_after: 20$/    t_after: 1/' "$REPO/config/experiments.yaml" > short.yaml
grep -q "t_after: 1$" short.yaml
if "${SM[@]}" --configfile short.yaml -n experiments > short.log 2>&1; then echo "FAIL: short hold accepted"; exit 1; fi
grep -qF "experiments.response.t_after = 1: expected >= 20" short.log || { echo "FAIL: short hold message"; cat short.log; exit 1; }
echo "ok short hold: $(grep -o 'invalid config: .*' short.log | head -1)"

# 3. a tiny real run
cat > tiny.yaml <<'YAML'
name: tiny
results: results/tiny
fidelity: draft
t_max: 5
grid: {phi: [0.64], sigma: [0.5], mu: [0.8], seeds: [1]}
scene:
  system: {box: [6, 6, 6]}
fit: {bootstrap: 20}
resources: {runtime: 5}
experiments:
  note: "tiny CI config: 6x6x6 D slab, seconds-long runs; tests the plumbing, not the physics"
  hessian: {phi: [0.64], rattler_min_contacts: [2]}
  response:
    sigma: 0.01
    seeds: [1]
    t_settle: 4
    # jamsim protocol.settle: delta_sigma once the plate is quiet, at most at 8 tau
    settle: {until: arrested, max: 8, displacement: 1.0e-2, duration: 2}
    t_ramp: 1
    t_hold: 7
    period: 8
    t_after: 2
    smooth: 1
    paths: {phi: [0.64], delta_sigma: 1.0e-4}
    threshold: {phi: [0.64], delta_sigma: [1.0e-3]}
    open: {phi: [0.6], delta_sigma: 1.0e-4}
    rate_check: {phi: [0.64], delta_sigma: 1.0e-4}
    control: {phi: [0.64], delta_sigma: 1.0e-9}
    short_period: {phi: [0.64], period: 4}
  cycle:
    seeds: [1]
    t_ramp: 3
    t_after: 11
    sweeps:
      - {sigma_max: 5.0e-3, phi: [0.6, 0.62, 0.64, 0.66]}
    rate_check: {sigma_max: 5.0e-3, phi: [0.64]}
YAML
"${SM[@]}" --configfile tiny.yaml --profile "$REPO/workflow/profiles/local" --cores 2 experiments > tiny.log 2>&1 \
  || { tail -60 tiny.log; exit 1; }
for t in force_network response_runs response_summary cycle_runs cycle_summary; do
  for ext in csv md; do
    f=results/tiny/tables/$t.$ext
    # cost = CPU seconds of each jamsim process (getrusage), not its clock
    for word in "config: tiny" "versions:" "jamsim" "cpu time:" "(getrusage)" "sizing:"; do
      grep -qF -- "$word" "$f" || { echo "FAIL: $f does not state '$word'"; head -8 "$f"; exit 1; }
    done
  done
done
for fig in force_network response_paths response_anisotropy response_open response_modulus cycle_curves residual_strain; do
  f=results/tiny/figures/$fig.png
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] && [ "$(stat -c %s "$f")" -gt 5000 ] \
    || { echo "FAIL: $f missing or not a PNG"; exit 1; }
done
grep -q "tables/hessian.csv" results/tiny/paper-comparison.md || { echo "FAIL: comparison lacks the Hessian row"; exit 1; }
grep -q "(our check) Fig. 8's φ_j3 is where the packings jam as prepared" results/tiny/paper-comparison.md \
  || { echo "FAIL: comparison lacks the preparation check"; exit 1; }
grep -q "(our check) the state at φ = 0.64 holds still under σ alone through a test (control" results/tiny/paper-comparison.md \
  || { echo "FAIL: comparison lacks the control row"; exit 1; }
grep -q "(δσ_c/σ ≥ 10⁻³), φ = 0.64, turns of 4 τ (not 8)" results/tiny/paper-comparison.md \
  && grep -q "holds still under σ alone through a test, turns of 4 τ (not 8) (control" results/tiny/paper-comparison.md \
  || { echo "FAIL: comparison lacks the short test's rows"; exit 1; }
/usr/bin/python3 - <<'PY'
import pandas as pd
r = pd.read_csv("results/tiny/tables/response_runs.csv", comment="#")
assert len(r) == 8 and set(r.period) == {4.0, 8.0, 16.0}, r
# the control (delta_sigma 1e-9) at each period: its per-turn motion in D, against every other
# run of its state at that period; each threshold state's jamana response brackets over the two
# others only. The short test (period 4) has the state's threshold, paths and control delta_sigma.
for period in (8.0, 4.0):
    ctl = r[(r.roles == "control") & (r.period == period)]
    assert len(ctl) == 1 and (ctl.max_gap_D >= 0).all() and ctl.control_over_allowed.isna().all(), ctl
    same = r[(r.phi == 0.64) & (r.period == period) & (r.roles != "control")]
    assert len(same) == 2 and (same.control_over_allowed >= 0).all(), same
assert set(r[r.period == 4.0].roles) == {"short_period", "control"}, r[r.period == 4.0]
import glob, json
tfiles = sorted(glob.glob("results/tiny/work/response/*/threshold/**/*.json", recursive=True))
assert [f.split("period~")[1].split("/")[0] for f in tfiles] == ["4", "8"], tfiles
for tfile, smooth in zip(tfiles, (0.5, 1.0)):  # --smooth scales with the period, as each run's own
    t = json.load(open(tfile))
    assert sorted(x["protocol"]["delta_sigma"] for x in t["runs"]) == [1e-4, 1e-3], tfile
    assert t["options"]["smooth"] == smooth, (tfile, t["options"])
s = pd.read_csv("results/tiny/tables/response_summary.csv", comment="#")
assert sorted(s[s.case == "threshold"].period) == [4.0, 8.0] and sorted(s[s.case == "control"].period) == [4.0, 8.0], s
# one settle per state (jamsim settle), at the config's period: the state's seven runs at the
# three periods (8; the rate check's 16; the short test's 4) continued it, their cost files
# name it, and the table gives each its own CPU and a seventh of the settle's
(sfile,) = glob.glob("results/tiny/work/settled/*/phi~0.64/**/*.h5", recursive=True)
assert "/phi~0.64/sigma~0.01/period~8/" in sfile, sfile
cfiles = glob.glob("results/tiny/work/cost/rotate/*/phi~0.64/sigma~0.01/**/*.json", recursive=True)
costs = {f: json.load(open(f)) for f in cfiles}
scost = sfile.replace("/settled/", "/cost/settled/").replace(".h5", ".json")
settle_cpu = json.load(open(scost))["cpu_seconds"]
assert len(costs) == 7 and all(c["shared_cost"] == scost and c["shared_cpu_seconds"] == settle_cpu
                               for c in costs.values()), costs
for _, row in r[r.phi == 0.64].iterrows():
    (own,) = [c["cpu_seconds"] for f, c in costs.items() if f"dsigma~{row.delta_sigma:g}/period~{row.period:g}/" in f]
    assert abs(row.cost_run_s - own - settle_cpu / 7) < 1e-6, (row.cost_run_s, own, settle_cpu)
timings = [json.load(open(f)) for f in glob.glob("results/tiny/work/rotate/*/phi~0.64/**/*.timing.json", recursive=True)]
assert len(timings) == 7 and all(t["settled_state"] == sfile and t["settled_at_step"] > 0 for t in timings), timings
# the settle waited for the arrest test: each run's delta_sigma came in at the first series
# row at or after t_settle = 4 once the plate was quiet, or at max = 8 (the flowing phi = 0.6)
assert r.settle_end.between(4, 8.05).all(), r.settle_end
assert (r.settle_end < 8).any(), r.settle_end
rr = r[r.roles != "control"]  # a control answers no delta_sigma: its xi is not a response
assert (rr.G > 0).all() and rr.max_abs_xi.between(0, 10).all(), rr
c = pd.read_csv("results/tiny/tables/cycle_runs.csv", comment="#")
assert len(c) == 5 and set(c.ramp_time) == {3.0, 6.0}, c
# the state each run starts from: no stress without contacts, the preparation's jamming point between
assert c.start_normal_stress.notna().all() and (c.start_normal_stress >= 0).all(), c.start_normal_stress
assert ((c.start_normal_stress > 0) <= (c.start_contacts > 0)).all(), c[["start_normal_stress", "start_contacts"]]
s = pd.read_csv("results/tiny/tables/cycle_summary.csv", comment="#")
assert {"point", "fit", "bracket", "rate_check"} <= set(s.case), s.case
PY
"${SM[@]}" --configfile tiny.yaml -n experiments > again.log 2>&1
grep -q "Nothing to be done" again.log || { echo "FAIL: second dry run has work to do"; cat again.log; exit 1; }

# 4. the comparison side by side (issue 20, item 5): the committed draft tables beside the
# tiny run's, and beside a fake "paper" copy of the draft tables whose b agrees with the
# paper's: the same criterion says not resolved at one fidelity and agrees at the other.
mkdir -p fake/tables
cp "$REPO"/results/experiments/tables/*.csv fake/tables/
/usr/bin/python3 - "$REPO" <<'PY'
import sys, yaml
import pandas as pd
repo = sys.argv[1]
cfg = yaml.safe_load(open(f"{repo}/config/experiments.yaml"))
import os
cfg.update(name="fake-paper", fidelity="paper", results=os.path.abspath("fake"))
yaml.safe_dump(cfg, open("fake.yaml", "w"))
tiny = yaml.safe_load(open("tiny.yaml"))
tiny["results"] = os.path.abspath(tiny["results"])  # relative results are the repository's
yaml.safe_dump(tiny, open("tiny-abs.yaml", "w"))
path = "fake/tables/cycle_summary.csv"
head = [l for l in open(path) if l.startswith("#")]
t = pd.read_csv(path, comment="#")
fit = (t.case == "fit") & (t.sigma_m == 0.005) & (t.ramp_time == 20)
if "law" in t.columns:  # two fits per sweep: the one in eps_r is the primary
    fit &= t.law == "residual_strain"
assert fit.sum() == 1 and t.loc[fit, "fit_ok"].all(), t[fit]
# b agrees by its robust error (the column the page reads where a table has it): linearised
# 0.3 alone would say not resolved (2 x 0.3 > 0.35)
t["b_err_robust"] = float("nan")
t.loc[fit, ["b", "b_err", "b_err_robust"]] = [1.25, 0.3, 0.1]
# its rate check at phi 0.62 paired (the same packings at both rates): the page judges the
# paired difference, here made 8 errors from zero (the draft's own reads 0.2 errors)
rate = (t.case == "rate_check") & (t.phi == 0.62)
assert rate.sum() == 1, t[t.case == "rate_check"]
t.loc[rate, ["paired_seeds", "paired_difference", "paired_difference_err"]] = [2, 4e-3, 5e-4]
open(path, "w").write("".join(head) + t.to_csv(index=False))
# the fake paper's packings get phi scales (as jammap.phi_scales records them): the page
# must then convert with the line through them, not with the config's experiments.phi_scale
path = "fake/tables/cycle_runs.csv"
head = [l for l in open(path) if l.startswith("#")]
r = pd.read_csv(path, comment="#")
r["phi_bulk"] = 0.1 + 0.8 * r.phi + (r.seed % 2 - 0.5) * 2e-3
r["phi_outer_centres"] = 0.9 * r.phi
r["phi_mean_centres"] = 0.85 * r.phi
open(path, "w").write("".join(head) + r.to_csv(index=False))
PY
/usr/bin/python3 "$REPO/workflow/scripts/paper_comparison.py" --config "$REPO/config/experiments.yaml" \
  --config fake.yaml --config tiny-abs.yaml -o sbs.md --discussion "$REPO/results/experiments/discussion.md" > sbs.log 2>&1 \
  || { cat sbs.log; exit 1; }
/usr/bin/python3 - <<'PY'
md = open("sbs.md").read()
rows = [l for l in md.splitlines() if l.startswith("| Fig. 8: ε_r = a(φ_j3 − φ)^b with b ≈ 1.2 (σ_m")]
assert len(rows) == 1, rows
# the second fit, in log eps_r: its own row, for every config whose tables have a law column
logs = [l for l in md.splitlines() if l.startswith("| Fig. 8: ε_r = a(φ_j3 − φ)^b with b ≈ 1.2, fitted in log ε_r")]
assert len(logs) == 1 and "fitted as the straight line" in logs[0], logs
cells = [c.strip() for c in rows[0].split(" | ")]
# claim, paper, then (ours, cost, verdict) per config: draft, fake paper, tiny
# the draft's b (1.14, bootstrap 0.51-1.86) is too coarse to judge; the fake paper's agrees
assert cells[4].startswith("not resolved") and cells[7] == "agrees", cells
assert cells[10].startswith(("not measured", "not resolved")), cells
assert " s (26 runs)" in cells[3], cells  # the CPU of the row, from the cost files
# a row one config does not have (the draft's extra threshold state at 0.63) is not a failed measurement
extra = [l for l in md.splitlines() if l.startswith("| §3: no fragility for δσ/σ < 10⁻³ (δσ_c/σ ≥ 10⁻³), φ = 0.63 (our extra")]
assert len(extra) == 1, extra
cells = [c.strip() for c in extra[0].split(" | ")]
assert cells[10] == "not in this config" and cells[8:10] == ["–", "–"], cells
# the first rate-check row: the draft's phi = 0.62 (rows are matched by order; the claim names
# the phi of the last config that has the row)
rate = [l for l in md.splitlines() if l.startswith("| §4: halving the ramp rate")]
assert len(rate) == 2, rate
cells = [c.strip() for c in rate[0].split(" | ")]
assert cells[4] == "agrees" and cells[7] == "disagrees" and "paired difference 0.004" in cells[5], cells
# both phi scales of each config that states them; the tiny config has none
assert "| scene φ | bulk | outer centres |" in md and "config `tiny`: the scene's φ only" in md
# the draft's committed tables carry their packings' scales: its line is measured on them
draft = [l for l in md.splitlines() if l.startswith("φ of config `experiments` on the φ scales")]
assert draft and "measured on the 26 packings of this config's cycle runs" in draft[0], draft
assert "| 0.617 | 0.6203 | 0.5606 |" in md, "the draft's measured conversion of its 0.617"
import re
line = [l for l in md.splitlines() if l.startswith("φ of config `fake-paper`")]
fake = re.search(r"measured on the (\d+) packings of this config's cycle runs", line[0]) if line else None
assert fake and int(fake.group(1)) >= 5, line
assert "bulk = +0.1000 + 0.800 φ (sd 0.0010); outer_centres = +0.0000 + 0.900 φ" in line[0], line
assert "| 0.617 | 0.5936 | 0.5553 |" in md, "the measured line's conversion of the fake paper's 0.617"
assert "experiments (draft): verdict" in md and "fake-paper (paper): verdict" in md and "## Where we disagree" in md
print("ok side by side:", len([l for l in md.splitlines() if l.startswith("| ") and "---" not in l]), "rows")
PY
echo "test_experiments: ok"
