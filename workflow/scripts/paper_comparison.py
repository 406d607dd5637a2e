"""results/paper-comparison.md: each claim of the paper (docs/physics.md §6) beside our number,
the fidelity and CPU time that produced it, and whether it agrees. Every number is read
from a table this workflow wrote (the path is given in each row); nothing is typed in.
The Hessian rows come from tables/hessian.csv (jamana hessian).

Two ways to run it:
  * rule `paper_comparison` (one config, one fidelity: the page of that config);
  * side by side (issue 20, item 5): draft as the cheap preview, paper as the verdict,
        /usr/bin/python3 workflow/scripts/paper_comparison.py --config config/experiments.yaml \
            --config config/experiments-paper.yaml -o results/paper-comparison.md [--discussion FILE]
    each config's tables are read from its `results`/tables; rows are matched by claim
    (the claim with its φ taken out, and its order among the rows of that claim, since the
    configs list their φ in the paper's order), and each config's φ are given on the
    scales of scale_of: measured on its own packings where its tables have them, else its
    `experiments.phi_scale` (results/plates/phi_scales.md)."""
import argparse
import math
import os
import re
import sys
from types import SimpleNamespace


sys.path.insert(0, os.path.dirname(__file__))
from jammap.tables import atomic_write, missing as nan, read_table  # noqa: E402
from jammap.phi_scales import fit_line_full, line_error  # noqa: E402
from jammap.verdicts import resolved, unchanged, unchanged_by, worst  # noqa: E402

B_NEEDED = 0.35  # Fig. 8: 2 errors on b that tell b = 1.2 (paper) from 1.9 (draft): |1.9 - 1.2| / 2

TABLES = ("force", "force_network"), ("response_runs", "response_runs"), ("response", "response_summary"), \
    ("cycle_runs", "cycle_runs"), ("cycle", "cycle_summary"), ("hessian", "hessian")


def sinc2(x):
    return (math.sin(x) / x) ** 2 if x else 1.0


def paper_phi_of(pairs):
    """φ -> the paper's φ it stands for, from experiments.paper_phi ([[scene φ, paper φ], …]: a
    config whose φ are the paper's converted); a φ not listed is the paper's own."""
    known = {round(float(scene), 6): float(paper) for scene, paper in (pairs or [])}
    return lambda phi: known.get(round(float(phi), 6), float(phi))


def preparation_check(c, pj, pe, slip, named=lambda p: f"{p:g}"):
    """(text, verdict) of the check that a sweep's φ_j3 is where its packings jam as prepared
    (docs/workflow.md, "Fig. 8's φ_j3 is where the packings jam as prepared"): no run whose
    packing starts jammed slips, and φ_j3 (± 2 errors pe) meets the range from the largest φ at
    which every packing starts unjammed to the smallest above it at which every one starts
    jammed. c: the sweep's rows of tables/cycle_runs.csv; slip: the ε_r above which a run
    slips (the φ_j3 bracket's threshold); named: how a φ is written. Jammed at the start: a
    contact network, mean contact number ≥ 1 at t = 0 (unjammed packings have ~0, jammed
    ones ≥ 4). None where the table has no start state (tables made before it was recorded)."""
    if "start_contacts" not in c.columns or c.start_contacts.isna().all():
        return None
    unknown = int(c.start_contacts.isna().sum())
    c = c[c.start_contacts.notna()]
    jammed, slipped = c.start_contacts >= 1, c.residual_strain > slip
    per_phi = c.assign(jammed=jammed).groupby("phi").jammed
    all_free = [p for p, j in per_phi if not j.any()]
    lo = max(all_free) if all_free else float("nan")
    hi = min([p for p, j in per_phi if j.all() and (nan(lo) or p > lo)], default=float("nan"))
    texts = []
    for seed, g in c.sort_values("phi").groupby("seed"):
        j, s_ = g.start_contacts >= 1, g.residual_strain > slip
        first = named(g.phi[j].min()) if j.any() else "none"
        last = named(g.phi[s_].max()) if s_.any() else "none"
        texts.append(f"seed {int(seed)}: first starts jammed at {first}, last slips at {last}")
    bad = [f"φ = {named(r.phi)} seed {int(r.seed)}" for _, r in c[jammed & slipped].iterrows()]
    quiet = int((~jammed & ~slipped).sum())
    text = (f"every packing starts unjammed up to {'–' if nan(lo) else named(lo)} and jammed from "
            f"{'–' if nan(hi) else named(hi)}; φ_j3 = {pj:.4f} ± {pe:.4f}; of the {int(jammed.sum())} runs that "
            f"start jammed {len(bad)} slip; of the {int((~jammed).sum())} that start unjammed {quiet} do not slip"
            + (f"; {unknown} runs without a start state left out" if unknown else "") + "; " + "; ".join(texts))
    if nan(pj) or nan(pe):
        return text, "not measured (no φ_j3)"
    if bad:
        return text, f"disagrees ({', '.join(bad[:4])}{' …' if len(bad) > 4 else ''} start jammed and slip)"
    if nan(lo) or nan(hi):
        return text, "not measured (the sweep does not reach both sides of the preparation's jamming point)"
    return text, "agrees" if pj + 2 * pe >= lo and pj - 2 * pe <= hi else "disagrees (φ_j3 outside the preparation's jamming range)"


CREEP_MAX = 0.01  # creep/δr above which the state had not stopped under σ before δσ (~0.1 ⟨|δr|⟩ per turn)
SLIP_LIKE = 3.0  # (the Fig. 4a row's text says 3x) an open path no wider than this many times the control's motion is that motion
FRAGILE_BELOW = 1e-3  # §3: "never ... fragile ... when δσ_c/σ < 10⁻³"


def why_open(r):
    """'closed', or why a rotate run's path is open, from its row of tables/response_runs.csv:
    creeping = the state had not stopped under σ before δσ (creep/δr > CREEP_MAX); slipping =
    the control of its state (response.control) moved more under σ alone in a turn than this
    run's closed test allows, and this run's widest gap is no more than SLIP_LIKE times the
    control's: σ alone would open the path as wide; ringing = the filtered plate motion under
    σ alone is > 0.1 ⟨|δr|⟩ (the gap test is not resolved); open = none of these: the path
    opened in answer to δσ (a gap far wider than σ alone makes counts, whatever the control)."""
    if r.closed:
        return "closed"
    if r.creep_over_dr > CREEP_MAX:
        return "creeping"
    if (getattr(r, "control_over_allowed", float("nan")) >= 1
            and getattr(r, "max_gap_D", float("inf")) <= SLIP_LIKE * getattr(r, "control_gap_D", float("nan"))):
        return "slipping"
    if r.noise_over_dr > 0.1:
        return "ringing"
    return "open"


