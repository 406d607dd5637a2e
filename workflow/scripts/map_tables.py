"""tables/map_rounds.{csv,md}: per round and line, the estimate and standard error from the
runs of the earlier rounds, with the runs and jamsim CPU seconds behind it, and the
points each round placed; tables/map_lines.{csv,md}: the mapping's final lines (the last
round's estimate from every run) and why it stopped."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap import provenance  # noqa: E402
from jammap.tables import atomic_write, csv_text, load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821
prov = load_json(sm.input.provenance)
rounds = [load_json(p) for p in sm.input.rounds]
rows = []
for r in rounds:
    for t in r["targets"]:
        base = {"round": r["round"], "sigma": t["sigma"], "mu": t["mu"], "runs_before": r["basis"]["runs"],
                "cpu_seconds_before": r["basis"]["cpu_seconds"], "points": len(t["points"]),
                "extended": len(t["extend"]), "target_done": t["done"]}
        for L in t["lines"] or [{"line": k, "phi": None, "se": None} for k in ("phi_j1", "phi_j2", "phi_j3")]:
            rows.append(dict(base, line=L["line"], phi=L.get("phi"), se=L.get("se"), lo68=L.get("lo68"),
                             hi68=L.get("hi68"), lo95=L.get("lo95"), hi95=L.get("hi95"), at_target=L.get("at_target")))
df = pd.DataFrame(rows)
last = rounds[-1]
stop = last.get("stop") or {"why": "running", "message": f"round {last['round']} recorded, not yet decided"}
final = df[df["round"] == last["round"]].drop(columns=["points", "extended"]).copy()
final["precision"] = sm.params.precision
final["stop"] = stop["why"]

what = (f"the mapping's rounds: each round's line estimates come from the runs of the rounds before it "
        f"(runs_before, cpu_seconds_before = jamsim CPU of runs and packings); precision {sm.params.precision}, "
        f"budget {sm.params.budget}; stop: {stop['message']}")
atomic_write(sm.output.rounds_csv, csv_text(df, provenance.lines(prov), what))
atomic_write(sm.output.lines_csv, csv_text(final, provenance.lines(prov), "the mapping's final lines; " + what))


def f(v, nd=4):
    return "–" if v is None or pd.isna(v) else f"{v:.{nd}f}"


head = "\n".join(f"- {line}" for line in provenance.lines(prov))
md = f"# Mapping rounds\n\n{head}\n- stop: {stop['message']}\n\n"
md += "| round | σ | μ | runs before | CPU s before | φ_j1 ± se | φ_j2 ± se | φ_j3 ± se | points placed | extended |\n"
md += "|---|---|---|---|---|---|---|---|---|---|\n"
for (k, s, m), g in df.groupby(["round", "sigma", "mu"], sort=True):
    cells = {r.line: f"{f(r.phi)} ± {f(r.se)}" if r.phi is not None and not pd.isna(r.phi) else "–" for r in g.itertuples()}
    r0 = g.iloc[0]
    md += (f"| {k} | {s:g} | {m:g} | {r0.runs_before} | {r0.cpu_seconds_before:.0f} | {cells.get('phi_j1', '–')} | "
           f"{cells.get('phi_j2', '–')} | {cells.get('phi_j3', '–')} | {r0.points} | {r0.extended} |\n")
atomic_write(sm.output.rounds_md, md)
lmd = f"# The mapping's lines\n\n{head}\n- stop: {stop['message']} (precision {sm.params.precision})\n\n"
lmd += "| σ | μ | line | φ | se | 68 % | 95 % | at target |\n|---|---|---|---|---|---|---|---|\n"
for r in final.itertuples():
    lmd += (f"| {r.sigma:g} | {r.mu:g} | {r.line} | {f(r.phi)} | {f(r.se)} | [{f(r.lo68)}, {f(r.hi68)}] | "
            f"[{f(r.lo95)}, {f(r.hi95)}] | {r.at_target} |\n")
atomic_write(sm.output.lines_md, lmd)
