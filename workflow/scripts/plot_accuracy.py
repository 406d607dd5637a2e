"""results/accuracy/accuracy.png: error against cost, one curve per knob, at the static
level (|G/k_n error|) and the phase level (share of runs whose regime changed), with the
Pareto front (no other setting is both cheaper and more accurate) marked."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.tables import atomic_savefig  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)

df = pd.read_csv(sm.input.csv, comment="#", dtype={"value": str}, keep_default_na=False,
                 na_values={c: [""] for c in ("static_cpu_s", "phase_cpu_s", "static_G_over_kn_rel_error",
                                               "phase_regime_changes", "phase_runs")})
for c in df.columns:
    if c not in ("knob", "value"):
        df[c] = pd.to_numeric(df[c], errors="ignore")
MARKERS = {"preset": "h", "reference": "*", "dt_over_tc": "o", "k_n": "s", "skin": "^", "box": "D", "t_max": "v", "seeds": "P",
           "early": "X"}


def pareto(points):
    """Indices of the points no other point beats in both cost and error."""
    keep = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in points):
            keep.append(i)
    return keep


fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
panels = [
    # G scales with k_n (a softer contact is a softer material): the error is that of G/k_n
    ("static_cpu_s", lambda d: d["static_G_over_kn_rel_error"].abs(),
     "static level: |(G/k_n) / (G/k_n)_ref − 1|", axes[0]),
    ("phase_cpu_s", lambda d: d["phase_regime_changes"] / d["phase_runs"], "phase level: runs whose regime changed",
     axes[1]),
]
for cost_col, error_of, title, ax in panels:
    if cost_col not in df:
        ax.set_visible(False)
        continue
    d = df[df[cost_col].notna()].copy()
    d["error"] = error_of(d)
    d = d[d["error"].notna()]
    floor = 1e-4 if "static" in cost_col else 0.5 / max(1.0, d["phase_runs"].max())
    d["shown"] = d["error"].clip(lower=floor)  # a zero error would not show on a log axis
    for knob, g in d.groupby("knob", sort=False):
        g = g.sort_values(cost_col)
        ax.plot(g[cost_col], g["shown"], marker=MARKERS.get(knob, "o"), ms=9 if knob == "reference" else 6,
                ls="-" if len(g) > 1 else "none", label=knob)
        for _, r in g.iterrows():
            if knob != "reference" and isinstance(r["value"], str) and r["value"]:
                ax.annotate(r["value"] if knob == "preset" else f"{float(r['value']):g}", (r[cost_col], r["shown"]),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
    front = d.iloc[pareto(list(zip(d[cost_col], d["error"])))].sort_values(cost_col)
    ax.plot(front[cost_col], front["shown"], color="k", lw=2, alpha=0.3, label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("jamsim CPU seconds for the level")
    ax.set_title(title, fontsize=10)
    ax.axhline(floor, color="grey", lw=0.5, ls=":")
    ax.text(ax.get_xlim()[0], floor, " zero error drawn here", fontsize=7, va="bottom", color="grey")
for ax in axes:
    ax.legend(fontsize=8)
fig.suptitle(f"error against cost, one knob at a time from the reference ({len(df)} settings)", fontsize=11)
fig.tight_layout()
atomic_savefig(fig, sm.output[0])