def open_verdict(closed, kinds):
    """Fig. 6's verdict (an open path, the paper's restored flow) from the runs' closed count
    and why_open classes: an open path counts only where it opened in answer to δσ."""
    if closed:
        return "disagrees"
    if all(k == "creeping" for k in kinds):
        return "agrees only trivially: the state had not stopped under σ"
    if all(k in ("creeping", "slipping") for k in kinds):
        return "agrees only trivially: the state moves as much under σ alone (control)"
    if "open" not in kinds:
        return "not resolved: no path opened in answer to δσ (" + ", ".join(sorted(set(kinds))) + ")"
    return "agrees"


def threshold_verdict(runs, sigma):
    """(per-seed text, verdict) of §3's "no fragility for δσ/σ < 10⁻³" on one threshold
    state's runs (rows of tables/response_runs.csv: every δσ of the state, the control left
    out). Per seed, only an "open" path (why_open: opened in answer to δσ) counts against the
    claim, and only below FRAGILE_BELOW; a closed path counts for it. disagrees: some seed has
    such an open path; agrees: every seed has a closed path and none such (said "from closed
    paths at δσ/σ ≥ X only" where no seed has one below FRAGILE_BELOW: the claim then rests on
    a path closing at larger δσ closing at smaller ones too); not measured: no seed has a
    closed path (the reasons: the classes of its paths)."""
    if not len(runs):
        return "no runs", "not measured (no runs)"
    texts, refuted, confirmed, kinds, lowest = [], 0, 0, set(), []
    for seed, g in runs.sort_values("delta_sigma").groupby("seed"):
        why = [(r.delta_sigma / sigma, why_open(r)) for _, r in g.iterrows()]
        bad = [x for x, k in why if k == "open" and x < FRAGILE_BELOW]
        good = [x for x, k in why if k == "closed"]
        refuted += bool(bad)
        confirmed += bool(good) and not bad
        lowest += good[:1]
        kinds |= {k for _, k in why if k != "closed"}
        texts.append(f"seed {int(seed)}: " + ", ".join(f"{x:.3g} {k}" for x, k in why))
    text = "δσ/σ per seed: " + "; ".join(texts)
    seeds = runs.seed.nunique()
    if refuted:
        return text, f"disagrees ({refuted} of {seeds} seeds open in answer to δσ/σ < 10⁻³)"
    if seeds and confirmed == seeds:
        low = min(lowest)
        return text, ("agrees" if low < FRAGILE_BELOW else
                      f"agrees, from closed paths at δσ/σ ≥ {low:.3g} only (none below 10⁻³ resolved)")
    if confirmed:
        return text, f"partly ({confirmed} of {seeds} seeds closed at some δσ)"
    tried_below = (runs.delta_sigma / sigma < FRAGILE_BELOW).any()
    reasons = {"creeping": "the state was still creeping under σ", "slipping": "the state slips under σ alone (control)",
               "ringing": "ringing under σ alone",
               "open": "open in answer to δσ only at δσ/σ ≥ 10⁻³" if tried_below else "open at every δσ, none below 10⁻³ tried"}
    return text, "not measured: " + "; ".join(reasons[k] for k in ("creeping", "slipping", "ringing", "open") if k in kinds)


def rate_check_verdicts(r):
    """((verdict, why) of G, (verdict, why) of max|ξ|, text) of the rotate rate check from its
    row of tables/response_summary.csv: the paired differences over seeds where the table has
    them (both periods continue one settled state per seed), else the two means."""
    if not nan(r.get("G_paired_difference", float("nan"))):
        what = f"the paired difference over {r.paired_seeds:.0f} seeds"
        return (unchanged_by(r.G_paired_difference, r.G_paired_difference_err, max(abs(r.G), abs(r.G2)), what),
                unchanged_by(r.xi_paired_difference, r.xi_paired_difference_err,
                             max(abs(r.max_abs_xi), abs(r.max_abs_xi2)), what),
                f"; paired differences G {r.G_paired_difference:.2g} ± {r.G_paired_difference_err:.2g}, "
                f"max|ξ| {r.xi_paired_difference:.2g} ± {r.xi_paired_difference_err:.2g}")
    return (unchanged(r.G, r.G_err, r.G2, r.G2_err),
            unchanged(r.max_abs_xi, r.max_abs_xi_err, r.max_abs_xi2, r.max_abs_xi2_err), "")


def _state(phi, seed, dsigma):
    return round(float(phi), 9), int(seed), float(dsigma)


def jammed_states(rruns, period):
    """{(φ, seed, δσ): path closed?} of the rotate runs at the config's period whose final
    state `jamana hessian` reads (the paths' runs; the control and short test left out)."""
    paths = rruns[(rruns.period == period) & rruns.roles.str.split(",").apply(lambda r: "paths" in r)]
    return {_state(r.phi, r.seed, r.delta_sigma): bool(r.closed) for r in paths.itertuples()}


def is_jammed(jammed, phi, seed, dsigma):
    return jammed.get(_state(phi, seed, dsigma)) is True


def hessian_state(jammed, phi, seed, dsigma):
    """How a Hessian state is counted: '' when jammed (its path closed), else why not."""
    closed = jammed.get(_state(phi, seed, dsigma))
    return "" if closed is True else (" (path open: not judged)" if closed is False else " (no path run: not judged)")


def hessian_verdict(judged, n_states):
    """§3's "no unstable modes" over the Hessians of the jammed states (rows of
    tables/hessian.csv whose state's path closed)."""
    if not n_states:
        return "not measured (no jammed state: no path closed)"
    unstable = judged[judged.negative > 0].groupby(["phi", "seed"]).ngroups
    return "agrees" if not unstable else f"disagrees ({unstable} of {n_states} jammed states)"


