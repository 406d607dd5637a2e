"""Tables of the rotating perturbation (paper Figs. 4-6; docs/physics.md §6.2), from `jamana
response --smooth T` of every rotate run and its multi-run threshold block:

tables/response_runs.{csv,md}: one row per run (closed/open, gaps, max|xi|, G, ellipse,
  phase lag) and whether the plate had stopped under sigma alone before delta_sigma came in
  (creep over the last 5 tau of the settle: the per-run files of rule rotate_settle).
tables/response_summary.{csv,md}: G(phi) and max|xi| over seeds for the paths case;
  the delta_sigma_c bracket per seed (at the period, and at the short test's); the open-path
  case; the control; the rate check (period x2).

Uncertainties. One run's G: modulus_spread (jamana: the std over theta of
delta_sigma l_z/|dr(theta)|), an upper bound on the error of the theta average. One run's
max|xi|: rms_xi (a maximum over theta of a curve fluctuates at about its rms). A value over
seeds, and whether two values agree: jammap.stats (combine, agree)."""
import math
import os
import sys

import numpy as np
import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.experiment_tables import md_header, per_run, provenance, write_csv  # noqa: E402
from jammap.experiments import periods, rotate_cases, short_period  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.stats import agree, combine, paired_difference  # noqa: E402
from jammap.tables import atomic_write, load_json, md_rows, md_table, plus_minus  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
R = sm.params.response
prov, cost = provenance(sm)
period0, period2 = periods(R)
short = float(short_period(R)) if short_period(R) else None
CASES = rotate_cases(R)


def roles(phi, ds, period):
    """The cases a run serves, in rotate_cases' order (the one list of them); a control only
    when it is no other case's run (a run that is also another case's is judged as that)."""
    out = [role for role, p, d, per in CASES if (float(p), float(d), float(per)) == (phi, ds, period)]
    out = list(dict.fromkeys(out))
    return ",".join(r for r in out if r != "control" or out == ["control"])


rows = []
for (w, r, res_path, run_path), settle_path in zip(per_run(sm.input.response, sm.params.runs), sm.input.settle):
    phi, ds, period = float(w["phi"]), float(w["dsigma"]), float(w["period"])
    st = load_json(settle_path)  # rule rotate_settle: the run's settle, from its plate series
    creep, slip, noise, settle_end = st["creep_5tau"], st["slip"], st["noise"], st["settle_end"]
    ell = r["ellipse"]
    rows.append({
        "phi": phi, "sigma": float(w["sigma"]), "delta_sigma": ds, "period": period, "seed": int(w["seed"]),
        "roles": roles(phi, ds, period),
        "phi_achieved": r["parameters"].get("phi_achieved", float("nan")),
        "closed": bool(r["closed"]), "max_gap": r["max_gap"],
        # the largest per-turn gap in D, and the gap the closed test allows (jamana's tolerance)
        "max_gap_D": r["max_gap"] * r["mean_displacement"],
        "gap_allowed_D": r.get("options", {}).get("gap_tolerance", 0.1) * r["mean_displacement"], "max_abs_xi": r["max_abs_xi"], "rms_xi": r["rms_xi"],
        "mean_displacement": r["mean_displacement"], "G": r["modulus"],
        "G_spread": r["modulus_spread"] if r["modulus_spread"] is not None else float("nan"),
        "axis_ratio": ell["axis_ratio"], "phase_lag": r["phase_lag"], "residual_rms": r["residual_rms"],
        "drift_per_turn": float(np.linalg.norm(r["drift_per_turn"])) if r.get("drift_per_turn") is not None else float("nan"),
        "settle_end": settle_end, "settle_slip": slip, "settle_creep_5tau": creep,
        "creep_over_dr": creep / r["mean_displacement"] if r["mean_displacement"] > 0 else float("nan"),
        "noise_over_dr": noise / r["mean_displacement"] if r["mean_displacement"] > 0 else float("nan"),
        "smooth": float(R["smooth"]) * period / period0,
        # the fraction of the filter's half-width with rows beyond the ends of the turns
        # (< 1: the end points, and so the gap, are estimated from one side)
        "smooth_support": min(r.get("smooth_support", [float("nan")] * 2)),
        "cost_run_s": cost[run_path], "response_file": os.path.relpath(res_path, os.path.dirname(sm.output.runs_csv)),
    })
