"""tables/uniform_convergence.{csv,md}: a uniform sweep's lines estimated by `jamana propose`
(the mapping's estimator, over the grid's phi range) from its first n seeds, n = 1 .. all,
with the jamsim CPU seconds of those runs and their packings (cpu_seconds_before, as in
map_rounds.csv, so the convergence figure draws both)."""
import json
import os
import subprocess
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap import cost, provenance  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.tables import atomic_write, csv_text, load_json  # noqa: E402

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
prov = load_json(sm.input.provenance)
runs = [dict(params_of(c), classify=c, cpu=cost.cpu_seconds(k)) for c, k in zip(sm.input.classify, sm.input.costs)]
packs = {(params_of(p)["phi"], params_of(p)["seed"]): cost.cpu_seconds(p) for p in sm.input.packing_costs}
targets = sorted({(float(r["sigma"]), float(r["mu"])) for r in runs}, key=lambda t: (t[1], t[0]))
os.makedirs(sm.params.scratch, exist_ok=True)
rows = []
for n in range(1, len(sm.params.seeds) + 1):
    keep = {str(s) for s in sm.params.seeds[:n]}
    sub = [r for r in runs if r["seed"] in keep]
    cpu = sum(r["cpu"] for r in sub) + sum(packs[(r["phi"], r["seed"])] for r in
                                          {(r["phi"], r["seed"]): r for r in sub}.values())
    listing = os.path.join(sm.params.scratch, f"seeds-{n}.txt")
    with open(listing, "w") as f:
        f.write("".join(r["classify"] + "\n" for r in sub))
    plan = {"targets": [{"sigma": s, "mu": m, "phi": sm.params.phi, "precision": sm.params.precision} for s, m in targets],
            "batch": 1, "phi_step": 0.0005, "first_seed": 1, "t_max": sm.params.t_max}
    plan_path = os.path.join(sm.params.scratch, f"plan-{n}.json")
    with open(plan_path, "w") as f:
        json.dump(plan, f)
    out = os.path.join(sm.params.scratch, f"lines-{n}.json")
    subprocess.run([sm.params.jamana, "propose", "--plan", plan_path, "--list", listing, "-o", out], check=True)
    for L in load_json(out)["lines"]:
        rows.append({"round": n, "seeds": n, "sigma": L["sigma"], "mu": L["mu"], "runs_before": len(sub),
                     "cpu_seconds_before": cpu, "line": L["line"], "phi": L["phi"], "se": L["se"],
                     "lo68": L["lo68"], "hi68": L["hi68"], "lo95": L["lo95"], "hi95": L["hi95"],
                     "estimator": L.get("estimator", "")})
df = pd.DataFrame(rows)
what = ("a uniform sweep's lines from its first n seeds (jamana propose's posterior over the grid's phi range "
        f"{sm.params.phi}); cpu_seconds_before = jamsim CPU of those runs and their packings")
atomic_write(sm.output.csv, csv_text(df, provenance.lines(prov), what))
md = "# Uniform sweep: line standard error vs jamsim CPU\n\n" + "\n".join(f"- {x}" for x in provenance.lines(prov))
md += f"\n- {what}\n\n| seeds | σ | μ | runs | CPU s | φ_j1 ± se | φ_j2 ± se | φ_j3 ± se |\n|---|---|---|---|---|---|---|---|\n"
for (n, s, m), g in df.groupby(["seeds", "sigma", "mu"]):
    c = {r.line: f"{r.phi:.4f} ± {r.se:.4f}" for r in g.itertuples()}
    md += (f"| {n} | {s:g} | {m:g} | {g.runs_before.iloc[0] // len(targets)} | {g.cpu_seconds_before.iloc[0]:.0f} | "
           f"{c.get('phi_j1', '–')} | {c.get('phi_j2', '–')} | {c.get('phi_j3', '–')} |\n")
atomic_write(sm.output.md, md)