def vanishing_check(points, named=lambda p: f"{p:g}"):
    """(text, verdict) of Fig. 7's "the residual strain becomes smaller as the density
    increases, and appears to critically vanish": points = one sweep's rows of
    tables/cycle_summary.csv (case point: phi, residual_strain, residual_strain_err, the
    mean over seeds and its error u). agrees: ε_r never rises by more than 2 combined
    errors from one φ to the next, is > 2u at the lowest φ and ≤ 2u at the highest;
    disagrees: it rises, or it is > 2u at every φ although it starts > 2u; not measured:
    fewer than 3 φ, or ε_r is not > 2u at the lowest φ (nothing to vanish)."""
    p = points.sort_values("phi")
    if len(p) < 3:
        return f"{len(p)} φ", "not measured (fewer than 3 φ)"
    e, u = list(p.residual_strain), list(p.residual_strain_err)
    rises = [f"{named(p.phi.iloc[k])} → {named(p.phi.iloc[k + 1])}" for k in range(len(p) - 1)
             if e[k + 1] - e[k] > 2 * math.hypot(u[k], u[k + 1])]
    zero = [abs(x) <= 2 * y for x, y in zip(e, u)]
    first_zero = next((named(p.phi.iloc[k]) for k, z in enumerate(zero) if z), "none")
    text = (f"ε_r from {e[0]:.2g} ± {u[0]:.1g} at φ = {named(p.phi.iloc[0])} to {e[-1]:.2g} ± {u[-1]:.1g} at "
            f"{named(p.phi.iloc[-1])}; first φ with ε_r ≤ 2u: {first_zero}; rises by more than 2 errors: "
            + (", ".join(rises) if rises else "none"))
    if zero[0]:
        return text, "not measured (ε_r ≤ 2u already at the lowest φ)"
    if rises:
        return text, "disagrees (ε_r rises with φ)"
    return text, "agrees" if zero[-1] else "disagrees (ε_r > 2u at every φ)"


