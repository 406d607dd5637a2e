#!/usr/bin/python3
"""Expected job counts of the experiments targets for a config (tests/workflow/test_experiments.sh).
usage: experiment_jobs.py CONFIG.yaml [TARGET]   prints "rule count" lines and "total N"."""
import sys

import yaml


def seeds(spec):
    return spec if isinstance(spec, list) else list(range(spec.get("first", 1), spec.get("first", 1) + spec["count"]))


def canon(x):
    s = repr(float(x))
    return s[:-2] if s.endswith(".0") else s


cfg = yaml.safe_load(open(sys.argv[1]))
target = sys.argv[2] if len(sys.argv) > 2 else "experiments"
E, g = cfg["experiments"], cfg["grid"]
R, C = E["response"], E["cycle"]
p0 = float(R.get("period", 50))
p2 = p0 * R["rate_check"].get("period_factor", 2)
cases = [(phi, R["paths"]["delta_sigma"], p0) for phi in R["paths"]["phi"]]
cases += [(phi, ds, p0) for phi in R["threshold"]["phi"] for ds in R["threshold"]["delta_sigma"]]
cases += [(phi, R["open"]["delta_sigma"], p0) for phi in R["open"]["phi"]]
cases += [(phi, R["rate_check"]["delta_sigma"], p) for phi in R["rate_check"]["phi"] for p in (p0, p2)]
cases += [(phi, R["control"]["delta_sigma"], p0) for phi in R.get("control", {}).get("phi", [])]
S = R.get("short_period")  # the same states again at another period: threshold, paths and control delta_sigma
short_phi = S["phi"] if S else []
for phi in short_phi:
    cases += [(phi, ds, S["period"]) for ds in (R["threshold"]["delta_sigma"] if phi in R["threshold"]["phi"] else [])]
    cases += [(phi, R["paths"]["delta_sigma"], S["period"])] if phi in R["paths"]["phi"] else []
    cases += [(phi, R["control"]["delta_sigma"], S["period"])] if phi in R.get("control", {}).get("phi", []) else []
rot = {(canon(phi), canon(ds), canon(p), s) for phi, ds, p in cases for s in seeds(R["seeds"])}
r0 = float(C.get("t_ramp", 20))
r2 = r0 * C["rate_check"].get("factor", 2)
cc = [(phi, sw["sigma_max"], r0) for sw in C["sweeps"] for phi in sw["phi"]]
cc += [(phi, C["rate_check"]["sigma_max"], r) for phi in C["rate_check"]["phi"] for r in (r0, r2)]
cyc = {(canon(phi), canon(sm), canon(r), s) for phi, sm, r in cc for s in seeds(C["seeds"])}
fits = {(sm, r) for _, sm, r, _ in cyc}
grid = {(canon(phi), canon(sig), s) for phi in g["phi"] for sig in g["sigma"] for s in seeds(g["seeds"])
        for _ in g["mu"]} if len(g["mu"]) == 1 else None
grid_runs = len(g["phi"]) * len(g["sigma"]) * len(g["mu"]) * len(seeds(g["seeds"]))
pack = lambda keys: len({(k[0], k[-1]) for k in keys})  # noqa: E731
grid_keys = [(canon(phi), s) for phi in g["phi"] for s in seeds(g["seeds"])]
jobs = {}
if target in ("experiments", "fragility"):
    if (R.get("settle") or {}).get("until") == "arrested":  # one shared settle per state (phi, seed), every period
        jobs["rotate_settled"] = jobs["rotate_settled_scene"] = len({(k[0], k[3]) for k in rot})
    thresholds = len(R["threshold"]["phi"]) + len(short_phi)  # states: at the period, and at the short test's
    jobs.update(rotate_scene=len(rot), rotate=len(rot), response=len(rot), rotate_settle=len(rot), response_threshold=thresholds * len(seeds(R["seeds"])),
                response_tables=1, response_figures=1)
if target in ("experiments", "cycles"):
    # two fits per sweep: in eps_r and in log eps_r (CYC_FIT_LAWS)
    jobs.update(cycle_scene=len(cyc), cycle=len(cyc), cycle_analysis=len(cyc), cycle_fit_table=2 * len(fits),
                cycle_fit=2 * len(fits), cycle_tables=1, cycle_figures=1)
if target in ("experiments", "force_network"):
    jobs.update(run_scene=grid_runs, simulate=grid_runs, contacts=grid_runs, force_network_tables=1)
keys = set()
if "rotate" in jobs:
    keys |= {(k[0], k[-1]) for k in rot}
if "cycle" in jobs:
    keys |= {(k[0], k[-1]) for k in cyc}
if "simulate" in jobs:
    keys |= set(grid_keys)
jobs.update(prepare_scene=len(keys), prepare=len(keys))
if target == "experiments":
    jobs["paper_comparison"] = 1
    H = E.get("hessian")
    if H:  # the final states of the path runs at hessian.phi, every seed, each rattler rule
        states = {(canon(phi), s) for phi in H["phi"] for s in seeds(R["seeds"])
                  if (canon(phi), canon(R["paths"]["delta_sigma"]), canon(p0), s) in rot}
        jobs.update(hessian=len(states) * len(H.get("rattler_min_contacts", [2, 3])), hessian_tables=1)
jobs[target] = 1
for k, v in sorted(jobs.items()):
    print(k, v)
print("total", sum(jobs.values()))
