"""t_jam: Kaplan-Meier survival S(t) (probability of not yet being jammed) per phi, and
t_jam of every run vs phi (censored runs as open triangles at the end of the run)."""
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
from jammap.tables import load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
runs = pd.read_csv(sm.input.runs, comment="#")
points = load_json(sm.input.phase)["points"]
keys = sorted({(p["sigma"], p["mu"]) for p in points}, key=lambda k: (k[1], k[0]))
fig, axes = plt.subplots(len(keys), 2, figsize=(11, 3.8 * len(keys)), squeeze=False)
for (sigma, mu), (ax1, ax2) in zip(keys, axes):
    pts = sorted((p for p in points if p["sigma"] == sigma and p["mu"] == mu), key=lambda p: p["phi"])
    cmap = plt.get_cmap("viridis")
    for i, p in enumerate(pts):
        km = p["t_jam_kaplan_meier"]
        t, s = [0.0] + list(km["time"]) + [km["horizon"]], [1.0] + list(km["survival"])
        s = s + [s[-1]]
        ax1.step(t, s, where="post", color=cmap(i / max(len(pts) - 1, 1)), label=f"φ = {p['phi']:g}")
    ax1.set_xscale("symlog", linthresh=1)
    ax1.set_xlabel("t [τ]")
    ax1.set_ylabel("S(t) = P(t_jam > t)")
    ax1.set_title(f"Kaplan-Meier, σ = {sigma:g}, μ = {mu:g}")
    ax1.legend(fontsize=6, ncol=2)
    d = runs[(runs.sigma == sigma) & (runs.mu == mu)]
    for reg in REGIMES + ["Undecided"]:
        r = d[d.regime == reg]
        if not len(r):
            continue
        jammed = r[r.jammed.astype(bool)]
        cens = r[~r.jammed.astype(bool)]
        ax2.scatter(jammed.phi, np.maximum(jammed.t_jam, 1e-2), color=COLOURS[reg], label=reg, s=20, zorder=3)
        ax2.scatter(cens.phi, cens.observed_until, marker="^", facecolor="none", edgecolor=COLOURS[reg],
                    label=f"{reg} (censored)", s=30, zorder=3)
    ax2.set_yscale("log")
    ax2.set_xlabel("φ")
    ax2.set_ylabel("t_jam [τ] (t_jam = 0 drawn at 0.01)")
    ax2.set_title("t_jam per run")
    ax2.legend(fontsize=6)
fig.tight_layout()
fig.savefig(sm.output[0], dpi=120)
