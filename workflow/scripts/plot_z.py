"""Mean contact number Z (rattlers excluded) at the end of each run vs phi, coloured by
regime; Silbert's isotropic frictional value Z_c = 4.07 for reference (physics.md §5)."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.regimes import COLOURS, REGIMES  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
runs = pd.read_csv(sm.input.runs, comment="#")
mus = sorted(runs.mu.unique())
markers = "osD^v<>p*"
fig, axes = plt.subplots(1, len(mus), figsize=(6.4 * len(mus), 4.6), squeeze=False)
for ax, mu in zip(axes[0], mus):
    d = runs[runs.mu == mu]
    for j, sigma in enumerate(sorted(d.sigma.unique())):
        for reg in REGIMES + ["Undecided"]:
            r = d[(d.sigma == sigma) & (d.regime == reg)]
            if len(r):
                ax.scatter(r.phi, r.z, color=COLOURS[reg], marker=markers[j % len(markers)], s=24,
                           edgecolor="k", linewidth=0.3, label=f"{reg}, σ = {sigma:g}")
    if mu > 0:
        ax.axhline(4.07, color="grey", ls="--", lw=0.8, label="Z_c ≈ 4.07 (isotropic frictional jamming, Silbert 2010)")
    ax.set_xlabel("φ")
    ax.set_ylabel("Z (rattlers excluded), final state")
    ax.set_title(f"μ = {mu:g}")
    ax.legend(fontsize=6, ncol=2)
fig.tight_layout()
fig.savefig(sm.output[0], dpi=120)
