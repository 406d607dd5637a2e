"""v(t) of the top plate, one run per regime: the instantaneous velocity (thin, rings when
jammed) and the 2 tau block velocity from the displacement (what jamana classify uses)."""
import os
import sys

import h5py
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
base = os.path.dirname(sm.input.runs)
# One run per regime: at the sigma, mu with most runs; the median-phi run of that regime.
sizes = runs.groupby(["sigma", "mu"]).size()
# the paper's Fig. 2 point (sigma = 0.5, mu = 0.8) when it is among the best-covered
target = min(sizes[sizes == sizes.max()].index, key=lambda k: (abs(k[0] - 0.5) + abs(k[1] - 0.8), k))
d = runs[(runs.sigma == target[0]) & (runs.mu == target[1])]
# A summarised run (a mapping resumed from its summaries, docs/workflow.md) has no run
# file here: the panels draw the runs that have one, and say how many were left out.
has_file = d.run_file.map(lambda p: os.path.exists(os.path.join(base, p)))
summarised = int((~has_file).sum())
d = d[has_file]
fig, axes = plt.subplots(len(REGIMES), 1, figsize=(7, 2.1 * len(REGIMES)), sharex=True)
for ax, reg in zip(axes, REGIMES):
    r = d[d.regime == reg].sort_values(["phi", "seed"])
    if not len(r):
        ax.text(0.5, 0.5, f"no {reg} run" + (" with a run file here" if summarised else ""),
                transform=ax.transAxes, ha="center")
        ax.set_ylabel("v_x [D/τ]")
        continue
    row = r.iloc[len(r) // 2]
    with h5py.File(os.path.join(base, row.run_file), "r") as f:
        t = f["/observables/plate_velocity/time"][:]
        v = f["/observables/plate_velocity/value"][:, 0]
        x = f["/observables/plate_position/value"][:, 0]
    ax.plot(t, v, lw=0.4, color=COLOURS[reg], alpha=0.6, label="instantaneous")
    edges = np.arange(t[0], t[-1] + 1e-9, 2.0)
    idx = np.searchsorted(t, edges)
    idx = idx[idx < len(t)]
    tb, vb = 0.5 * (t[idx[1:]] + t[idx[:-1]]), np.diff(x[idx]) / np.diff(t[idx])
    ax.plot(tb, vb, "k-", lw=1.2, label="2 τ block velocity")
    tj = "" if pd.isna(row.t_jam) else f", t_jam = {row.t_jam:.3g} τ"
    ax.set_title(f"{reg}: φ = {row.phi:g}, seed {row.seed}{tj}", fontsize=9)
    ax.set_ylabel("v_x [D/τ]")
    ax.axhline(0, color="grey", lw=0.5)
axes[0].legend(fontsize=7, loc="upper right")
axes[-1].set_xlabel("t [τ]")
fig.suptitle(f"Top-plate velocity, σ = {target[0]:g}, μ = {target[1]:g}"
             + (f"\n({summarised} summarised runs without a run file left out)" if summarised else ""))
if summarised:
    print(f"{summarised} summarised runs without a run file left out", file=sys.stderr)
fig.tight_layout()
fig.savefig(sm.output[0], dpi=120)
