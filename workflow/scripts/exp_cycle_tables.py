"""Tables of the stress cycle 0 -> sigma_m -> 0 (paper Figs. 7-9; docs/physics.md §6.4) from
`jamana cycle` of every cycle run and `jamana fit --law residual_strain` per sweep:

tables/cycle_runs.{csv,md}: one row per run (epsilon_r, its ringing spread, settled, peak
  strain, secant modulus, loop area, cost, its packing's phi on the bulk, outer-centres
  and mean-centres scales: jammap.phi_scales; NaN where the packing's summary predates them
  or the packing has no plates; and the state it starts from, normal stress and contacts at
  t = 0: jammap.start_state, NaN where its summary predates them).
tables/cycle_summary.{csv,md}: epsilon_r per (sigma_m, ramp, phi) over seeds; the fit
  epsilon_r = a (phi_j3 - phi)^b per sweep (or why it failed); the rate check (ramp time
  x factor, i.e. the rate divided by it).

A mean over seeds and its uncertainty, and whether two values agree: jammap.stats
(combine, agree), with one run's error = jamana's residual_strain_spread (std of the
strain over the settle window)."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.experiment_tables import md_header, per_run, provenance, write_csv  # noqa: E402
from jammap.experiments import ramps  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.phi_scales import SCALES, of_packing  # noqa: E402
from jammap.start_state import FIELDS as START_FIELDS, of_run as start_of_run  # noqa: E402
from jammap.summaries import packing_file  # noqa: E402
from jammap.stats import agree, combine, paired_difference, robust_fit_error  # noqa: E402
from jammap.tables import atomic_write, load_json, md_rows, md_table, plus_minus  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
C = sm.params.cycle
prov, cost = provenance(sm)
ramp0, ramp2 = ramps(C)

_scales = {}


def scales_of(w):
    """The φ scales of a run's packing (jammap.phi_scales: its file, else its summary)."""
    key = (w["phi"], w["seed"])
    if key not in _scales:
        path = packing_file(sm.params.work, sm.params.fidelity, w["phi"], w["seed"])
        _scales[key] = of_packing(path, sm.params.work) or {}
    return _scales[key]


rows = []
for w, c, res_path, run_path in per_run(sm.input.cycle, sm.params.runs):
    start = start_of_run(run_path, sm.params.work) or {}  # σ_zz and contacts at t = 0
    sig_m, ramp, phi = float(w["sigma_m"]), float(w["ramp"]), float(w["phi"])
    roles = [f"sweep σ_m={sig_m:g}" for sw in C["sweeps"] if sw["sigma_max"] == sig_m and phi in sw["phi"] and ramp == ramp0]
    if sig_m == C["rate_check"]["sigma_max"] and phi in C["rate_check"]["phi"]:
        roles.append("rate_check")
    rows.append({
        "phi": phi, "sigma_m": sig_m, "ramp_time": ramp, "rate": c["protocol"]["rate"], "seed": int(w["seed"]),
        "roles": ",".join(roles), "phi_achieved": c["parameters"]["phi_achieved"],
        "residual_strain": c["residual_strain"], "residual_strain_spread": c["residual_strain_spread"],
        "settled": bool(c["settled"]), "peak_strain": c["peak_strain"], "max_strain": c["max_strain"],
        "secant_modulus": c["secant_modulus"] if c["secant_modulus"] is not None else float("nan"),
        "loop_area": c["loop_area"], "cost_run_s": cost[run_path],
        **{name: scales_of(w).get(name, float("nan")) for name in SCALES[1:]},
        **{name: start.get(name, float("nan")) for name in START_FIELDS},
        "cycle_file": os.path.relpath(res_path, os.path.dirname(sm.output.runs_csv)),
    })
runs = pd.DataFrame(rows).sort_values(["sigma_m", "ramp_time", "phi", "seed"]).reset_index(drop=True)


summary = []
for (s, r, phi), g in runs.groupby(["sigma_m", "ramp_time", "phi"]):
    m, u = combine(g.residual_strain, g.residual_strain_spread)
    summary.append({"case": "point", "sigma_m": s, "ramp_time": r, "phi": phi, "seeds": len(g),
                    "settled": int(g.settled.sum()), "residual_strain": m, "residual_strain_err": u,
                    "peak_strain": g.peak_strain.mean(), "secant_modulus": g.secant_modulus.mean()})
