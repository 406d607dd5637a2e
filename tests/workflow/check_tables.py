#!/usr/bin/python3
"""Checks the tables and figures of a finished sweep: columns, values in range, the
provenance header (config, versions, CPU time), one row per grid point.
usage: check_tables.py RESULTS_DIR (--config CONFIG.yaml | --runs N)

The expected number of runs comes from the config's grid (phi x sigma x mu x seeds), so
a truncated runs.csv fails; so does a row cut short (a required cell empty) and a file
that does not end with a newline. The lines must be ordered phi_j1 <= phi_j2 <= phi_j3.
"""
import argparse
import math
import os
import sys

import pandas as pd
import yaml

REGIMES = {"Flow", "Flow & Jam", "Slip & Jam", "Jam", "Undecided"}
RUN_COLUMNS = ["fidelity", "phi", "sigma", "mu", "seed", "phi_achieved", "regime", "jammed", "censored", "t_jam",
               "observed_until", "steady_velocity", "slip_strain", "z", "z_all", "rattlers", "grains",
               "cost_run_s", "cost_packing_s", "run_file"]
LINE_COLUMNS = ["sigma", "mu", "runs", "phi_j1", "err_j1", "phi_j2", "err_j2", "phi_j3", "err_j3",
                "phi_j1_tjam", "err_j1_tjam", "phi_j3_strain", "err_j3_strain"]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def header(path):
    with open(path) as f:
        return [line for line in f if line.startswith("#") or line.startswith("- ")]


ap = argparse.ArgumentParser()
ap.add_argument("results")
ap.add_argument("--runs", type=int)
ap.add_argument("--config")
a = ap.parse_args()
if a.config is None and a.runs is None:
    ap.error("give --config (the grid sets the expected run count) or --runs N")


def grid_runs(path):
    """Runs a grid config asks for: phi x sigma x mu x seeds."""
    with open(path) as f:
        grid = yaml.safe_load(f)["grid"]
    seeds = grid["seeds"]
    n_seeds = seeds["count"] if isinstance(seeds, dict) else len(seeds)
    return len(grid["phi"]) * len(grid["sigma"]) * len(grid["mu"]) * n_seeds


expected_runs = a.runs if a.runs is not None else grid_runs(a.config)
t = os.path.join(a.results, "tables")

runs = pd.read_csv(os.path.join(t, "runs.csv"), comment="#")
check(list(runs.columns[:len(RUN_COLUMNS)]) == RUN_COLUMNS[:len(runs.columns)] or set(RUN_COLUMNS) <= set(runs.columns),
      f"runs.csv columns: {list(runs.columns)}")
check(len(runs) == expected_runs, f"runs.csv: {len(runs)} rows, expected {expected_runs}")
with open(os.path.join(t, "runs.csv"), "rb") as f:
    check(f.read().endswith(b"\n"), "runs.csv: does not end with a newline (cut short?)")
required = ["fidelity", "phi", "sigma", "mu", "seed", "regime", "jammed", "censored", "observed_until", "run_file"]
cut = runs[[c for c in required if c in runs.columns]].isna().any(axis=1)
check(not cut.any(), f"runs.csv: {int(cut.sum())} rows with an empty required cell (cut short?)")
check(not runs.duplicated(["phi", "sigma", "mu", "seed"]).any(), "runs.csv: duplicate grid points")
check(runs.regime.isin(REGIMES).all(), f"runs.csv: unknown regimes {set(runs.regime) - REGIMES}")
check(((runs.phi_achieved - runs.phi).abs() < 0.01).all(), "runs.csv: phi_achieved far from phi")
check(((runs.z >= 0) & (runs.z < 13)).all(), "runs.csv: Z out of [0, 13)")
check((runs.cost_run_s > 0).all() and (runs.cost_packing_s > 0).all(), "runs.csv: non-positive cost")
jammed = runs[runs.jammed.astype(bool)]
check(((jammed.t_jam >= 0) & (jammed.t_jam <= jammed.observed_until)).all(), "runs.csv: t_jam outside the run")
check(runs[~runs.jammed.astype(bool)].t_jam.isna().all(), "runs.csv: t_jam given for a run that did not jam")
check((runs[runs.regime == "Flow"].censored.astype(bool)).all(), "runs.csv: a Flow run is not censored")
check((runs[runs.regime == "Flow"].steady_velocity > 0).all(), "runs.csv: a Flow run without a steady velocity")
# Denser is more jammed: the mean Z over the densest phi exceeds that of the loosest.
by_phi = runs.groupby("phi").z.mean()
check(by_phi.iloc[-1] > by_phi.iloc[0], f"runs.csv: Z does not grow with phi ({by_phi.to_dict()})")

lines = pd.read_csv(os.path.join(t, "phase_lines.csv"), comment="#")
check(set(LINE_COLUMNS) <= set(lines.columns), f"phase_lines.csv columns: {list(lines.columns)}")
check(len(lines) == len(runs.groupby(["sigma", "mu"])), "phase_lines.csv: not one row per (sigma, mu)")
for _, r in lines.iterrows():
    vals = [r[f"phi_{k}"] for k in ("j1", "j2", "j3") if not (isinstance(r[f"phi_{k}"], float) and math.isnan(r[f"phi_{k}"]))]
    check(all(0.4 < v < 0.74 for v in vals), f"phase_lines.csv: line outside (0.4, 0.74): {vals}")
    check(vals == sorted(vals), f"phase_lines.csv: lines not ordered phi_j1 <= phi_j2 <= phi_j3: {vals}")

for name in ("runs.csv", "phase_lines.csv", "phase_lines.md", "phase_points.csv"):
    h = "".join(header(os.path.join(t, name)))
    for word in ("config:", "versions:", "jamsim", "cpu time:"):
        check(word in h, f"{name}: the header does not state '{word}'")

for fig in ("phase_diagram", "velocity_by_regime", "t_jam", "z_vs_phi"):
    p = os.path.join(a.results, "figures", fig + ".png")
    ok = os.path.exists(p) and open(p, "rb").read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(p) > 5000
    check(ok, f"{p}: missing or not a PNG")

if failures:
    print("check_tables: FAIL\n  " + "\n  ".join(failures), file=sys.stderr)
    sys.exit(1)
print(f"check_tables: ok ({len(runs)} runs, regimes {runs.regime.value_counts().to_dict()})")