def comparison_rows(inp, R, C, rel, scale=None, paper_phi=None):
    """[(claim, paper, ours, cost, source, verdict, why)] from the tables named in `inp`
    (attributes force, response_runs, response, cycle_runs, cycle, hessian: paths or None);
    `scale`: the φ scales of scale_of, for the φ_j3 verdict on the paper's scale;
    `paper_phi`: experiments.paper_phi. A claim names the paper's φ; where the config's φ
    differs (converted), "ours" starts with it."""
    force = read_table(inp.force)
    rruns = read_table(inp.response_runs)
    rsum = read_table(inp.response)
    cruns = read_table(inp.cycle_runs)
    csum = read_table(inp.cycle)
    ramp0 = float(C["t_ramp"])
    rows = []

    def row(claim, paper, ours, cost, source, verdict, why=""):
        rows.append((claim, paper, ours, cost, source, verdict, why))

    def cpu(df):
        return f"{df.cost_run_s.sum():.0f} s ({len(df)} runs)"

    to_paper = paper_phi_of(paper_phi)

    def robust(fit_row, k):  # a fit's robust error where the table has it (exp_cycle_tables), else linearised
        e = fit_row.get(f"{k}_err_robust", float("nan"))
        return fit_row[f"{k}_err"] if nan(e) else e

    def P(phi):  # the paper's φ of a config φ, as a claim names it
        return f"{to_paper(phi):g}"

    def scene(phi):  # "ours" names the config's φ where it is not the paper's
        return "" if abs(to_paper(phi) - float(phi)) < 1e-9 else f"at scene φ = {float(phi):g}: "

    def named(phi):  # a config φ inside "ours", with the paper's φ it stands for
        return f"{float(phi):g}" + ("" if abs(to_paper(phi) - float(phi)) < 1e-9 else f" (paper {to_paper(phi):g})")




    # 1. Force network
    for _, r in force.iterrows():
        ratio = r.anisotropy_strong / r.anisotropy_all if r.anisotropy_all > 0 else float("inf")
        row(f"Fig. 3: all contacts isotropic, strongest 10 % anisotropic along the principal stress (φ = {P(r.phi)}, σ = {r.sigma:g})",
            "qualitative (pictures)",
            f"{scene(r.phi)}fabric anisotropy all {r.anisotropy_all:.3f}, strong {r.anisotropy_strong:.3f} (×{ratio:.1f}); strong principal "
            f"direction ({r.principal_strong}), {r.angle_strong_to_compression_deg:.0f}° from the compressive axis (1, 0, −1)/√2; "
            f"strong network spans the plates: {r.strong_percolates}",
            f"{r.cost_run_s:.0f} s (1 run)", rel(inp.force),
            "agrees" if ratio >= 2 and r.angle_strong_to_compression_deg < 25 else "partly",
            "criterion: strong anisotropy ≥ 2× that of all contacts, and the strong principal direction within 25° of the compressive axis")

    # 2. |xi| < 4 %, judged per phi: "agrees" if every run of every phi is below, "partly"
    # if every run of some phi is.
    def per_phi(df, values):
        """'φ = a: x, y; φ = b: z' and the verdict over phi."""
        parts, good = [], []
        for phi, g in df.assign(v=values).groupby("phi"):
            parts.append(f"φ = {named(phi)}: " + ", ".join(f"{v:.3f}" for v in g.v))
            good.append(bool((g.v < 0.04).all()))
        verdict = "agrees" if all(good) else "partly" if any(good) else "disagrees"
        return "; ".join(parts), verdict


    paths = rruns[rruns.roles.str.contains("paths")]
    closed_paths = paths[paths.closed & (paths.noise_over_dr <= 0.1)]
    if len(closed_paths):
        text, verdict = per_phi(closed_paths, closed_paths.max_abs_xi)
        row("Fig. 5: |ξ(θ)| < 4 % for small δσ", "< 0.04",
            f"max|ξ| of the {len(closed_paths)} closed, resolved (noise/δr ≤ 0.1) runs at δσ = {R['paths']['delta_sigma']:g}, "
            f"per seed: {text}", cpu(paths), rel(inp.response_runs), verdict,
            f"--smooth {R['smooth']:g} τ at period {R['period']:g} τ: the fitted ellipse is not filtered; the path's "
            f"harmonics k ≥ 2 in θ are kept to sinc²(kπ·{R['smooth']:g}/{R['period']:g}) (k = 2: "
            f"{sinc2(2 * math.pi * R['smooth'] / R['period']):.2f}). Verdict per φ: agrees if every run of every φ is below")
    else:
        row("Fig. 5: |ξ(θ)| < 4 % for small δσ", "< 0.04", "no closed path to measure ξ on", cpu(paths),
            rel(inp.response_runs), "not measured")

    # 2b. the same from the fitted ellipse (robust to ringing: the fit is over the whole turn),
    # for the states that had stopped under sigma: an ellipse of axis ratio q has
    # max|xi| = (1 - q)/(1 + q) about its mean radius, to first order.
    still = paths[paths.creep_over_dr <= 0.01]
    if len(still):
        text, verdict = per_phi(still, (1 - still.axis_ratio) / (1 + still.axis_ratio))
        row("Fig. 5: |ξ(θ)| < 4 %, from the fitted ellipse (jammed states only)", "< 0.04",
            f"(1 − q)/(1 + q) of the fitted ellipse over the {len(still)} runs that had stopped under σ, per seed: {text}",
            cpu(still), rel(inp.response_runs), verdict,
            "q = axis_ratio of jamana's least-squares ellipse (not filtered); first-order max|ξ| of an ellipse")

    # 3. closed paths at the listed phi; an open run classed by why_open
    parts, bad = [], []
    for phi, g in paths.groupby("phi", sort=False):
        kinds = [why_open(r) for _, r in g.iterrows()]
        parts.append(f"φ = {named(phi)}: " + ", ".join(kinds))
        if any(k != "closed" for k in kinds):
            bad.append(phi)
    parts = []
    for phi in sorted(paths.phi.unique(), reverse=True):
        g = paths[paths.phi == phi]
        parts.append(f"φ = {named(phi)}: " + ", ".join(why_open(r) for _, r in g.iterrows()))
    allclosed = not bad
    row("Fig. 4a: closed paths at σ = 10⁻², δσ = 10⁻⁴, φ ∈ {0.655, 0.630, 0.617, 0.613, 0.610}", "all closed",
        "per seed: " + "; ".join(parts), cpu(paths), rel(inp.response_runs),
        "agrees" if allclosed else ("partly" if len(bad) < paths.phi.nunique() else "disagrees"),
        "open runs classed: creeping = the state had not stopped under σ before δσ (low-passed drift over 5 τ > 0.01 ⟨|δr|⟩, i.e. > 0.1 ⟨|δr|⟩ per turn); "
        "slipping = the state's control (δσ far below any response) moved more in a turn under σ alone than the run's closed test allows, and the run's "
        "gap is no wider than 3× the control's; ringing = the "
        "filtered plate motion under σ alone exceeds 0.1 ⟨|δr|⟩ (not resolved); open = none of these (see the discussion)")

    # 4. open path at 0.606
    o = rsum[rsum.case == "open"].sort_values("phi", ascending=False)
    for _, r in o.iterrows():
        expect_open = abs(to_paper(r.phi) - 0.606) < 1e-9
        g = rruns[rruns.roles.str.contains("open") & (rruns.phi == r.phi)]
        kinds = [why_open(x) for _, x in g.iterrows()]
        if expect_open:
            verdict = open_verdict(int(r.closed), kinds)
        else:
            verdict = "(our extra point)"
        row(f"Fig. 6: open path (restored flow) at φ = {P(r.phi)}, δσ = 10⁻⁴" if expect_open else
            f"extra: where does the path open at this fidelity? φ = {P(r.phi)}",
            "open" if expect_open else "–", f"{scene(r.phi)}{int(r.closed)}/{int(r.seeds)} closed, worst gap {r.max_gap_worst:.3g} ⟨|δr|⟩; "
            f"per seed: {', '.join(kinds)}",
            cpu(rruns[rruns.roles.str.contains("open") & (rruns.phi == r.phi)]), rel(inp.response), verdict)

    # 5. delta_sigma_c / sigma >= 1e-3, per threshold state: jamana's bracket per seed, and the
    # verdict from the state's runs, each classed by why_open (threshold_verdict)
    period0 = float(R["period"])
    not_control = rruns.roles != "control"

    def at_period(period):
        # the states tested at another period than the config's (response.short_period): named in the row
        return "" if float(period) == period0 else f", turns of {float(period):g} τ (not {period0:g})"

    thresholds = rsum[rsum.case == "threshold"]
    for tphi, tperiod in sorted({(r.phi, float(r.period)) for _, r in thresholds.iterrows()}, key=lambda k: (k[0], -k[1])):
        t = thresholds[(thresholds.phi == tphi) & (thresholds.period == tperiod)]
        state = rruns[(rruns.phi == tphi) & (rruns.period == tperiod) & not_control]
        txt = "; ".join(f"seed {int(r.seed)}: δσ_c/σ ∈ ({'–' if nan(r.dsc_lower_over_sigma) else f'{r.dsc_lower_over_sigma:.3g}'}, "
                        f"{'–' if nan(r.dsc_upper_over_sigma) else f'{r.dsc_upper_over_sigma:.3g}'}]"
                        + ("" if r.monotonic else " (not monotonic)") for _, r in t.iterrows())
        classes, verdict = threshold_verdict(state, float(R["sigma"]))
        small = state[state.delta_sigma == state.delta_sigma.min()]
        txt += f"; {classes}; creep before δσ at the smallest δσ: up to {small.creep_over_dr.max():.3g} ⟨|δr|⟩"
        at_paper_phi = abs(to_paper(tphi) - 0.617) < 1e-9
        row(f"§3: no fragility for δσ/σ < 10⁻³ (δσ_c/σ ≥ 10⁻³), φ = {P(tphi)}{at_period(tperiod)}"
            + ("" if at_paper_phi else " (our extra state)"),
            "≥ 10⁻³ (at φ = 0.617)", scene(tphi) + txt, cpu(state), rel(inp.response), verdict,
            "δσ_c lies in (largest closed, smallest open] (jamana, every run of the state); the verdict counts a closed path "
            "for the claim and only a path opened in answer to δσ (class open) below δσ/σ = 10⁻³ against it")

    # 5b. the control: does the state hold still under sigma alone for a test's length?
    for _, c in rsum[rsum.case == "control"].iterrows():
        c_period = float(c.period) if "period" in c and not nan(c.period) else period0
        ctl = rruns[(rruns.roles == "control") & (rruns.phi == c.phi) & (rruns.period == c_period)]
        state = rruns[(rruns.phi == c.phi) & (rruns.period == c_period) & not_control & rruns.seed.isin(ctl.seed)]
        held, texts = 0, []
        for seed, g in state.groupby("seed"):  # the seeds that have a control
            worst_ratio = g.control_over_allowed.max()
            gap = ctl[ctl.seed == seed].max_gap_D.max()
            held += bool(worst_ratio < 1)
            texts.append(f"seed {int(seed)}: {gap:.3g} D per turn, {worst_ratio:.3g}× the gap the closed test allows "
                         f"(worst of δσ = {', '.join(f'{d:g}' for d in sorted(g.delta_sigma))})")
        n = state.seed.nunique()
        row(f"(our check) the state at φ = {P(c.phi)} holds still under σ alone through a test{at_period(c_period)} "
            f"(control, δσ = {c.delta_sigma:g})",
            "(our check)", scene(c.phi) + "; ".join(texts), cpu(ctl), rel(inp.response_runs),
            "agrees" if n and held == n else ("disagrees" if not held else f"partly ({held} of {n} seeds)"),
            "the control run's largest per-turn gap in D against 0.1 ⟨|δr|⟩ of each run of its state: below it in every run, "
            "motion under σ alone cannot open their paths")

    # 6. rate check (rotate)
    for _, r in rsum[rsum.case == "rate_check"].iterrows():
        (vg, wg), (vx, wx), extra = rate_check_verdicts(r)
        row(f"quasi-static: period ×{r.period2 / r.period:g} gives the same G and max|ξ| (φ = {P(r.phi)})", "(our check)",
            f"{scene(r.phi)}G {r.G:.4g} ± {r.G_err:.2g} vs {r.G2:.4g} ± {r.G2_err:.2g}; max|ξ| {r.max_abs_xi:.3f} ± {r.max_abs_xi_err:.3f} vs "
            f"{r.max_abs_xi2:.3f} ± {r.max_abs_xi2_err:.3f}; closed {int(r.closed)}/{int(r.seeds)} vs {int(r.closed2)}/{int(r.seeds)}"
            + extra,
            cpu(rruns[rruns.roles.str.contains("rate_check") & (rruns.phi == r.phi)]), rel(inp.response),
            worst(vg, vx), f"G: {vg}, {wg}; max|ξ|: {vx}, {wx}")

    # 7. G(phi)
    s = rsum[rsum.case == "paths"].sort_values("phi")
    row("§3: a well defined shear modulus G = δσ/ε", "no number given",
        "; ".join(f"φ = {named(r.phi)}: {r.G:.4g} ± {r.G_err:.2g}" for _, r in s.iterrows()),
        cpu(paths), rel(inp.response), "(no paper value)", "units m/(D τ²); draft stiffness k_n = 2·10⁴ (paper 2·10⁵)")

    def slip_threshold(c):
        """The ε_r above which the tables call a run slipping (the bracket rows' slip_threshold)."""
        b = csum[(csum.case == "bracket") & (abs(csum.sigma_m - c.sigma_m.iloc[0]) < 1e-12)]
        if "slip_threshold" in b.columns and len(b) and not nan(b.slip_threshold.iloc[0]):
            return float(b.slip_threshold.iloc[0])
        return 1e-4  # exp_cycle_tables' default: 10 x cycle.strain_error (1e-5)

    # 8. fits; phi_j3 from the bracket where the fit fails
    fits = csum[csum.case == "fit"]
    # Two fits per sweep where the table has a law column: in ε_r (the primary: φ_j3, Fig. 9)
    # and in log ε_r (the paper's straight line on log axes; its method is not stated).
    log_fits = fits[fits.law == "residual_strain_log"] if "law" in fits.columns else fits.iloc[0:0]
    if "law" in fits.columns:
        fits = fits[fits.law == "residual_strain"]

    def fit_text(f):
        if not bool(f.fit_ok):
            return f.note
        text = (f"b = {f.b:.3g} ± {robust(f, 'b'):.2g}, φ_j3 = {f.phi_j3:.4f} ± {robust(f, 'phi_j3'):.2g}, a = {f.a:.3g}, "
                f"χ²/dof {f.chi2_per_dof:.3g}")
        if "b_boot_p16" in f.index and not nan(f.b_boot_p16):
            text += (f"; robust errors (tables/cycle_summary.md); b's bootstrap 16–84 %: {f.b_boot_p16:.3g}–"
                     f"{f.b_boot_p84:.3g}, {int(f.boot_failed)}/{int(f.boot_replicas)} refits failed")
        return text

    def log_fit_of(sig_m):
        g = log_fits[(abs(log_fits.sigma_m - sig_m) < 1e-12) & (log_fits.ramp_time == ramp0)]
        return g.iloc[0] if len(g) else None
    brackets = csum[csum.case == "bracket"]


    def phi_j3_of(sig_m):
        """(value, error, how) at sigma_m and the base ramp: the fit if it worked, else the bracket."""
        f = fits[(abs(fits.sigma_m - sig_m) < 1e-12) & (fits.ramp_time == ramp0)]
        if len(f) and bool(f.fit_ok.iloc[0]):
            return f.phi_j3.iloc[0], robust(f.iloc[0], "phi_j3"), "fit"
        b = brackets[(abs(brackets.sigma_m - sig_m) < 1e-12) & (brackets.ramp_time == ramp0)]
        if len(b) and not nan(b.phi_j3.iloc[0]):
            return b.phi_j3.iloc[0], b.phi_j3_err.iloc[0], "bracket"
        return float("nan"), float("nan"), "none"


    for _, f in fits[fits.ramp_time == ramp0].iterrows():
        c = cruns[(cruns.sigma_m == f.sigma_m) & (cruns.ramp_time == ramp0)]
        pj, pe, how = phi_j3_of(f.sigma_m)
        ours = fit_text(f)
        if not bool(f.fit_ok) and how == "bracket":
            ours += f"; φ_j3 bracket ({pj - pe:g}, {pj + pe:g}]"
        lf = log_fit_of(f.sigma_m)
        if abs(f.sigma_m - 5e-3) < 1e-12:
            # B_NEEDED is the band workflow/scripts/seed_power.py sized the seeds for
            vb = resolved(f.b, robust(f, "b"), 1.2, 0.2, B_NEEDED) if bool(f.fit_ok) else "not measured (fit failed)"
            vp = "not measured" if how == "none" else resolved(pj, pe, 0.6495, 0.002, 0.005)
            why_b = f"agreement: within 2 errors or 0.2, when 2 errors ≤ {B_NEEDED:g} (else not resolved); farther: disagrees"
            row("Fig. 8: ε_r = a(φ_j3 − φ)^b with b ≈ 1.2 (σ_m = 5·10⁻³)", "b ≈ 1.2", ours, cpu(c), rel(inp.cycle), vb,
                why_b + "; fitted in ε_r, every point (jamana fit --law residual_strain)")
            if lf is not None:
                vl = resolved(lf.b, robust(lf, "b"), 1.2, 0.2, B_NEEDED) if bool(lf.fit_ok) else "not measured (fit failed)"
                row("Fig. 8: ε_r = a(φ_j3 − φ)^b with b ≈ 1.2, fitted in log ε_r (σ_m = 5·10⁻³)", "b ≈ 1.2", fit_text(lf),
                    cpu(c), rel(inp.cycle), vl,
                    why_b + "; fitted as the straight line ln ε_r = ln a + b ln(φ_j3 − φ) through the points more than "
                    "2 errors above zero (--law residual_strain_log): the paper does not say which way it fitted")
            ours_pj = f"φ_j3 = {pj:.4f} ± {pe:.4f} ({'jamana fit' if how == 'fit' else 'bracket: midpoint ± half gap'})"
            why_pj = "agreement: within 2 errors or 0.002, when 2 errors ≤ 0.005 (else not resolved); farther: disagrees"
            # On the paper's scale: each scale of scale_of (the config's own packings, else its
            # experiments.phi_scale), the conversion's error at φ_j3 (line_error) added in
            # quadrature; the verdict is the scene's only where no scale is given.
            if how != "none" and scale:
                verdicts = []
                for name in [k for k in ("bulk", "outer_centres") if k in scale]:
                    a_, b_ = scale[name][0], scale[name][1]
                    v_, e_ = a_ + b_ * pj, math.hypot(b_ * pe, line_error(scale[name], pj))
                    ours_pj += f"; {name.replace('_', ' ')} scale {v_:.4f} ± {e_:.4f}"
                    verdicts.append(f"{name.replace('_', ' ')}: {resolved(v_, e_, 0.6495, 0.002, 0.005)}")
                vp = "; ".join(verdicts)
                why_pj += "; per φ scale (the page's φ table says where its conversion comes from), with the conversion's error at φ_j3 in the error"
            row("Fig. 8: φ_j3 ≈ 0.6495 at σ_m = 5·10⁻³", "0.6495", ours_pj, cpu(c), rel(inp.cycle), vp, why_pj)
            start_check = preparation_check(c, pj, pe, slip_threshold(c), named)
            if start_check is not None:
                row("(our check) Fig. 8's φ_j3 is where the packings jam as prepared (σ_m = 5·10⁻³)", "(our check)",
                    start_check[0], cpu(c), rel(inp.cycle_runs), start_check[1],
                    "jammed at the start = mean contact number ≥ 1 at t = 0, the packing as prepared "
                    f"(tables/cycle_runs.csv start_contacts); slipped = ε_r > {slip_threshold(c):g} (the φ_j3 "
                    "bracket's); agrees if no run that starts jammed slips and φ_j3 ± 2 errors meets the range "
                    "between the last φ where every packing starts unjammed and the first where every one starts jammed")
        else:
            if lf is not None:
                ours += "; fitted in log ε_r: " + fit_text(lf)
            row(f"residual-strain fit at σ_m = {f.sigma_m:g}", "–", ours, cpu(c), rel(inp.cycle), "(no paper value)")

    # 8b. Fig. 7: at the small sigma_m the residual strain falls with phi and vanishes
    for sig_m in sorted(sw["sigma_max"] for sw in C["sweeps"] if sw["sigma_max"] < 5e-3):
        pts = csum[(csum.case == "point") & (abs(csum.sigma_m - sig_m) < 1e-12) & (csum.ramp_time == ramp0)]
        text, verdict = vanishing_check(pts, named)
        row(f"Fig. 7: at small σ_m ε_r falls as φ rises and vanishes (σ_m = {sig_m:g})", "vanishes", text,
            cpu(cruns[(abs(cruns.sigma_m - sig_m) < 1e-12) & (cruns.ramp_time == ramp0)]), rel(inp.cycle), verdict,
            "ε_r and u per φ as in tables/cycle_summary.md (mean over seeds); agrees if it never rises by more than 2 "
            "combined errors from one φ to the next, is > 2u at the lowest φ and ≤ 2u at the highest")

    def start_stress(sig_m, phi):
        """(min, max) over seeds of the normal stress the runs at (sigma_m, phi) start from
        (it spans decades near the preparation's jamming point), or NaNs."""
        if "start_normal_stress" not in cruns.columns:
            return float("nan"), float("nan")
        g = cruns[(abs(cruns.sigma_m - sig_m) < 1e-12) & (cruns.ramp_time == ramp0) & (abs(cruns.phi - phi) < 1e-12)]
        g = g.start_normal_stress.dropna()
        return (float(g.min()), float(g.max())) if len(g) else (float("nan"), float("nan"))

    # 9. larger sigma_m: eps_r > 0 above phi_j3 (of sigma_m = 5e-3)
    pj3, pe3, how3 = phi_j3_of(5e-3)
    for big in sorted(sw["sigma_max"] for sw in C["sweeps"] if sw["sigma_max"] > 5e-3):
        if how3 == "none":
            row(f"Fig. 9: at larger σ_m, ε_r > 0 also above φ_j3 (σ_m = {big:g})", "ε_r > 0", "φ_j3 at σ_m = 5·10⁻³ not found",
                cpu(cruns[cruns.sigma_m == big]), rel(inp.cycle), "not measured")
            continue
        above = pj3 + pe3  # above the whole bracket / one error
        pts = csum[(csum.case == "point") & (abs(csum.sigma_m - big) < 1e-12) & (csum.ramp_time == ramp0) & (csum.phi >= above)]
        small = csum[(csum.case == "point") & (abs(csum.sigma_m - 5e-3) < 1e-12) & (csum.ramp_time == ramp0)].set_index("phi")
        texts, crossover = [], 0
        for _, r in pts.iterrows():
            plastic = r.residual_strain > 2 * r.residual_strain_err
            elastic_small = r.phi in small.index and \
                abs(small.loc[r.phi, "residual_strain"]) <= 2 * small.loc[r.phi, "residual_strain_err"]
            crossover += bool(plastic and elastic_small)
            p_lo, p_hi = start_stress(big, r.phi)
            texts.append(f"φ = {named(r.phi)}: {r.residual_strain:.2g} ± {r.residual_strain_err:.1g} "
                         f"(ε_r/peak {r.residual_strain / r.peak_strain:.2f}; at σ_m = 5·10⁻³ "
                         f"{'elastic' if elastic_small else 'already > 0'}"
                         + ("" if nan(p_lo) else f"; starts at σ_zz/σ_m = {p_lo / big:.2g}–{p_hi / big:.2g}") + ")")
        row(f"Fig. 9: at larger σ_m, ε_r > 0 also above φ_j3 (σ_m = {big:g}, φ ≥ {above:.4f})", "ε_r > 0",
            f"{crossover}/{len(pts)} φ elastic at σ_m = 5·10⁻³ with ε_r > 2u here: " + "; ".join(texts),
            cpu(cruns[cruns.sigma_m == big]), rel(inp.cycle),
            ("agrees" if crossover else "disagrees") if len(pts) else "not measured (no φ above φ_j3)",
            "a crossover needs a φ where ε_r is zero (≤ 2u) at σ_m = 5·10⁻³ and > 2u at this σ_m; u as in tables/cycle_summary.md")

    # 10. rate check (cycle)
    for _, r in csum[csum.case == "rate_check"].iterrows():
        ours = (f"{r.residual_strain:.3g} ± {r.residual_strain_err:.2g} (ramp {r.ramp_time:g} τ) vs {r.residual_strain2:.3g} ± "
                f"{r.residual_strain2_err:.2g} (ramp {r.ramp_time2:g} τ)")
        # the same packings at both rates (tables older than the paired columns: unpaired)
        if ("paired_difference" in csum.columns and not nan(r.paired_difference) and not nan(r.paired_difference_err)
                and r.paired_seeds >= 2):
            v, why = unchanged_by(r.paired_difference, r.paired_difference_err,
                                  max(abs(r.residual_strain), abs(r.residual_strain2)),
                                  f"the paired difference over {r.paired_seeds:.0f} seeds")
            ours += f"; paired difference {r.paired_difference:.2g} ± {r.paired_difference_err:.2g}"
        else:
            v, why = unchanged(r.residual_strain, r.residual_strain_err, r.residual_strain2, r.residual_strain2_err)
        row(f"§4: halving the ramp rate does not change ε_r (σ_m = {r.sigma_m:g}, φ = {P(r.phi)})", "unchanged",
            scene(r.phi) + ours, cpu(cruns[(cruns.sigma_m == r.sigma_m) & (cruns.phi == r.phi)]), rel(inp.cycle), v, why)

    # 11. Hessian (jamana hessian on the final states of the rotate runs)
    if inp.hessian:
        hess = read_table(inp.hessian)
        jammed = jammed_states(rruns, period0)
        for n, g in hess.groupby("rattler_min_contacts"):
            states = g.groupby(["phi", "seed"])
            judged = g[[is_jammed(jammed, r.phi, r.seed, r.dsigma) for r in g.itertuples()]]
            text = "; ".join(f"φ = {named(phi)} seed {seed}{hessian_state(jammed, phi, seed, s_.dsigma.iloc[0])}: "
                             + ", ".join(f"{r.coulomb} {int(r.negative)} negative / {int(r.zero)} zero / "
                                         f"{int(r.positive)} positive" for r in s_.itertuples())
                             for (phi, seed), s_ in states)
            rule_text = f"rattlers = grains with < {n} contacts"
            n_judged = judged.groupby(["phi", "seed"]).ngroups
            row(f"§3: the Hessian of the jammed states has no unstable modes ({rule_text})",
                "no unstable modes", text, f"{len(states)} states ({n_judged} jammed)", rel(inp.hessian),
                hessian_verdict(judged, n_judged),
                "judged on the jammed states only: those whose path at the paths' δσ closed (a state that was still "
                "moving, path open, is listed but not judged: it need not sit at an energy minimum); "
                + ("negative = unstable. With the frictional default (< 2 contacts) a grain held by exactly two "
                   "contacts can roll on both without straining a spring, and the prestress term −(f_n/r)|PΔu|² makes "
                   "that mode negative (docs/analysis.md, hessian); counting such grains as rattlers (< 3) is the "
                   "other reading of the paper's 'rattlers removed'" if n < 3 else
                   "rattlers removed iteratively as in jamana contacts, with the stricter rule"))
    else:
        row("§3: the Hessian of the jammed states has no unstable modes", "no unstable modes",
            "not run (the config has no experiments.hessian section)", "–", "–", "not measured", "")

    total = rruns.cost_run_s.sum() + cruns.cost_run_s.sum() + force.cost_run_s.sum()
    return rows, total


