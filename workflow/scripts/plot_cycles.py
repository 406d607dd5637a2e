"""Figures of the stress cycles (paper Figs. 7-9) from `jamana cycle` and the fits:
cycle_curves.png: strain vs applied sigma over the cycle for each phi of the two smallest
sigma_m (first seed); residual_strain.png: (a) epsilon_r(phi) for every sigma_m (Fig. 9),
(b) epsilon_r against phi_j3 - phi on log axes with the fitted power law (Fig. 8)."""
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
C = sm.params.cycle
runs = read_table(sm.input.runs)
summ = read_table(sm.input.summary)
base = os.path.dirname(sm.input.runs)
ramp0 = float(C["t_ramp"])
first_seed = runs.seed.min()
cmap = plt.get_cmap("viridis")


sweeps = sorted(sw["sigma_max"] for sw in C["sweeps"])[:2]
fig, axes = plt.subplots(1, len(sweeps), figsize=(6 * len(sweeps), 4.6), squeeze=False)
for ax, s in zip(axes[0], sweeps):
    sel = runs[(runs.sigma_m == s) & (runs.ramp_time == ramp0) & (runs.seed == first_seed)].sort_values("phi")
    for k, (_, r) in enumerate(sel.iterrows()):
        c = load_json(os.path.join(base, r.cycle_file))["curve"]
        ax.plot(np.array(c["strain"]), np.array(c["sigma"]), color=cmap(k / max(1, len(sel) - 1)), lw=1,
                label=f"φ = {r.phi:g}: ε_r = {r.residual_strain:.2g}")
    ax.set_xlabel("strain ε = Δx / L_z")
    ax.set_ylabel("applied σ")
    ax.set_xscale("symlog", linthresh=1e-6)
    ax.set_title(f"stress cycle 0 → σ_m = {s:g} → 0 in 2×{ramp0:g} τ, seed {first_seed} (paper Fig. 7)", fontsize=9)
    ax.legend(fontsize=6)
fig.tight_layout()
atomic_savefig(fig, sm.output.curves, dpi=130)

fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8))
pts = summ[(summ.case == "point") & (summ.ramp_time == ramp0)]
fits = summ[summ.case == "fit"]
# the fit in eps_r (its phi_j3 sets the x of panel b); the fit in log eps_r is in the tables
if "law" in fits.columns:
    fits = fits[fits.law == "residual_strain"]
plotted = False
for k, s in enumerate(sorted(pts.sigma_m.unique())):
    d = pts[pts.sigma_m == s].sort_values("phi")
    col = plt.get_cmap("tab10")(k)
    a.errorbar(d.phi, d.residual_strain, yerr=d.residual_strain_err, fmt="o-", color=col, capsize=2, ms=4,
               label=f"σ_m = {s:g}")
    f = fits[(fits.sigma_m == s) & (fits.ramp_time == ramp0)]
    if len(f) and bool(f.fit_ok.iloc[0]):
        f = f.iloc[0]
        x = f.phi_j3 - d.phi
        ok = (x > 0) & (d.residual_strain > 0)
        plotted = plotted or bool(ok.any())
        b.errorbar(x[ok], d.residual_strain[ok], yerr=d.residual_strain_err[ok], fmt="o", color=col, ms=4, capsize=2)
        xx = np.logspace(np.log10(max(x[ok].min(), 1e-4)), np.log10(x[ok].max()), 50) if ok.any() else np.array([])
        b.plot(xx, f.a * xx ** f.b, color=col,
               label=f"σ_m = {s:g}: a = {f.a:.3g}, φ_j3 = {f.phi_j3:.4f} ± {f.phi_j3_err:.4f}, b = {f.b:.2f} ± {f.b_err:.2f}")
    else:
        br = summ[(summ.case == "bracket") & (summ.sigma_m == s) & (summ.ramp_time == ramp0)]
        note = f.note.iloc[0][:50] if len(f) else "no fit"
        if len(br) and br.phi_j3.notna().iloc[0]:
            pj = br.phi_j3.iloc[0]
            x = pj - d.phi
            ok = (x > 0) & (d.residual_strain > 0)
            plotted = plotted or bool(ok.any())
            b.errorbar(x[ok], d.residual_strain[ok], yerr=d.residual_strain_err[ok], fmt="s", mfc="none", color=col,
                       ms=4, capsize=2, label=f"σ_m = {s:g}: {note}; x from the φ_j3 bracket midpoint {pj:.4f}")
        else:
            b.plot([], [], color=col, label=f"σ_m = {s:g}: {note}")
a.axhline(0, color="grey", lw=0.6)
a.set_xlabel("φ")
a.set_ylabel("residual strain ε_r")
a.set_yscale("symlog", linthresh=1e-6)
a.set_title("(a) ε_r(φ) per σ_m (paper Fig. 9)", fontsize=9)
a.legend(fontsize=7)
if plotted:
    b.set_xscale("log")
    b.set_yscale("log")
else:
    b.text(0.5, 0.5, "no successful fit", ha="center", transform=b.transAxes)
b.set_xlabel("φ_j3 − φ")
b.set_ylabel("ε_r")
b.set_title("(b) ε_r = a (φ_j3 − φ)^b, jamana fit (paper Fig. 8: b ≈ 1.2, φ_j3 ≈ 0.6495 at σ_m = 5·10⁻³)", fontsize=9)
b.legend(fontsize=6)
fig.tight_layout()
atomic_savefig(fig, sm.output.strain, dpi=130)