for p in sm.input.fits:
    w = params_of(p)
    f = load_json(p)
    law = os.path.splitext(os.path.basename(p))[0]  # residual_strain (in eps_r) or residual_strain_log
    row = {"case": "fit", "sigma_m": float(w["sigma_m"]), "ramp_time": float(w["ramp"]), "law": law,
           "fit_ok": bool(f.get("ok"))}
    if f.get("ok"):
        chi2 = f.get("chi2_per_dof", float("nan"))
        boot = f.get("bootstrap") or {}
        for k in ("a", "phi_j3", "b"):
            row[k], row[f"{k}_err"] = f["parameters"][k]["value"], f["parameters"][k]["error"]
            # The linearised error assumes the model fits (chi2/dof ~ 1) and the errors are
            # right; the robust one is the larger of it scaled by sqrt(chi2/dof) when that is
            # above 1 and half the bootstrap's 16-84 % range (seeds resampled within each phi).
            q = boot.get(k) or {}
            row[f"{k}_boot_p16"], row[f"{k}_boot_p84"] = q.get("p16", float("nan")), q.get("p84", float("nan"))
            row[f"{k}_err_robust"] = robust_fit_error(row[f"{k}_err"], chi2, row[f"{k}_boot_p16"], row[f"{k}_boot_p84"])
        row["boot_replicas"], row["boot_failed"] = boot.get("replicas", 0), boot.get("failed", 0)
        row["chi2_per_dof"] = chi2
        row["note"] = f"jamana fit --law {law} ({f.get('points_used', '?')} points)"
    else:
        row["note"] = f"fit failed: {f.get('failure')}"
    summary.append(row)
# phi_j3 as a bracket (the stress cycles' own rule; jamana phase's lines are a posterior): a run "slips" when
# epsilon_r > SLIP (10x the error floor, >10x the largest strain seen in the runs that
# stayed elastic); phi_j3 lies in (the largest phi with a slipping run, the next phi].
SLIP = 10 * C.get("strain_error", 1e-5)
for (s, r), g in runs.groupby(["sigma_m", "ramp_time"]):
    phis = sorted(g.phi.unique())
    slipping = sorted(g[g.residual_strain > SLIP].phi.unique())
    row = {"case": "bracket", "sigma_m": s, "ramp_time": r, "slip_threshold": SLIP}
    if slipping and slipping[-1] < phis[-1]:
        lo = slipping[-1]
        hi = phis[phis.index(lo) + 1]
        row.update(phi_j3=(lo + hi) / 2, phi_j3_err=(hi - lo) / 2, bracket_lo=lo, bracket_hi=hi,
                   note=f"phi_j3 in ({lo:g}, {hi:g}]: largest phi with a run of epsilon_r > {SLIP:g}, and the next phi")
    else:
        row["note"] = "no bracket: " + ("no run slips" if not slipping else "runs slip at the largest phi")
    summary.append(row)
rc = C["rate_check"]
for phi in rc["phi"]:
    a = runs[(runs.sigma_m == rc["sigma_max"]) & (runs.phi == phi) & (runs.ramp_time == ramp0)]
    b = runs[(runs.sigma_m == rc["sigma_max"]) & (runs.phi == phi) & (runs.ramp_time == ramp2)]
    if not len(a) or not len(b):
        continue
    ma, ua = combine(a.residual_strain, a.residual_strain_spread)
    mb, ub = combine(b.residual_strain, b.residual_strain_spread)
    ok = agree(ma, ua, mb, ub)
    # Paired: the two ramps start from the same packing per seed, so the per-seed difference
    # has the rate's effect without the seed-to-seed scatter of either mean.
    n_paired, d, ud = paired_difference(a, b, "residual_strain", "residual_strain_spread")
    paired_ok = agree(d, ud, 0.0, 0.0) if n_paired else None
    summary.append({"case": "rate_check", "sigma_m": rc["sigma_max"], "ramp_time": ramp0, "ramp_time2": ramp2,
                    "phi": phi, "seeds": len(a), "residual_strain": ma, "residual_strain_err": ua,
                    "residual_strain2": mb, "residual_strain2_err": ub, "agrees": ok,
                    "paired_seeds": n_paired, "paired_difference": d, "paired_difference_err": ud,
                    "paired_agrees": paired_ok,
                    "note": f"ramp {ramp0:g} vs {ramp2:g} tau: epsilon_r {'agrees' if ok else 'DIFFERS'} (2 sigma, unpaired)"
                            + ("" if paired_ok is None else
                               f"; paired over {n_paired} seeds {'agrees' if paired_ok else 'DIFFERS'} (2 sigma)")})
summ = pd.DataFrame(summary)

write_csv(sm.output.runs_csv, runs, prov, "stress cycles, one row per run (jamana cycle); residual_strain = "
          "mean strain over the last 10 tau, after the cycle")
write_csv(sm.output.summary_csv, summ, prov, "stress cycles summary: epsilon_r per point (mean over seeds), "
          "the residual-strain fit per sweep, the rate check")

md = md_header("Stress cycles: one row per run (paper Figs. 7–9)", prov)
md += (f"σ: 0 → σ_m in {ramp0:g} τ, back to 0 in {ramp0:g} τ, then {C['t_after']:g} τ at σ = 0 (the rate check "
       f"doubles the ramp time: half the rate). ε_r = mean strain over the last 10 τ.\n\n")