def row_keys(rows):
    """A key per row that matches the same claim at another fidelity: the claim with its φ
    values taken out, and the row's order among the rows of that claim."""
    seen, keys = {}, []
    for r in rows:
        base = re.sub(r"φ [=≥] [0-9.]+", "φ", r[0])
        base = base.replace(" (our extra state)", "")
        keys.append((base, seen.get(base, 0)))
        seen[base] = seen.get(base, 0) + 1
    return keys


MIN_SCALE_PACKINGS = 5  # fewer packings with their scales: the config's experiments.phi_scale


def measured_scale(cycle_runs):
    """experiments.phi_scale's form ({bulk: [a, b, sd, n, mean φ, Sxx], outer_centres: [...],
    source}) fitted to the packings of a config's own cycle runs (tables/cycle_runs.csv, one
    packing per (φ, seed), its scales from jammap.phi_scales), or None where fewer than
    MIN_SCALE_PACKINGS at 3 or more φ have them (tables made before the scales were
    recorded). n, mean φ and Sxx give the line's own error at a φ (line_error)."""
    runs = read_table(cycle_runs) if cycle_runs else None
    if runs is None or "phi_bulk" not in runs.columns:
        return None
    packings = runs.drop_duplicates(["phi", "seed"])
    out, counted = {}, None
    for name in ("bulk", "outer_centres"):
        have = packings[packings[f"phi_{name}"].notna()]
        if len(have) < MIN_SCALE_PACKINGS or have.phi.nunique() < 3:
            return None
        out[name] = list(fit_line_full([float(x) for x in have.phi], [float(y) for y in have[f"phi_{name}"]]))
        if counted is None or len(have) < len(counted):
            counted = have
    out["source"] = (f"measured on the {len(counted)} packings of this config's cycle runs, "
                     f"φ {counted.phi.min():g}–{counted.phi.max():g} (tables/cycle_runs.csv)")
    return out


