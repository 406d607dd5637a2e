"""results/paper-comparison.md: each claim of the paper (physics.md §6) beside our number,
the fidelity and CPU time that produced it, and whether it agrees. Every number is read
from a table this workflow wrote (the path is given in each row); nothing is typed in.
The Hessian row is left for `jamana hessian` (another engineer's work)."""
import math
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from experiments_common import atomic_write, read_table  # noqa: E402

sm = snakemake  # noqa: F821
sys.stderr = open(sm.log[0], "w")
R, C = sm.params.response, sm.params.cycle
fid = sm.params.fidelity
cfg = sm.params.config
force = read_table(sm.input.force)
rruns = read_table(sm.input.response_runs)
rsum = read_table(sm.input.response)
cruns = read_table(sm.input.cycle_runs)
csum = read_table(sm.input.cycle)
out_dir = os.path.dirname(os.path.abspath(sm.output[0]))
rel = lambda p: os.path.relpath(os.path.abspath(p), out_dir)  # noqa: E731
ramp0 = float(C["t_ramp"])


def cpu(df):
    return f"{df.cost_run_s.sum():.0f} s ({len(df)} runs)"


def nan(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


rows = []


def row(claim, paper, ours, cost, source, verdict, why=""):
    rows.append((claim, paper, ours, cost, source, verdict, why))


# 1. Force network
for _, r in force.iterrows():
    ratio = r.anisotropy_strong / r.anisotropy_all if r.anisotropy_all > 0 else float("inf")
    row(f"Fig. 3: all contacts isotropic, strongest 10 % anisotropic along the principal stress (φ = {r.phi:g}, σ = {r.sigma:g})",
        "qualitative (pictures)",
        f"fabric anisotropy all {r.anisotropy_all:.3f}, strong {r.anisotropy_strong:.3f} (×{ratio:.1f}); strong principal "
        f"direction ({r.principal_strong}), {r.angle_strong_to_compression_deg:.0f}° from the compressive axis (1, 0, −1)/√2; "
        f"strong network spans the plates: {r.strong_percolates}",
        f"{r.cost_run_s:.0f} s (1 run)", rel(sm.input.force),
        "agrees" if ratio >= 2 and r.angle_strong_to_compression_deg < 25 else "partly",
        "criterion: strong anisotropy ≥ 2× that of all contacts, and the strong principal direction within 25° of the compressive axis")

# 2. |xi| < 4 %
paths = rruns[rruns.roles.str.contains("paths")]
closed_paths = paths[paths.closed]
if len(closed_paths):
    worst = closed_paths.max_abs_xi.max()
    w = closed_paths.loc[closed_paths.max_abs_xi.idxmax()]
    row("Fig. 5: |ξ(θ)| < 4 % for small δσ", "< 0.04",
        f"max|ξ| over the {len(closed_paths)} closed runs at δσ = {R['paths']['delta_sigma']:g}: {worst:.3f} "
        f"(φ = {w.phi:g}, seed {w.seed}); median {closed_paths.max_abs_xi.median():.3f}",
        cpu(paths), rel(sm.input.response_runs), "agrees" if worst < 0.04 else "disagrees",
        "" if worst < 0.04 else "see the notes below")
else:
    row("Fig. 5: |ξ(θ)| < 4 % for small δσ", "< 0.04", "no closed path to measure ξ on", cpu(paths),
        rel(sm.input.response_runs), "not measured")

# 3. closed paths at the listed phi
s = rsum[rsum.case == "paths"].sort_values("phi", ascending=False)
txt = "; ".join(f"φ = {r.phi:g}: {int(r.closed)}/{int(r.seeds)}" for _, r in s.iterrows())
allclosed = bool((s.closed == s.seeds).all())
row(f"Fig. 4a: closed paths at σ = 10⁻², δσ = 10⁻⁴, φ ∈ {{0.655, 0.630, 0.617, 0.613, 0.610}}", "all closed",
    f"closed runs per φ: {txt}", cpu(paths), rel(sm.input.response), "agrees" if allclosed else "disagrees")

# 4. open path at 0.606
o = rsum[rsum.case == "open"].sort_values("phi", ascending=False)
for _, r in o.iterrows():
    expect_open = abs(r.phi - 0.606) < 1e-9
    verdict = ("agrees" if r.closed == 0 else "disagrees") if expect_open else "(our extra point)"
    row(f"Fig. 6: open path (restored flow) at φ = {r.phi:g}, δσ = 10⁻⁴" if expect_open else
        f"extra: where does the path open at this fidelity? φ = {r.phi:g}",
        "open" if expect_open else "–", f"{int(r.closed)}/{int(r.seeds)} closed, worst gap {r.max_gap_worst:.3g} ⟨|δr|⟩",
        cpu(rruns[rruns.roles.str.contains("open") & (rruns.phi == r.phi)]), rel(sm.input.response), verdict)

# 5. delta_sigma_c / sigma >= 1e-3, per threshold state
for tphi in sorted(rsum[rsum.case == "threshold"].phi.unique()):
    t = rsum[(rsum.case == "threshold") & (rsum.phi == tphi)]
    truns = rruns[rruns.roles.str.contains("threshold") & (rruns.phi == tphi)]
    small = truns[truns.delta_sigma == truns.delta_sigma.min()]
    lows = [v for v in t.dsc_lower_over_sigma if not nan(v)]
    txt = "; ".join(f"seed {int(r.seed)}: δσ_c/σ ∈ ({'–' if nan(r.dsc_lower_over_sigma) else f'{r.dsc_lower_over_sigma:.3g}'}, "
                    f"{'–' if nan(r.dsc_upper_over_sigma) else f'{r.dsc_upper_over_sigma:.3g}'}]"
                    + ("" if r.monotonic else " (not monotonic)") for _, r in t.iterrows())
    creep = small.creep_over_dr.max()
    txt += f"; creep before δσ at the smallest δσ: up to {creep:.3g} ⟨|δr|⟩"
    if len(t) and all(not nan(v) for v in t.dsc_lower_over_sigma):
        verdict = "agrees" if min(lows) >= 1e-3 else "disagrees"
    elif len(t) and all(nan(v) for v in t.dsc_lower_over_sigma):
        verdict = ("not measured: the state was still creeping under σ" if creep > 0.1 else
                   "disagrees (open at every δσ)")
    else:
        verdict = "partly"
    paper_phi = abs(tphi - 0.617) < 1e-9
    row(f"§3: no fragility for δσ/σ < 10⁻³ (δσ_c/σ ≥ 10⁻³), φ = {tphi:g}" + ("" if paper_phi else " (our extra state)"),
        "≥ 10⁻³ (at φ = 0.617)", txt, cpu(truns), rel(sm.input.response), verdict,
        "δσ_c lies in (largest closed, smallest open]")

# 6. rate check (rotate)
for _, r in rsum[rsum.case == "rate_check"].iterrows():
    ok = bool(r.G_agrees) and bool(r.xi_agrees)
    row(f"quasi-static: period ×{r.period2 / r.period:g} gives the same G and max|ξ| (φ = {r.phi:g})", "(our check)",
        f"G {r.G:.4g} ± {r.G_err:.2g} vs {r.G2:.4g} ± {r.G2_err:.2g}; max|ξ| {r.max_abs_xi:.3f} ± {r.max_abs_xi_err:.3f} vs "
        f"{r.max_abs_xi2:.3f} ± {r.max_abs_xi2_err:.3f}; closed {int(r.closed)}/{int(r.seeds)} vs {int(r.closed2)}/{int(r.seeds)}",
        cpu(rruns[rruns.roles.str.contains("rate_check") & (rruns.phi == r.phi)]), rel(sm.input.response),
        "agrees" if ok else "disagrees", "2σ criterion (tables/response_summary.md)")

# 7. G(phi)
s = rsum[rsum.case == "paths"].sort_values("phi")
row("§3: a well defined shear modulus G = δσ/ε", "no number given",
    "; ".join(f"φ = {r.phi:g}: {r.G:.4g} ± {r.G_err:.2g}" for _, r in s.iterrows()),
    cpu(paths), rel(sm.input.response), "(no paper value)", "units m/(D τ²); draft stiffness k_n = 2·10⁴ (paper 2·10⁵)")

# 8. fits
fits = csum[csum.case == "fit"]
for _, f in fits[fits.ramp_time == ramp0].iterrows():
    c = cruns[(cruns.sigma_m == f.sigma_m) & (cruns.ramp_time == ramp0)]
    if bool(f.fit_ok):
        ours = (f"b = {f.b:.3g} ± {f.b_err:.2g}, φ_j3 = {f.phi_j3:.4f} ± {f.phi_j3_err:.4f}, a = {f.a:.3g}, "
                f"χ²/dof {f.chi2_per_dof:.3g}")
    else:
        ours = f.note
    if abs(f.sigma_m - 5e-3) < 1e-12:
        if bool(f.fit_ok):
            vb = "agrees" if abs(f.b - 1.2) <= max(2 * f.b_err, 0.2) else "disagrees"
            vp = "agrees" if abs(f.phi_j3 - 0.6495) <= max(2 * f.phi_j3_err, 0.002) else "disagrees"
        else:
            vb = vp = "not measured (fit failed)"
        row("Fig. 8: ε_r = a(φ_j3 − φ)^b with b ≈ 1.2 (σ_m = 5·10⁻³)", "b ≈ 1.2", ours, cpu(c), rel(sm.input.cycle), vb,
            "agreement: within 2 errors or 0.2")
        row("Fig. 8: φ_j3 ≈ 0.6495 at σ_m = 5·10⁻³", "0.6495", ours, cpu(c), rel(sm.input.cycle), vp,
            "agreement: within 2 errors or 0.002")
    else:
        row(f"residual-strain fit at σ_m = {f.sigma_m:g}", "–", ours, cpu(c), rel(sm.input.cycle), "(no paper value)")

# 9. larger sigma_m: eps_r > 0 above phi_j3
big = max(sw["sigma_max"] for sw in C["sweeps"])
f5 = fits[(abs(fits.sigma_m - 5e-3) < 1e-12) & (fits.ramp_time == ramp0)]
if len(f5) and bool(f5.fit_ok.iloc[0]):
    pj3 = f5.phi_j3.iloc[0]
    pts = csum[(csum.case == "point") & (csum.sigma_m == big) & (csum.ramp_time == ramp0) & (csum.phi > pj3)]
    pos = pts[pts.residual_strain > 2 * pts.residual_strain_err]
    row(f"Fig. 9: at larger σ_m, ε_r > 0 also above φ_j3 (σ_m = {big:g}, φ > {pj3:.4f})", "ε_r > 0",
        f"{len(pos)}/{len(pts)} points with ε_r > 2u: " +
        "; ".join(f"φ = {r.phi:g}: {r.residual_strain:.2g} ± {r.residual_strain_err:.1g}" for _, r in pts.iterrows()),
        cpu(cruns[cruns.sigma_m == big]), rel(sm.input.cycle),
        "agrees" if len(pts) and len(pos) else ("not measured (no φ above φ_j3)" if not len(pts) else "disagrees"))
else:
    row(f"Fig. 9: at larger σ_m, ε_r > 0 also above φ_j3 (σ_m = {big:g})", "ε_r > 0", "φ_j3 at σ_m = 5·10⁻³ not fitted",
        cpu(cruns[cruns.sigma_m == big]), rel(sm.input.cycle), "not measured")

# 10. rate check (cycle)
for _, r in csum[csum.case == "rate_check"].iterrows():
    row(f"§4: halving the ramp rate does not change ε_r (σ_m = {r.sigma_m:g}, φ = {r.phi:g})", "unchanged",
        f"{r.residual_strain:.3g} ± {r.residual_strain_err:.2g} (ramp {r.ramp_time:g} τ) vs {r.residual_strain2:.3g} ± "
        f"{r.residual_strain2_err:.2g} (ramp {r.ramp_time2:g} τ)",
        cpu(cruns[(cruns.sigma_m == r.sigma_m) & (cruns.phi == r.phi)]), rel(sm.input.cycle),
        "agrees" if bool(r.agrees) else "disagrees", "2σ criterion (tables/cycle_summary.md)")

# 11. Hessian: another engineer's result
row("§3: the Hessian of the jammed states has no unstable modes (only zero modes from rattlers and modes of the stable sign)",
    "no unstable modes", "**NOT MEASURED HERE** — the result of another engineer's `jamana hessian` goes in this row",
    "–", "–", "pending", "")

total = rruns.cost_run_s.sum() + cruns.cost_run_s.sum() + force.cost_run_s.sum()
md = "# The paper's claims beside our numbers\n\n"
md += (f"Generated by `workflow/scripts/paper_comparison.py` (rule `paper_comparison`) from the tables of config "
       f"`{cfg['name']}`: fidelity **{fid}**")
if cfg.get("experiments", {}).get("note"):
    md += f" ({cfg['experiments']['note']})"
md += (f". jamsim CPU time of the runs behind this page: {total:.0f} s (single-threaded runs; packings not included; "
       f"the tables state the totals with packings). Every number below is read from the file named in its row.\n\n")
md += "| claim (paper) | paper | ours | cost (jamsim CPU) | from | verdict | criterion / note |\n|---|---|---|---|---|---|---|\n"
for r in rows:
    md += "| " + " | ".join(str(x).replace("|", "\\|") for x in r) + " |\n"
md += ("\nVerdicts: *agrees* / *disagrees* by the criterion in the last column; *partly* when some cases agree; "
       "*(no paper value)* where the paper gives no number. Draft fidelity has k_n ten times softer than the paper and "
       "a box of 8×8×8 D instead of 16×16×8 D (docs/scene.md), so φ lines and moduli are not expected to match "
       "to the paper's precision.\n")
if sm.input.get("discussion"):
    with open(sm.input.discussion) as f:
        md += "\n" + f.read()
atomic_write(sm.output[0], md)
