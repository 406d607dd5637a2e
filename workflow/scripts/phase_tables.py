"""tables/phase_lines.{csv,md} (phi_j1, phi_j2, phi_j3 per sigma, mu, with errors) and
tables/phase_points.{csv,md} (regime probabilities and Kaplan-Meier t_jam per point).

The lines are jamana phase's (P(group | phi) = 1/2: the posterior mean and standard
deviation of a logistic, docs/analysis.md), with the estimator jamana names. The fitted lines of jamana fit are
added: phi_j1 where <t_jam> diverges (the paper's definition) and phi_j3 where the
residual strain vanishes."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap import provenance  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.regimes import REGIMES  # noqa: E402
from jammap.tables import atomic_write, csv_text, load_json, md_header, missing, read_table  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
phase = load_json(sm.input.phase)
header = provenance.lines(load_json(sm.input.provenance))
runs = read_table(sm.input.runs)
fits = {}
for p in sm.input.fits:
    parts = params_of(p)
    fits[(float(parts["sigma"]), float(parts["mu"]), os.path.basename(p)[:-5])] = load_json(p)

def _which_runs(fit, s, m):
    """Name the runs a refused censored fit could not take (a jammed run with t_jam = 0:
    arrested from the start)."""
    if "> 0" not in str(fit.get("failure", "")):
        return ""
    bad = runs[(runs.sigma == s) & (runs.mu == m) & runs.jammed & (runs.t_jam <= 0)]
    if bad.empty:
        return ""
    where = ", ".join(f"phi {r.phi:g} seed {r.seed}" for r in bad.itertuples())
    return f" -- {len(bad)} jammed runs with t_jam = 0 (arrested from the start): {where}"


# A least-squares fit whose chi2/dof is far above 1 does not describe its points within
# their errors: its parameters and their (unrescaled) errors are not a result, whatever
# the solver says. 10 is far beyond the spread of chi2/dof for the few points of a sweep
# (its 99.9 % quantile is 10.8 at one degree of freedom and 4.1 at five).
MAX_CHI2_PER_DOF = 10


def _describes_its_data(f):
    chi2 = f.get("chi2_per_dof")
    return chi2 is None or missing(chi2) or chi2 <= MAX_CHI2_PER_DOF


rows = []
for line in phase["lines"]:
    s, m = line["sigma"], line["mu"]
    row = {"sigma": s, "mu": m, "runs": int(((runs.sigma == s) & (runs.mu == m)).sum())}
    for key in ("j1", "j2", "j3"):
        L = line[f"phi_{key}"]
        value, err, est = L.get("phi"), L.get("error"), L.get("estimator")
        if not L.get("found"):
            est = f"not found ({L.get('note')})"
        row[f"phi_{key}"], row[f"err_{key}"], row[f"estimator_{key}"] = value, err, est
    for law, key, name in (("jam_time", "phi_j1", "phi_j1_tjam"), ("residual_strain", "phi_j3", "phi_j3_strain")):
        f = fits.get((s, m, law), {"ok": False, "failure": "not run"})
        if law == "jam_time" and "jam_time_law" in line:
            # jamana phase's censored law over every run (censored runs as censored, never
            # dropped or set to t_max): the paper's phi_j1, where <t_jam> diverges
            f, law = dict(line["jam_time_law"], chi2_per_dof=float("nan")), "jam_time_censored (jamana phase)"
        ok = f.get("ok")
        if ok and not _describes_its_data(f):
            f = dict(f, ok=False, failure=f"the law does not describe these data: chi2/dof = "
                     f"{f['chi2_per_dof']:.3g} > {MAX_CHI2_PER_DOF} (the points' errors, not rescaled)")
            ok = False
        p = f.get("parameters", {}).get(key, {}) if ok else {}
        row[name] = p.get("value") if ok else None
        row[f"err_{name[4:]}"] = p.get("error") if ok else None
        row[f"note_{name[4:]}"] = ((f"jamana fit --law {law}, chi2/dof {f.get('chi2_per_dof', float('nan')):.3g}"
                                    if "censored" not in law else f"{law}: {f.get('events')} jammed and "
                                    f"{f.get('censored')} censored runs, errors from the observed information")
                                   if ok else f"fit failed ({law}): {f.get('failure')}{_which_runs(f, s, m)}")
    rows.append(row)
lines = pd.DataFrame(rows).sort_values(["mu", "sigma"])

prow = []
for p in phase["points"]:
    r = {"sigma": p["sigma"], "mu": p["mu"], "phi": p["phi"], "runs": p["runs"], "undecided": p["undecided"]}
    for reg in REGIMES:
        q = p["regimes"][reg]
        r[f"P({reg})"], r[f"lo({reg})"], r[f"hi({reg})"] = q["probability"], *q["interval"]
    km = p["t_jam_kaplan_meier"]
    r.update({"t_jam_median": km["median"], "t_jam_restricted_mean": km["restricted_mean"],
              "t_jam_mean_is_lower_bound": km["mean_is_lower_bound"], "censored": km["censored"]})
    prow.append(r)
points = pd.DataFrame(prow).sort_values(["mu", "sigma", "phi"])


def fmt(v, e=None):
    if missing(v):
        return "–"
    return f"{v:.4f}" if missing(e) else f"{v:.4f} ± {e:.4f}"


md = md_header("Phase lines: P(regime group | phi) = 1/2", header)
md += "| σ | μ | runs | φ_j1 | φ_j2 | φ_j3 | φ_j1 from ⟨t_jam⟩ divergence | φ_j3 from residual strain |\n"
md += "|---|---|---|---|---|---|---|---|\n"
for _, r in lines.iterrows():
    md += (f"| {r.sigma:g} | {r.mu:g} | {r.runs} | {fmt(r.phi_j1, r.err_j1)} | {fmt(r.phi_j2, r.err_j2)} | "
           f"{fmt(r.phi_j3, r.err_j3)} | {fmt(r.phi_j1_tjam, r.err_j1_tjam)} | {fmt(r.phi_j3_strain, r.err_j3_strain)} |\n")
md += "\nφ_j1: {Flow & Jam, Slip & Jam, Jam} vs Flow (depends on the run length: Flow runs are censored); "
md += "φ_j2: {Slip & Jam, Jam} vs the rest; φ_j3: Jam vs the rest. Errors are one standard error "
md += "(the logistic posterior's standard deviation; the fits' from their information). Estimators:\n\n"
for _, r in lines.iterrows():
    md += (f"- σ = {r.sigma:g}, μ = {r.mu:g}: j1 {r.estimator_j1}; j2 {r.estimator_j2}; j3 {r.estimator_j3}; "
           f"t_jam fit: {r.note_j1_tjam}; strain fit: {r.note_j3_strain}\n")

pmd = md_header("Regime probabilities per point (Wilson intervals) and Kaplan-Meier t_jam", header)
pmd += "| σ | μ | φ | runs | undecided | " + " | ".join(f"P({g})" for g in REGIMES) + " | median t_jam | restricted mean t_jam |\n"
pmd += "|" + "---|" * (7 + len(REGIMES)) + "\n"
for _, r in points.iterrows():
    lb = " (lower bound)" if r.t_jam_mean_is_lower_bound else ""
    pmd += (f"| {r.sigma:g} | {r.mu:g} | {r.phi:g} | {r.runs} | {r.undecided} | "
            + " | ".join(f"{r[f'P({g})']:.2f}" for g in REGIMES)
            + f" | {fmt(r.t_jam_median)} | {r.t_jam_restricted_mean:.3g}{lb} |\n")

atomic_write(sm.output.lines_csv, csv_text(lines, header, "phase lines per (sigma, mu); err_* = one standard error"))
atomic_write(sm.output.lines_md, md)
atomic_write(sm.output.points_csv, csv_text(points, header, "regime probabilities per (sigma, mu, phi)"))
atomic_write(sm.output.points_md, pmd)
