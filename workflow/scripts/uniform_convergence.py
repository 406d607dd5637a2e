"""tables/uniform_convergence.{csv,md}: a uniform sweep's lines estimated by `jamana propose`
(the mapping's estimator, over the grid's phi range) from its first n seeds, n = 1 .. all,
with the jamsim cost of those runs and their packings (cpu_seconds_before, as in
map_rounds.csv, so the convergence figure draws both). Reads the sweep's tables/runs.csv
(regime, t_jam, observed_until, cost_run_s, cost_packing_s), so it also works on a
committed runs.csv:

    /usr/bin/python3 workflow/scripts/uniform_convergence.py RUNS.csv OUT_PREFIX JAMANA PHI_LO PHI_HI [T_MAX [SCALE]]

SCALE multiplies the costs (for a runs.csv whose costs are jamsim's wall clock on a shared
machine: the ratio of getrusage CPU to that clock, measured on re-runs of some of its runs).
"""
import json
import os
import subprocess
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import provenance  # noqa: E402
from jammap.tables import atomic_write, csv_text, load_json  # noqa: E402

COLUMNS = ["sigma", "mu", "phi", "seed", "regime", "t_jam", "observed_until"]


def convergence(runs_csv, jamana, phi, t_max, scratch, precision=0.002, scale=1.0):
    runs = pd.read_csv(runs_csv, comment="#")
    seeds = sorted(runs.seed.unique())
    targets = sorted({(float(s), float(m)) for s, m in zip(runs.sigma, runs.mu)}, key=lambda t: (t[1], t[0]))
    os.makedirs(scratch, exist_ok=True)
    rows = []
    for n in range(1, len(seeds) + 1):
        sub = runs[runs.seed.isin(seeds[:n])]
        cpu = scale * float(sub.cost_run_s.sum() + sub.drop_duplicates(["phi", "seed"]).cost_packing_s.sum())
        outcomes = os.path.join(scratch, f"outcomes-{n}.csv")
        sub[COLUMNS].to_csv(outcomes, index=False)
        plan = {"targets": [{"sigma": s, "mu": m, "phi": list(phi), "precision": precision} for s, m in targets],
                "batch": 1, "phi_step": 0.0005, "first_seed": 1, "t_max": t_max}
        plan_path = os.path.join(scratch, f"plan-{n}.json")
        with open(plan_path, "w") as f:
            json.dump(plan, f)
        out = os.path.join(scratch, f"lines-{n}.json")
        subprocess.run([jamana, "propose", "--plan", plan_path, "--outcomes", outcomes, "-o", out], check=True)
        for L in load_json(out)["lines"]:
            rows.append({"round": n, "seeds": n, "sigma": L["sigma"], "mu": L["mu"], "runs_before": len(sub),
                         "cpu_seconds_before": cpu, "line": L["line"], "phi": L["phi"], "se": L["se"],
                         "lo68": L["lo68"], "hi68": L["hi68"], "lo95": L["lo95"], "hi95": L["hi95"],
                         "estimator": L.get("estimator", "")})
    return pd.DataFrame(rows), targets


def write(df, targets, header, what, csv_path, md_path):
    atomic_write(csv_path, csv_text(df, header, what))
    md = "# Uniform sweep: line standard error vs jamsim cost\n\n" + "\n".join(f"- {x}" for x in header)
    md += f"\n- {what}\n\n| seeds | σ | μ | runs (all σ) | cost s | φ_j1 ± se | φ_j2 ± se | φ_j3 ± se |\n"
    md += "|---|---|---|---|---|---|---|---|\n"
    for (n, s, m), g in df.groupby(["seeds", "sigma", "mu"]):
        c = {r.line: f"{r.phi:.4f} ± {r.se:.4f}" for r in g.itertuples()}
        md += (f"| {n} | {s:g} | {m:g} | {g.runs_before.iloc[0]} | {g.cpu_seconds_before.iloc[0]:.0f} | "
               f"{c.get('phi_j1', '–')} | {c.get('phi_j2', '–')} | {c.get('phi_j3', '–')} |\n")
    atomic_write(md_path, md)


WHAT = ("a uniform sweep's lines from its first n seeds (jamana propose's posterior over the phi range {phi}); "
        "cpu_seconds_before = jamsim cost of those runs and their packings, as runs.csv states it")

if "snakemake" in globals():
    sm = snakemake  # noqa: F821
    sys.stderr = open(sm.log[0], "w")
    prov = load_json(sm.input.provenance)
    df, targets = convergence(sm.input.runs, sm.params.jamana, sm.params.phi, sm.params.t_max, sm.params.scratch,
                              sm.params.precision)
    write(df, targets, provenance.lines(prov), WHAT.format(phi=sm.params.phi), sm.output.csv, sm.output.md)
elif __name__ == "__main__":
    runs_csv, prefix, jamana, lo, hi = sys.argv[1:6]
    t_max = float(sys.argv[6]) if len(sys.argv) > 6 else 100.0
    scale = float(sys.argv[7]) if len(sys.argv) > 7 else 1.0
    header = [line[2:].strip() for line in open(runs_csv) if line.startswith("# ")][1:]
    df, targets = convergence(runs_csv, jamana, [float(lo), float(hi)], t_max, prefix + "_scratch", scale=scale)
    note = f"made from {runs_csv}" + (f"; costs x {scale:g} (CPU per unit of that table's clock)" if scale != 1 else "")
    write(df, targets, header + [note, f"lines by {jamana} ({provenance.tool_version(jamana, 'jamana')})"],
          WHAT.format(phi=[float(lo), float(hi)]), prefix + ".csv", prefix + ".md")