md += ("phi_bulk: the packing's φ of grain centres ≥ 2 D from both plate surfaces (jammap.phi_scales; the "
       "other scales are in the CSV). start_normal_stress, start_contacts: σ_zz and the mean contact number of the "
       "run's first frame, the packing as prepared before any stress (jammap.start_state): ~0 for a packing below "
       "the preparation's jamming point (a few contacts at most).\n\n")
md += md_table(runs, ["phi", "phi_bulk", "sigma_m", "ramp_time", "seed", "start_normal_stress", "start_contacts",
                      "residual_strain", "residual_strain_spread", "settled", "peak_strain", "secant_modulus",
                      "cost_run_s"])
atomic_write(sm.output.runs_md, md)

def pm(v, e):
    return plus_minus(v, e, ".3g")


md = md_header("Stress cycles: summary", prov)
md += "## Residual strain per point (mean over seeds)\n\n| σ_m | ramp (τ) | φ | seeds | settled | ε_r | peak strain |\n"
md += "|---|---|---|---|---|---|---|\n"
for _, r in summ[summ.case == "point"].iterrows():
    md += (f"| {r.sigma_m:g} | {r.ramp_time:g} | {r.phi:g} | {int(r.seeds)} | {int(r.settled)}/{int(r.seeds)} | "
           f"{pm(r.residual_strain, r.residual_strain_err)} | {r.peak_strain:.3g} |\n")
md += ("\n## Fit ε_r = a (φ_j3 − φ)^b (jamana fit --law residual_strain)\n\n"
       "± the linearised error; robust: the larger of it × √(χ²/dof) (when above 1) and half the bootstrap's "
       "16–84 % range (seeds resampled within each φ; refits that failed are left out and counted).\n\n"
       "Laws: `residual_strain` fits ε_r itself, every point (the zeros above φ_j3 too); `residual_strain_log` fits "
       "ln ε_r against ln(φ_j3 − φ), the points more than 2 errors above zero only (docs/analysis.md).\n\n"
       "| σ_m | ramp (τ) | law | a | φ_j3 | φ_j3 robust ± | b | b robust ± | b bootstrap 16–84 % | χ²/dof | bootstrap failed | note |\n")
md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
for _, r in summ[summ.case == "fit"].iterrows():
    if r.fit_ok:
        md += (f"| {r.sigma_m:g} | {r.ramp_time:g} | {r.law} | {pm(r.a, r.a_err)} | {r.phi_j3:.4f} ± {r.phi_j3_err:.4f} | "
               f"{r.phi_j3_err_robust:.2g} | {r.b:.3g} ± {r.b_err:.2g} | {r.b_err_robust:.2g} | "
               f"{r.b_boot_p16:.3g}–{r.b_boot_p84:.3g} | {r.chi2_per_dof:.3g} | "
               f"{int(r.boot_failed)}/{int(r.boot_replicas)} | {r.note} |\n")
    else:
        md += f"| {r.sigma_m:g} | {r.ramp_time:g} | {r.law} | – | – | – | – | – | – | – | – | {r.note} |\n"
md += "\n## φ_j3 as a bracket (where the fit cannot be made)\n\n" + md_rows(
    ["σ_m", "ramp (τ)", "φ_j3", "note"],
    [[f"{r.sigma_m:g}", f"{r.ramp_time:g}", pm(r.phi_j3, r.phi_j3_err), str(r.note)]
     for _, r in summ[summ.case == "bracket"].iterrows()])
md += "\n## Rate check: the ramp rate halved\n\n" + md_rows(
    ["σ_m", "φ", "ramp (τ)", "ε_r", "ramp ×2 (τ)", "ε_r", "agrees (2σ, unpaired)", "paired difference (seeds)",
     "agrees (2σ, paired)"],
    [[f"{r.sigma_m:g}", f"{r.phi:g}", f"{r.ramp_time:g}", pm(r.residual_strain, r.residual_strain_err),
      f"{r.ramp_time2:g}", pm(r.residual_strain2, r.residual_strain2_err), str(r.agrees),
      f"{pm(r.paired_difference, r.paired_difference_err)} ({r.paired_seeds:.0f})", str(r.paired_agrees)]
     for _, r in summ[summ.case == "rate_check"].iterrows()])
md += ("\nUncertainty of a mean over seeds: sqrt(SEM² + mean(spread)²/n), spread = std of the strain over the settle "
       "window. Agreement: |a − b| ≤ 2·sqrt(u_a² + u_b²). Paired difference: ε_r(ramp ×2) − ε_r(ramp) per seed (the "
       "same packing), its mean over seeds and that mean's uncertainty as above.\n")
atomic_write(sm.output.summary_md, md)