def scale_of(cfg, tables):
    """The φ scales a config's page uses: measured on its own packings where its tables have
    them, else its experiments.phi_scale (measured on other packings: its source says which)."""
    return measured_scale(tables.get("cycle_runs")) or cfg.get("experiments", {}).get("phi_scale")


def phi_scale_lines(cfg, tables):
    """The config's φ on each scale of scale_of (scene φ = the grid's axis)."""
    scale = scale_of(cfg, tables)
    phis = set()
    for name in ("response_runs", "cycle_runs"):
        phis.update(float(p) for p in read_table(tables[name]).phi.unique())
    phis.update(float(p) for p in read_table(tables["force"]).phi.unique())
    phis = sorted(phis)
    if not scale:
        return [f"φ of config `{cfg['name']}`: the scene's φ only (no experiments.phi_scale): "
                + ", ".join(f"{p:g}" for p in phis)]
    names = [k for k in ("bulk", "outer_centres") if k in scale]
    out = [f"φ of config `{cfg['name']}` on the φ scales ({scale.get('source', '')}): "
           + "; ".join(f"{n} = {scale[n][0]:+.4f} + {scale[n][1]:.3f} φ"
                       + (f" (sd {scale[n][2]:.4f})" if len(scale[n]) > 2 else "") for n in names), "",
           "| scene φ | " + " | ".join(n.replace("_", " ") for n in names) + " |",
           "|---|" + "---|" * len(names)]
    for p in phis:
        out.append(f"| {p:g} | " + " | ".join(f"{scale[n][0] + scale[n][1] * p:.4f}" for n in names) + " |")
    return out