runs = pd.DataFrame(rows).sort_values(["period", "delta_sigma", "phi", "seed"]).reset_index(drop=True)
# The control (response.control): the same state turned with a delta_sigma far below any
# response, so its largest per-turn gap in D is how far the plate moves under sigma alone in a
# turn. control_over_allowed: that over the gap this run's closed test allows; >= 1 means the
# motion under sigma alone would open this run's path without any delta_sigma.
# control_gap_D: the control's own max_gap_D, beside each run of its state.
runs["control_gap_D"] = runs["control_over_allowed"] = float("nan")
for _, c in runs[runs.roles == "control"].iterrows():
    same = (runs.phi == c.phi) & (runs.seed == c.seed) & (runs.period == c.period) & (runs.roles != "control")
    runs.loc[same, "control_gap_D"] = c.max_gap_D
    runs.loc[same, "control_over_allowed"] = c.max_gap_D / runs.loc[same, "gap_allowed_D"]


summary = []
paths = runs[runs.roles.str.contains("paths")]
for phi, g in paths.groupby("phi"):
    G, uG = combine(g.G, g.G_spread)
    X, uX = combine(g.max_abs_xi, g.rms_xi)
    summary.append({"case": "paths", "phi": phi, "delta_sigma": g.delta_sigma.iloc[0], "period": period0,
                    "seeds": len(g), "closed": int(g.closed.sum()), "G": G, "G_err": uG, "max_abs_xi": X,
                    "max_abs_xi_err": uX, "max_abs_xi_worst": g.max_abs_xi.max(), "max_gap_worst": g.max_gap.max(),
                    "creep_over_dr_worst": g.creep_over_dr.max(), "noise_over_dr_worst": g.noise_over_dr.max(),
                    "note": ""})
for tpath in sm.input.threshold:
    t = load_json(tpath)
    if "threshold" not in t:
        # one delta_sigma for the state: jamana response wrote a single run, whose verdict
        # bounds delta_sigma_c from one side
        ds = t["protocol"]["delta_sigma"]
        t = {"parameters": t["parameters"], "runs": [t],
             "threshold": {"largest_closed_delta_sigma": ds if t["closed"] else None,
                           "smallest_open_delta_sigma": None if t["closed"] else ds, "monotonic": True}}
    th = t["threshold"]
    lo, hi = th["largest_closed_delta_sigma"], th["smallest_open_delta_sigma"]
    sigma = t["parameters"]["sigma"]
    summary.append({"case": "threshold", "phi": float(params_of(tpath)["phi"]), "delta_sigma": float("nan"),
                    "period": float(params_of(tpath)["period"]),
                    "seeds": 1, "closed": sum(bool(x["closed"]) for x in t["runs"]),
                    "dsc_lower": lo if lo is not None else float("nan"), "dsc_upper": hi if hi is not None else float("nan"),
                    "dsc_lower_over_sigma": lo / sigma if lo is not None else float("nan"),
                    "dsc_upper_over_sigma": hi / sigma if hi is not None else float("nan"),
                    "monotonic": th["monotonic"], "seed": int(params_of(tpath)["seed"]),
                    "note": f"delta_sigma_c in ({lo}, {hi}] over {len(t['runs'])} delta_sigma"})
opened = runs[runs.roles.str.contains("open")]
for phi, g in opened.groupby("phi"):
    summary.append({"case": "open", "phi": phi, "delta_sigma": g.delta_sigma.iloc[0], "period": period0,
                    "seeds": len(g), "closed": int(g.closed.sum()), "max_gap_worst": g.max_gap.max(),
                    "max_abs_xi": g.max_abs_xi.mean(), "creep_over_dr_worst": g.creep_over_dr.max(),
                    "note": "open" if not g.closed.any() else ("closed" if g.closed.all() else "mixed")})
for (phi, period), g in runs[runs.roles == "control"].groupby(["phi", "period"]):
    others = runs[(runs.phi == phi) & (runs.roles != "control") & (runs.period == period)]
    summary.append({"case": "control", "phi": phi, "delta_sigma": g.delta_sigma.iloc[0], "period": period,
                    "seeds": len(g), "max_gap_D_worst": g.max_gap_D.max(), "max_gap_D_least": g.max_gap_D.min(),
                    "control_over_allowed_worst": others.control_over_allowed.max(),
                    "note": "motion under sigma alone per turn (D), worst and least seed; worst over the "
                            "state's other runs of it over the gap their closed test allows"})
