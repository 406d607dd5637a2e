"""figures/convergence.png: each line's standard error vs jamsim CPU seconds, the mapping's
rounds (solid) against uniform sweeps (dashed, map.uniform_reference), one panel per (sigma, mu)."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.tables import atomic_savefig  # noqa: E402

sm = start(snakemake)  # noqa: F821
rounds = pd.read_csv(sm.input.rounds, comment="#").dropna(subset=["se"])
uniform = pd.concat([pd.read_csv(p, comment="#") for p in sm.input.uniform]) if sm.input.uniform else None
targets = sorted({(r.sigma, r.mu) for r in rounds.itertuples()}, key=lambda t: (t[1], t[0]))
fig, axes = plt.subplots(1, max(len(targets), 1), figsize=(5.2 * max(len(targets), 1), 4.2), squeeze=False)
colours = {"phi_j1": "#1f77b4", "phi_j2": "#ff7f0e", "phi_j3": "#d62728"}
for ax, (s, m) in zip(axes[0], targets):
    for line, c in colours.items():
        d = rounds[(rounds.sigma == s) & (rounds.mu == m) & (rounds.line == line)].sort_values("cpu_seconds_before")
        ax.plot(d.cpu_seconds_before, d.se, "o-", color=c, label=f"{line} mapping")
        if uniform is not None:
            u = uniform[(uniform.sigma == s) & (uniform.mu == m) & (uniform.line == line)].sort_values("cpu_seconds_before")
            if len(u):
                ax.plot(u.cpu_seconds_before, u.se, "s--", color=c, alpha=0.7, label=f"{line} uniform")
    if sm.params.precision:
        ax.axhline(sm.params.precision, color="k", lw=0.8, ls=":", label="target")
    ax.set_yscale("log")
    ax.set_xlabel("jamsim CPU seconds (all targets, runs + packings)")
    ax.set_ylabel("standard error of the line (φ)")
    ax.set_title(f"σ = {s:g}, μ = {m:g}")
    ax.legend(fontsize=7)
fig.tight_layout()
atomic_savefig(fig, sm.output[0])
