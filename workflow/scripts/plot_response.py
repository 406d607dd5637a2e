"""Figures of the rotating perturbation (paper Figs. 4-6) from `jamana response` outputs:
response_paths.png (a: dr(theta) at the paths' delta_sigma for each phi; b: dr/delta_sigma
at the threshold phi for each delta_sigma), response_anisotropy.png (xi(theta), the
paper's |xi| < 4 % band), response_open.png (the open-path case), response_modulus.png
(G(phi) with its uncertainty)."""
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.tables import atomic_savefig, load_json, read_table  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
R = sm.params.response
runs = read_table(sm.input.runs)
summ = read_table(sm.input.summary)
base = os.path.dirname(sm.input.runs)
first_seed = runs.seed.min()


def path_of(row):
    return load_json(os.path.join(base, row.response_file))["path"]


cmap = plt.get_cmap("viridis")
# Fig. 4
thr = list(R["threshold"]["phi"])
fig, axs = plt.subplots(1, 1 + len(thr), figsize=(5.5 * (1 + len(thr)), 5.2), squeeze=False)
a = axs[0][0]
sel = runs[runs.roles.str.contains("paths") & (runs.seed == first_seed)].sort_values("phi", ascending=False)
for k, (_, r) in enumerate(sel.iterrows()):
    p = path_of(r)
    a.plot(np.array(p["dx"]) * 1e6, np.array(p["dy"]) * 1e6, color=cmap(k / max(1, len(sel) - 1)),
           label=f"φ = {r.phi:g} ({'closed' if r.closed else 'OPEN'}, G = {r.G:.3g})")
a.set_aspect("equal", "datalim")
jammed = sel[sel.closed] if sel.closed.any() else sel
lim = 2.5e6 * jammed.mean_displacement.max() if len(jammed) else 1
a.set_xlim(-lim, lim)
a.set_ylim(-lim, lim)
a.set_xlabel("δx / 10⁻⁶ D  (clipped at 2.5× the largest closed path)")
a.set_ylabel("δy / 10⁻⁶ D")
a.set_title(f"(a) σ = {R['sigma']:g}, δσ = {R['paths']['delta_sigma']:g}, seed {first_seed}", fontsize=9)
a.legend(fontsize=7)
for j, tphi in enumerate(thr):
    b = axs[0][1 + j]
    sel = runs[runs.roles.str.contains("threshold") & (runs.phi == tphi) & (runs.seed == first_seed)].sort_values("delta_sigma")
    for k, (_, r) in enumerate(sel.iterrows()):
        p = path_of(r)
        b.plot(np.array(p["dx"]) / r.delta_sigma, np.array(p["dy"]) / r.delta_sigma, color=cmap(k / max(1, len(sel) - 1)),
               lw=1, label=f"δσ = {r.delta_sigma:g} ({'closed' if r.closed else 'OPEN'}, gap {r.max_gap:.2g})")
    b.set_aspect("equal", "datalim")
    closed = sel[sel.closed]
    ref = closed if len(closed) else sel
    lim = 3 * np.nanmedian(ref.mean_displacement / ref.delta_sigma) if len(ref) else 1
    b.set_xlim(-lim, lim)
    b.set_ylim(-lim, lim)
    b.set_xlabel("δx / δσ  (D per unit stress)")
    b.set_ylabel("δy / δσ")
    b.set_title(f"({chr(98 + j)}) φ = {tphi:g}, σ = {R['sigma']:g}: response per unit δσ (clipped)", fontsize=9)
    b.legend(fontsize=6)
fig.suptitle("Response to a rotating perturbing stress (paper Fig. 4)", fontsize=10)
fig.tight_layout()
atomic_savefig(fig, sm.output.paths, dpi=130)

# Fig. 5
fig, ax = plt.subplots(figsize=(7, 4.5))
sel = runs[runs.roles.str.contains("paths")].sort_values(["phi", "seed"], ascending=[False, True])
phis = sorted(sel.phi.unique(), reverse=True)
for _, r in sel.iterrows():
    p = path_of(r)
    ax.plot(np.array(p["theta"]), np.array(p["xi"]) * 100, color=cmap(phis.index(r.phi) / max(1, len(phis) - 1)),
            ls="-" if r.seed == first_seed else "--", lw=1.4 if r.closed else 0.8, alpha=1 if r.closed else 0.35,
            label=f"φ = {r.phi:g}, seed {r.seed}: max|ξ| = {100 * r.max_abs_xi:.1f} %" + ("" if r.closed else " (open)"))
closed_xi = sel[sel.closed].max_abs_xi
ylim = max(10.0, 250 * closed_xi.max()) if len(closed_xi) else 100.0
ax.set_ylim(-ylim, ylim)
ax.axhspan(-4, 4, color="grey", alpha=0.15, label="paper: |ξ| < 4 %")
ax.set_xlabel("θ")
ax.set_ylabel("ξ(θ) / %")
ax.set_title(f"Anisotropy of the response, σ = {R['sigma']:g}, δσ = {R['paths']['delta_sigma']:g} (paper Fig. 5)", fontsize=9)
ax.legend(fontsize=6, ncol=2)
fig.tight_layout()
atomic_savefig(fig, sm.output.xi, dpi=130)

# Fig. 6
fig, ax = plt.subplots(figsize=(6, 5.2))
sel = runs[runs.roles.str.contains("open")].sort_values(["phi", "seed"])
for k, (_, r) in enumerate(sel.iterrows()):
    p = path_of(r)
    ax.plot(np.array(p["dx"]) * 1e6, np.array(p["dy"]) * 1e6, lw=1, color=plt.get_cmap("tab10")(k),
            label=f"φ = {r.phi:g}, seed {r.seed}: {'closed' if r.closed else 'OPEN'}, gap {r.max_gap:.2g}")
ax.set_aspect("equal", "datalim")
ax.set_xlabel("δx / 10⁻⁶ D")
ax.set_ylabel("δy / 10⁻⁶ D")
ax.set_title(f"σ = {R['sigma']:g}, δσ = {R['open']['delta_sigma']:g} (paper Fig. 6: φ = 0.606 open)", fontsize=9)
ax.legend(fontsize=7)
fig.tight_layout()
atomic_savefig(fig, sm.output.spiral, dpi=130)

# G(phi)
fig, ax = plt.subplots(figsize=(6, 4.5))
s = summ[summ.case == "paths"].sort_values("phi")
ax.errorbar(s.phi, s.G, yerr=s.G_err, fmt="o-", capsize=3, label="mean over seeds (± uncertainty)")
sel = runs[runs.roles.str.contains("paths")]
ax.scatter(sel.phi, sel.G, c=np.where(sel.closed, "k", "r"), s=12, zorder=3, label="single runs (red: open)")
ax.set_xlabel("φ")
ax.set_ylabel("G = δσ L_z / ⟨|δr|⟩")
ax.set_yscale("log")
ax.set_title(f"Shear modulus of the jammed states, σ = {R['sigma']:g}, δσ = {R['paths']['delta_sigma']:g}", fontsize=9)
ax.legend(fontsize=7)
fig.tight_layout()
atomic_savefig(fig, sm.output.modulus, dpi=130)