rate = runs[runs.roles.str.contains("rate_check")]
for phi, g in rate.groupby("phi"):
    a, b = g[g.period == period0], g[g.period == period2]
    if not len(a) or not len(b):
        continue
    Ga, uGa = combine(a.G, a.G_spread)
    Gb, uGb = combine(b.G, b.G_spread)
    Xa, uXa = combine(a.max_abs_xi, a.rms_xi)
    Xb, uXb = combine(b.max_abs_xi, b.rms_xi)
    okG = agree(Ga, uGa, Gb, uGb)
    okX = agree(Xa, uXa, Xb, uXb)
    # Paired: both periods continue the same settled state per seed, so the per-seed
    # difference has the rate's effect without the seed-to-seed scatter; its error is the
    # scatter of the differences over the seeds (G_spread and rms_xi are spreads over θ,
    # the same in both runs of a state, not errors of the difference).
    n_paired, dG, udG = paired_difference(a, b, "G", min_seeds=2)
    _, dX, udX = paired_difference(a, b, "max_abs_xi", min_seeds=2)
    summary.append({"case": "rate_check", "phi": phi, "delta_sigma": g.delta_sigma.iloc[0], "period": period0,
                    "period2": period2, "seeds": len(a), "closed": int(a.closed.sum()), "closed2": int(b.closed.sum()),
                    "G": Ga, "G_err": uGa, "G2": Gb, "G2_err": uGb, "max_abs_xi": Xa, "max_abs_xi_err": uXa,
                    "max_abs_xi2": Xb, "max_abs_xi2_err": uXb, "G_agrees": okG, "xi_agrees": okX,
                    "paired_seeds": n_paired, "G_paired_difference": dG, "G_paired_difference_err": udG,
                    "xi_paired_difference": dX, "xi_paired_difference_err": udX,
                    "note": f"period {period0:g} vs {period2:g}: G {'agrees' if okG else 'DIFFERS'}, "
                            f"max|xi| {'agrees' if okX else 'DIFFERS'} (2 sigma)"})
summ = pd.DataFrame(summary)

write_csv(sm.output.runs_csv, runs, prov, "rotating perturbation, one row per run (jamana response --smooth "
          f"{R['smooth']}); G = delta_sigma l_z/<|dr|>; closed iff every per-turn gap < 0.1 <|dr|>")
write_csv(sm.output.summary_csv, summ, prov, "rotating perturbation summary: paths (G(phi), max|xi|), threshold "
          "(delta_sigma_c bracket per seed and period), open, control (per period), rate_check; errors: see docs/workflow.md")

f3 = lambda v: "–" if isinstance(v, float) and math.isnan(v) else f"{v:.3g}"  # noqa: E731
md = md_header("Rotating perturbation: one row per run (paper Figs. 4–6)", prov)
md += (f"σ = {R['sigma']:g}; t_settle {R['t_settle']:g} τ under σ alone, δσ ramped in over {R['t_ramp']:g} τ, θ turns "
       f"from t_hold = {R['t_hold']:g} τ; `jamana response --smooth {R['smooth']:g}`. Under σ alone, over the last 40 τ "
       "of t_settle, the plate position low-passed like `--smooth`: creep/δr = its drift over the last 5 τ over "
       "⟨|δr|⟩ (≪ 1: the state had stopped before δσ came in); noise/δr = its peak-to-peak about the straight line "
       "through the window, over ⟨|δr|⟩: what the filtered path carries that is not the response (≳ 0.1: the gap test and ξ are not "
       "resolved at this δσ). `--smooth` scales with the period (same θ filter at every period). smooth_support: the "
       "fraction of the filter's half-width with rows at constant stress beyond the ends of the turns (1 = the end "
       "points, which the gap compares, are filtered like the rest).\n\n")
md += md_table(runs, ["phi", "delta_sigma", "period", "seed", "roles", "closed", "max_gap", "max_abs_xi", "G", "G_spread",
                      "axis_ratio", "phase_lag", "creep_over_dr", "noise_over_dr", "smooth_support",
                      "control_over_allowed", "cost_run_s"])
atomic_write(sm.output.runs_md, md)

md = md_header("Rotating perturbation: summary", prov)
fmt_pm = plus_minus
md += f"## G(φ) and anisotropy, σ = {R['sigma']:g}, δσ = {R['paths']['delta_sigma']:g}, period {period0:g} τ\n\n"
md += ("| φ | seeds | closed | G | max\\|ξ\\| (mean) | max\\|ξ\\| (worst seed) | worst gap | worst creep/δr | "
       "worst noise/δr |\n|---|---|---|---|---|---|---|---|---|\n")
