"""Phase diagram in the phi-sigma plane, one panel per mu: every run a dot coloured by its
regime (seeds spread vertically), the lines phi_j1 < phi_j2 < phi_j3 with error bands."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.regimes import COLOURS, REGIMES  # noqa: E402

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
runs = pd.read_csv(sm.input.runs, comment="#")
lines = pd.read_csv(sm.input.lines, comment="#")
mus = sorted(runs.mu.unique())
fig, axes = plt.subplots(1, len(mus), figsize=(6.4 * len(mus), 4.8), squeeze=False)
for ax, mu in zip(axes[0], mus):
    d = runs[runs.mu == mu]
    sigmas = sorted(d.sigma.unique())
    dsig = (np.diff(sigmas).min() if len(sigmas) > 1 else max(sigmas[0], 0.1)) * 0.3
    seeds = sorted(d.seed.unique())
    offset = {s: (i - (len(seeds) - 1) / 2) / max(len(seeds), 1) * dsig for i, s in enumerate(seeds)}
    for reg in REGIMES + ["Undecided"]:
        r = d[d.regime == reg]
        if len(r):
            ax.scatter(r.phi, r.sigma + r.seed.map(offset), s=28, color=COLOURS[reg], label=reg,
                       edgecolor="k", linewidth=0.3, zorder=3)
    L = lines[lines.mu == mu].sort_values("sigma")
    for key, style in (("j1", "-"), ("j2", "--"), ("j3", ":")):
        v, e = L[f"phi_{key}"].to_numpy(float), L[f"err_{key}"].to_numpy(float)
        ok = np.isfinite(v)
        if not ok.any():
            continue
        s = L.sigma.to_numpy(float)[ok]
        ax.errorbar(v[ok], s, xerr=np.nan_to_num(e[ok]), fmt="o" + style, color="k", ms=3, capsize=3,
                    label=f"φ_{key}", zorder=4)
        if ok.sum() > 1:
            ax.fill_betweenx(s, v[ok] - np.nan_to_num(e[ok]), v[ok] + np.nan_to_num(e[ok]), color="k", alpha=0.12)
    ax.set_xlabel("φ")
    ax.set_ylabel("σ  [m/(D τ²)]")
    ax.set_title(f"μ = {mu:g}  ({len(d)} runs, {d.seed.nunique()} seeds per point)")
    ax.set_ylim(min(sigmas) - 2 * dsig, max(sigmas) + 2 * dsig)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
fig.suptitle(f"Regimes of the sheared slab ({runs.fidelity.iloc[0]} fidelity)")
fig.tight_layout()
fig.savefig(sm.output[0], dpi=120)