def versions_of(tables):
    """The distinct `versions:` header lines of the tables a page is read from (the builds and
    the repository that made them), so the page names what made its numbers."""
    seen = []
    for path in tables:
        if not path:
            continue
        with open(path) as f:
            for line in f:
                if not line.startswith("#"):
                    break
                if line.startswith("# versions:") and line[2:].strip() not in seen:
                    seen.append(line[2:].strip())
    return seen


def versions_block(tables):
    lines = versions_of(tables)
    return ("Versions of the tables read (their own header lines):\n\n" + "".join(f"- {v}\n" for v in lines) + "\n"
            if lines else "")


def header(cfg, fid, total):
    md = (f"config `{cfg['name']}`: fidelity **{fid}**")
    if cfg.get("experiments", {}).get("note"):
        md += f" ({cfg['experiments']['note']})"
    return md + f"; jamsim CPU time of its runs: {total:.0f} s"


VERDICT_NOTE = ("\nVerdicts: *agrees* / *disagrees* by the criterion in the last column; *partly* when some cases agree; "
                "*not resolved* where the uncertainty is too large for the check to have failed (the number is given); "
                "*(no paper value)* where the paper gives no number. Draft fidelity has k_n ten times softer than the paper and "
                "a box of 8×8×8 D instead of 16×16×8 D (docs/scene.md), so φ lines and moduli are not expected to match "
                "to the paper's precision.\n")


