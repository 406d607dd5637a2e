"""Phase diagram in the phi-sigma plane, one panel per mu: every sampled run a dot coloured
by its regime (the runs at one (sigma, phi) spread vertically; a mapping's extended runs
ringed), the lines phi_j1 < phi_j2 < phi_j3 with their uncertainty bands (+-1 and +-2
standard errors at each sigma, and between the sigmas)."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.regimes import COLOURS, REGIMES  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
runs = pd.read_csv(sm.input.runs, comment="#")
lines = pd.read_csv(sm.input.lines, comment="#")
mus = sorted(runs.mu.unique())
fig, axes = plt.subplots(1, len(mus), figsize=(6.4 * len(mus), 4.8), squeeze=False)
for ax, mu in zip(axes[0], mus):
    d = runs[runs.mu == mu]
    sigmas = sorted(d.sigma.unique())
    dsig = (np.diff(sigmas).min() if len(sigmas) > 1 else max(sigmas[0], 0.1)) * 0.3
    # the runs at one (sigma, phi), by seed, spread over +-dsig/2 around sigma
    d = d.sort_values(["sigma", "phi", "seed"]).copy()
    rank = d.groupby(["sigma", "phi"]).cumcount()
    count = d.groupby(["sigma", "phi"]).seed.transform("count")
    most = max(int(count.max()), 1)
    d["y"] = d.sigma + (rank - (count - 1) / 2) / most * dsig
    for reg in REGIMES + ["Undecided"]:
        r = d[d.regime == reg]
        if len(r):
            ax.scatter(r.phi, r.y, s=22 if most <= 4 else 12, color=COLOURS[reg], label=reg,
                       edgecolor="k", linewidth=0.3, zorder=3)
    if "t_max" in d and d.t_max.nunique() > 1:
        ext = d[d.t_max > d.t_max.min()]
        ax.scatter(ext.phi, ext.y, s=60, facecolor="none", edgecolor="k", linewidth=0.8, zorder=3,
                   label=f"extended (t_max > {d.t_max.min():g})")
    L = lines[lines.mu == mu].sort_values("sigma")
    for key, style in (("j1", "-"), ("j2", "--"), ("j3", ":")):
        v, e = L[f"phi_{key}"].to_numpy(float), L[f"err_{key}"].to_numpy(float)
        ok = np.isfinite(v)
        if not ok.any():
            continue
        s = L.sigma.to_numpy(float)[ok]
        ax.errorbar(v[ok], s, xerr=np.nan_to_num(e[ok]), fmt="o" + style, color="k", ms=3, capsize=3,
                    label=f"φ_{key}", zorder=4)
        ee = np.nan_to_num(e[ok])
        for vi, ei, si in zip(v[ok], ee, s):
            for k, alpha in ((2, 0.07), (1, 0.15)):
                ax.fill_betweenx([si - 0.8 * dsig, si + 0.8 * dsig], vi - k * ei, vi + k * ei, color="k",
                                 alpha=alpha, lw=0, zorder=1)
        if ok.sum() > 1:
            ax.fill_betweenx(s, v[ok] - ee, v[ok] + ee, color="k", alpha=0.12)
    ax.set_xlabel("φ")
    ax.set_ylabel("σ  [m/(D τ²)]")
    ax.set_title(f"μ = {mu:g}: {len(d)} runs at {d.groupby(['sigma', 'phi']).ngroups} (σ, φ); "
                 f"bands ±1, ±2 standard errors", fontsize=9)
    ax.set_ylim(min(sigmas) - 2 * dsig, max(sigmas) + 2 * dsig)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
fig.suptitle(f"Regimes of the sheared slab ({runs.fidelity.iloc[0]} fidelity)")
fig.tight_layout()
fig.savefig(sm.output[0], dpi=120)