for _, r in summ[summ.case == "paths"].iterrows():
    md += (f"| {r.phi:g} | {int(r.seeds)} | {int(r.closed)}/{int(r.seeds)} | {fmt_pm(r.G, r.G_err)} | {fmt_pm(r.max_abs_xi, r.max_abs_xi_err)} | "
           f"{r.max_abs_xi_worst:.3f} | {r.max_gap_worst:.3f} | {r.creep_over_dr_worst:.3g} | {r.noise_over_dr_worst:.3g} |\n")
md += (f"\n## δσ_c (δσ ∈ {R['threshold']['delta_sigma']}, and the paths' {R['paths']['delta_sigma']:g} where φ is "
       "shared; creep: worst creep/δr of the state's runs)\n\n")
if short:
    md += (f"At φ = {', '.join(f'{float(p):g}' for p in R['short_period']['phi'])} the same states are tested once more with "
           f"turns of {short:g} τ (response.short_period), continuing the same settled states: a test that fits between "
           "two slips.\n\n")
md += ("| φ | period | seed | closed runs | largest closed δσ | smallest open δσ | δσ_c/σ in | monotonic |\n"
       "|---|---|---|---|---|---|---|---|\n")
for _, r in summ[summ.case == "threshold"].iterrows():
    md += (f"| {r.phi:g} | {r.period:g} | {int(r.seed)} | {int(r.closed)} | {f3(r.dsc_lower)} | {f3(r.dsc_upper)} | ({f3(r.dsc_lower_over_sigma)}, "
           f"{f3(r.dsc_upper_over_sigma)}] | {r.monotonic} |\n")
md += f"\n## Open paths (paper Fig. 6: φ = 0.606 open), δσ = {R['open']['delta_sigma']:g}\n\n"
md += md_rows(["φ", "seeds", "closed", "worst gap", "verdict"],
              [[f"{r.phi:g}", f"{int(r.seeds)}", f"{int(r.closed)}/{int(r.seeds)}", f"{r.max_gap_worst:.3g}", str(r.note)]
               for _, r in summ[summ.case == "open"].iterrows()])
if len(summ) and (summ.case == "control").any():
    md += ("\n## Control: the state under σ alone over a test (δσ far below any response)\n\n"
           "The largest per-turn gap of the control run in D (how far the plate moves in a turn with no δσ to answer), "
           "and, over the state's other runs, its largest ratio to the gap their closed test allows (0.1 ⟨|δr|⟩): "
           "≥ 1 means the motion under σ alone opens such a path by itself.\n\n")
    md += md_rows(["φ", "period", "δσ", "seeds", "per-turn gap, worst seed (D)", "least seed (D)", "worst control/allowed"],
                  [[f"{r.phi:g}", f"{r.period:g}", f"{r.delta_sigma:g}", f"{int(r.seeds)}", f"{r.max_gap_D_worst:.3g}", f"{r.max_gap_D_least:.3g}",
                    f3(r.control_over_allowed_worst)] for _, r in summ[summ.case == "control"].iterrows()])
md += "\n## Rate check: the same runs with the period doubled\n\n" + md_rows(
    ["φ", "δσ", "period", "G", "max\\|ξ\\|", "period ×2", "G", "max\\|ξ\\|", "G agrees", "max\\|ξ\\| agrees",
     "paired ΔG (seeds)", "paired Δmax\\|ξ\\|"],
    [[f"{r.phi:g}", f"{r.delta_sigma:g}", f"{r.period:g}", fmt_pm(r.G, r.G_err), fmt_pm(r.max_abs_xi, r.max_abs_xi_err),
      f"{r.period2:g}", fmt_pm(r.G2, r.G2_err), fmt_pm(r.max_abs_xi2, r.max_abs_xi2_err), str(r.G_agrees), str(r.xi_agrees),
      f"{fmt_pm(r.G_paired_difference, r.G_paired_difference_err)} ({r.paired_seeds:.0f})",
      fmt_pm(r.xi_paired_difference, r.xi_paired_difference_err)]
     for _, r in summ[summ.case == "rate_check"].iterrows()])
md += ("\nUncertainties: one run's G ± modulus_spread (std over θ), max|ξ| ± rms_xi; over seeds the mean with "
       "sqrt(SEM² + mean error²/n). Agreement: |a − b| ≤ 2·sqrt(u_a² + u_b²). Paired: the mean over seeds of "
       "(period ×2 − period) ± its SEM (both continue one settled state per seed).\n")
atomic_write(sm.output.summary_md, md)