def single_page(inp, R, C, fid, cfg, out_path, discussion=None):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    rel = lambda p: os.path.relpath(os.path.abspath(p), out_dir)  # noqa: E731
    rows, total = comparison_rows(inp, R, C, rel, scale_of(cfg, vars(inp)), cfg.get("experiments", {}).get("paper_phi"))
    md = "# The paper's claims beside our numbers\n\n"
    md += (f"Generated by `workflow/scripts/paper_comparison.py` (rule `paper_comparison`) from the tables of config "
           f"`{cfg['name']}`: fidelity **{fid}**")
    if cfg.get("experiments", {}).get("note"):
        md += f" ({cfg['experiments']['note']})"
    md += (f". jamsim CPU time of the runs behind this page: {total:.0f} s (single-threaded runs; packings not included; "
           f"the tables state the totals with packings). Every number below is read from the file named in its row.\n\n")
    md += versions_block(vars(inp).values())
    if scale_of(cfg, vars(inp)):
        md += "\n".join(phi_scale_lines(cfg, vars(inp))) + "\n\n"
    md += "| claim (paper) | paper | ours | cost (jamsim CPU) | from | verdict | criterion / note |\n|---|---|---|---|---|---|---|\n"
    for r in rows:
        md += "| " + " | ".join(str(x).replace("|", "\\|") for x in r) + " |\n"
    md += VERDICT_NOTE
    if discussion:
        with open(discussion) as f:
            md += "\n" + f.read()
    atomic_write(out_path, md)


def tables_of(cfg, repo):
    """The paths of a config's tables (its `results`/tables; hessian only if present)."""
    results = cfg["results"] if os.path.isabs(cfg["results"]) else os.path.join(repo, cfg["results"])
    t = {key: os.path.join(results, "tables", f"{name}.csv") for key, name in TABLES}
    if not os.path.exists(t["hessian"]):
        t["hessian"] = None
    for key, path in t.items():
        if path is not None and not os.path.exists(path):
            raise SystemExit(f"paper_comparison: {path}: no such table (run the config's experiments target first)")
    return t


def side_by_side(configs, out_path, discussion=None, repo=None):
    """One page, one column group per config (draft first: the preview; paper: the verdict)."""
    import yaml

    repo = repo or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    out_dir = os.path.dirname(os.path.abspath(out_path))
    rel = lambda p: os.path.relpath(os.path.abspath(p), out_dir)  # noqa: E731
    pages = []
    for path in configs:
        with open(path) as f:
            cfg = yaml.safe_load(f)
        if "experiments" not in cfg:
            raise SystemExit(f"paper_comparison: {path}: no experiments section")
        t = tables_of(cfg, repo)
        rows, total = comparison_rows(SimpleNamespace(**t), cfg["experiments"]["response"], cfg["experiments"]["cycle"], rel,
                                      scale_of(cfg, t), cfg["experiments"].get("paper_phi"))
        pages.append((cfg, t, dict(zip(row_keys(rows), rows)), total))
    keys = []
    for _, _, by_key, _ in pages:
        keys += [k for k in by_key if k not in keys]
    md = "# The paper's claims beside our numbers, at each fidelity\n\n"
    md += ("Generated by `workflow/scripts/paper_comparison.py --config …` from the tables of "
           + "; ".join(header(c, c["fidelity"], tot) for c, _, _, tot in pages)
           + ". Rows are matched by claim and by the order of their φ in each config (the paper's order); "
           "each fidelity's φ are its scene's, listed on both scales below. Every number is read from the file named.\n\n")
    md += versions_block([p for _, t, _, _ in pages for p in t.values()])
    for cfg, t, _, _ in pages:
        md += "\n".join(phi_scale_lines(cfg, t)) + "\n\n"
    cols = ["claim (paper)", "paper"]
    for cfg, _, _, _ in pages:
        f = f"{cfg['name']} ({cfg['fidelity']})"
        cols += [f"{f}: ours", f"{f}: cost (jamsim CPU)", f"{f}: verdict"]
    cols += ["criterion / note", "from"]
    md += "| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n"
    for k in keys:
        present = [p[2].get(k) for p in pages]
        first = next(r for r in reversed(present) if r)  # the claim as the last (paper) config states it
        cells = [first[0], first[1]]
        for r in present:
            cells += [r[2], r[3], r[5]] if r else ["–", "–", "not in this config"]
        cells += [first[6], ", ".join(sorted({r[4] for r in present if r}))]
        md += "| " + " | ".join(str(x).replace("|", "\\|") for x in cells) + " |\n"
    md += VERDICT_NOTE
    if discussion:
        with open(discussion) as f:
            md += "\n" + f.read()
    atomic_write(out_path, md)


def main(argv):
    ap = argparse.ArgumentParser(description="the paper comparison, fidelities side by side")
    ap.add_argument("--config", action="append", required=True, help="an experiments config (draft first, then paper)")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--discussion")
    ap.add_argument("--repo", help="where a config's relative `results` starts (default: this repository)")
    a = ap.parse_args(argv)
    side_by_side(a.config, a.output, a.discussion, a.repo)
    return 0


if "snakemake" in globals():
    from jammap.rule import start  # noqa: E402

    sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
    inputs = {key: sm.input.get(key) for key, _ in TABLES}
    single_page(SimpleNamespace(**inputs), sm.params.response, sm.params.cycle, sm.params.fidelity, sm.params.config,
                sm.output[0], sm.input.get("discussion"))
elif __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
