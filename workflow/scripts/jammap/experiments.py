"""The paper's experiments (workflow/rules/experiments.smk; docs/workflow.md, "The paper's
experiments"): which rotate and cycle runs a config asks for, and their scenes. Every
experiment is one jamsim run from a packing of the grid's `prepare` rule."""
from snakemake.exceptions import WorkflowError

from .grid import NAMES, axis_values, seeds
from .paths import canon, levels
from .scenes import run_scene

# The grid's other axes (beyond phi, sigma, mu, seed) are not varied by the experiments:
# each takes the grid's one value, and is a path level before the seed, as in the grid.
FIXED = tuple(n for n in NAMES if n not in ("phi", "sigma", "mu", "seed"))
ROTATE = ("phi", "sigma", "dsigma", "period", "mu") + FIXED + ("seed",)
CYCLE = ("phi", "sigma_m", "ramp", "mu") + FIXED + ("seed",)
THRESHOLD = ("phi", "sigma", "period", "mu") + FIXED + ("seed",)
ROTATE_LEVELS = levels(ROTATE)
CYCLE_LEVELS = levels(CYCLE)
THRESHOLD_LEVELS = levels(THRESHOLD)


def fixed_values(grid):
    """{axis: its one value} of the grid's axes the experiments do not vary."""
    values = axis_values(grid)
    for name in FIXED:
        if len(values[name]) != 1:
            raise WorkflowError(f"invalid config: grid.{name}: the experiments take one value, got {values[name]}")
    return {name: values[name][0] for name in FIXED}


def _unique(cases, seed_list, names, make_key, fixed):
    """Every run of the cases over the seeds, as a dict of canonical strings, each once
    (a run that several cases share is run once), in a fixed order."""
    out, seen = [], set()
    for case in cases:
        for seed in seed_list:
            key = make_key(case, seed)
            if key not in seen:
                seen.add(key)
                out.append(dict(zip(names, key), **fixed))
    return out


def period_factor(resp):
    return resp["rate_check"].get("period_factor", 2)


def periods(resp):
    """The turn's period, and the rate check's: the period x period_factor (default 2)."""
    period = float(resp["period"])
    return period, period * period_factor(resp)


def ramps(cyc):
    """The ramp time, and the rate check's: the ramp time x factor (default 2), the rate divided."""
    ramp = float(cyc["t_ramp"])
    return ramp, ramp * cyc["rate_check"].get("factor", 2)


def short_period(resp):
    """The period of response.short_period (optional; None without it), canonical: the states
    at its phi tested once more with turns of this period (docs/workflow.md, "The short test")."""
    sp = resp.get("short_period")
    return canon(sp["period"]) if sp else None


def short_cases(resp):
    """(phi, delta_sigma) of the short test: at each of its phi (a threshold state's:
    check_short_period), the delta_sigma the state has at the period (the threshold series and
    the paths'), in that order, each once."""
    sp = resp.get("short_period")
    out = []
    for phi in (sp["phi"] if sp else []):
        here = list(resp["threshold"]["delta_sigma"])
        if float(phi) in map(float, resp["paths"]["phi"]):
            here.append(resp["paths"]["delta_sigma"])
        out += [(phi, ds) for ds in dict.fromkeys(float(d) for d in here)]
    return out


def rotate_cases(resp):
    """(role, phi, delta_sigma, period) of every rotate case of the response section, the
    controls' last (a run several cases share is run once: rotate_runs)."""
    period0, period2 = (canon(p) for p in periods(resp))
    cases = [("paths", phi, resp["paths"]["delta_sigma"], period0) for phi in resp["paths"]["phi"]]
    cases += [("threshold", phi, ds, period0) for phi in resp["threshold"]["phi"] for ds in resp["threshold"]["delta_sigma"]]
    cases += [("open", phi, resp["open"]["delta_sigma"], period0) for phi in resp["open"]["phi"]]
    for phi in resp["rate_check"]["phi"]:
        cases += [("rate_check", phi, resp["rate_check"]["delta_sigma"], p) for p in (period0, period2)]
    short = short_period(resp)
    cases += [("short_period", phi, ds, short) for phi, ds in short_cases(resp)]
    cases += [("control", phi, ds, period0) for phi, ds in control_cases(resp)]
    short_phi = [float(p) for p in (resp["short_period"]["phi"] if short else [])]
    return cases + [("control", phi, ds, short) for phi, ds in control_cases(resp) if float(phi) in short_phi]


def rotate_runs(exp, fixed=None):
    resp, mu = exp["response"], canon(exp["mu"])
    cases = [case[1:] for case in rotate_cases(resp)]
    return _unique(cases, seeds(resp["seeds"]), ("phi", "sigma", "dsigma", "period", "mu", "seed"),
                   lambda c, s: (canon(c[0]), canon(resp["sigma"]), canon(c[1]), c[2], mu, canon(s)), fixed or {})


def cycle_runs(exp, fixed=None):
    cyc, mu = exp["cycle"], canon(exp["mu"])
    ramp0, ramp2 = (canon(r) for r in ramps(cyc))
    cases = [(phi, sw["sigma_max"], ramp0) for sw in cyc["sweeps"] for phi in sw["phi"]]
    for phi in cyc["rate_check"]["phi"]:
        cases += [(phi, cyc["rate_check"]["sigma_max"], r) for r in (ramp0, ramp2)]
    return _unique(cases, seeds(cyc["seeds"]), ("phi", "sigma_m", "ramp", "mu", "seed"),
                   lambda c, s: (canon(c[0]), canon(c[1]), c[2], mu, canon(s)), fixed or {})


def threshold_states(exp, fixed=None):
    """The (phi, sigma, period, mu, seed) of each threshold state: one `jamana response`
    over all its delta_sigma; at the period, and at the short test's for its phi."""
    resp = exp["response"]
    cases = [(phi, canon(resp["period"])) for phi in resp["threshold"]["phi"]]
    if short_period(resp):
        cases += [(phi, short_period(resp)) for phi in dict.fromkeys(phi for phi, _ in short_cases(resp))]
    return [{"phi": canon(phi), "sigma": canon(resp["sigma"]), "period": period,
             "mu": canon(exp["mu"]), **(fixed or {}), "seed": canon(s)}
            for phi, period in cases for s in seeds(resp["seeds"])]


def control_cases(resp):
    """(phi, delta_sigma) of the control runs (response.control, optional): the state turned
    with a delta_sigma far below any response, so that its path is the plate's motion under
    sigma alone over a test's length (docs/workflow.md, "The control")."""
    ctl = resp.get("control")
    return [(phi, ctl["delta_sigma"]) for phi in ctl["phi"]] if ctl else []


def is_control(resp, run):
    """A run that is only a control (its delta_sigma is no other case's at its phi)."""
    here = (float(run["phi"]), float(run["dsigma"]))
    roles = {role for role, phi, ds, _ in rotate_cases(resp) if (float(phi), float(ds)) == here}
    return roles == {"control"}


def state_runs(rotate, state):
    """The rotate runs of one state (phi, sigma, period, mu, the fixed axes, seed): they differ
    only in delta_sigma (one threshold bracket)."""
    return [r for r in rotate if all(r[k] == state[k] for k in THRESHOLD)]


def settle_state(resp, run):
    """The state whose settle a rotate run continues (phi, sigma, period, mu, the fixed axes,
    seed): its own at the config's period. Nothing after the settle acts before it ends (the
    delta_sigma, the period and the schedule; docs/architecture.md, "One settle, many
    delta_sigma"), so the runs of one (phi, sigma, mu, seed) at every period and delta_sigma
    share one settle, made with the scene at the period of the config (settle_scene)."""
    return dict({k: run[k] for k in THRESHOLD}, period=canon(resp["period"]))


def threshold_members(exp, rotate, state):
    """The rotate runs one threshold state's `jamana response` brackets delta_sigma_c over:
    every run of the state but its control (a control's path is motion under sigma alone,
    not a response to delta_sigma)."""
    return [r for r in state_runs(rotate, state) if not is_control(exp["response"], r)]


def shares_settle(resp):
    """Whether the rotate runs of a state continue one shared settle (`jamsim settle`, then
    `jamsim run --settled`; docs/architecture.md, "One settle, many delta_sigma"): with a
    settle that waits for the arrest test, the one jamsim shares."""
    return (resp.get("settle") or {}).get("until") == "arrested"


def hessian_runs(exp, rotate):
    """The rotate runs whose final state `jamana hessian` analyses: the paths' delta_sigma
    and period at the hessian section's phi."""
    hess, resp = exp.get("hessian", {}), exp["response"]
    return [r for r in rotate if hess and float(r["phi"]) in [float(p) for p in hess["phi"]]
            and r["dsigma"] == canon(resp["paths"]["delta_sigma"]) and r["period"] == canon(resp["period"])]


def check_holds(resp):
    """`jamana response --smooth T` filters the path with rows at constant stress beyond
    both ends of the turns; without them the end points, which the gap test compares, are
    estimated from one side and carry the plate's ringing (docs/analysis.md). T scales
    with the period, so the longest period (the rate check's, or the short test's if it is
    longer) needs the longest hold."""
    short = short_period(resp)
    longest = float(resp["smooth"]) * max(1.0, float(period_factor(resp)),
                                          float(short) / float(resp["period"]) if short else 0.0)
    hold_on = float(resp["t_hold"]) - float(resp["t_settle"]) - float(resp["t_ramp"])
    for key, value in (("t_hold - t_settle - t_ramp", hold_on), ("t_after", float(resp["t_after"]))):
        if value < longest:
            raise WorkflowError(f"invalid config: experiments.response.{key} = {value:g}: expected >= "
                                f"{longest:g} (smooth x the longest period over the period: the rate check's "
                                "period_factor or the short test's; tau: rows at constant stress on both sides of "
                                "the turns for jamana response --smooth)")


def check_short_period(resp):
    """response.short_period tests threshold states of the config again at a period of its own:
    one the config's other runs do not already have (each phi gets the same threshold series,
    so that its bracket has a twin at the period)."""
    short = short_period(resp)
    if not short:
        return
    taken = [float(p) for p in periods(resp)]
    if float(short) in taken:
        raise WorkflowError(f"invalid config: experiments.response.short_period.period = {float(short):g}: expected a "
                            f"period other than the config's {taken[0]:g} and its rate check's {taken[1]:g}")
    have = {float(p) for p in resp["threshold"]["phi"]}
    for phi in resp["short_period"]["phi"]:
        if float(phi) not in have:
            raise WorkflowError(f"invalid config: experiments.response.short_period.phi: {float(phi):g} is not in "
                                "threshold.phi (expected a threshold state of the config, tested again at this period)")


def smooth_for(resp, period):
    """`--smooth` scales with the period: the filter then keeps each harmonic of theta by
    the same factor sinc^2(k pi T/period) at every period, so a rate check compares the
    same theta resolution (at a fixed T, doubling the period alone would raise max|xi|)."""
    return float(resp["smooth"]) * float(period) / float(resp["period"])


def rotate_t_max(resp, period):
    return float(resp["t_hold"]) + float(resp["turns"]) * float(period) + float(resp["t_after"])


def cycle_t_max(cyc, ramp):
    return 2 * float(ramp) + float(cyc["t_after"])


def rotate_scene(config, run):
    """run_scene() (fidelity, phi, seed, mu, the config's scene values) with the rotate
    protocol: sigma alone for t_settle, delta_sigma ramped in over t_ramp, theta turning
    from t_hold. The protocol and stop are the experiment's."""
    resp = config["experiments"]["response"]
    scene = run_scene(config, run)
    scene["protocol"] = {"type": "rotate", "sigma": float(run["sigma"]), "delta_sigma": float(run["dsigma"]),
                         "t_settle": float(resp["t_settle"]), "t_ramp": float(resp["t_ramp"]),
                         "t_hold": float(resp["t_hold"]), "period": float(run["period"]),
                         "turns": float(resp["turns"])}
    if resp.get("settle"):
        # jamsim protocol.settle (docs/scene.md): sigma alone until the arrest test holds,
        # at most until settle.max; jamsim moves the rest of the schedule and the run's end
        scene["protocol"]["settle"] = {k: (v if k == "until" else float(v)) for k, v in resp["settle"].items()}
    scene["stop"] = {"t_max": rotate_t_max(resp, run["period"])}
    return scene


def settle_scene(config, state):
    """The scene `jamsim settle` runs for a state (phi, sigma, period, mu, the fixed axes,
    seed; settle_state): the state's rotate scene at the paths' delta_sigma, which acts only
    after the settle (so every run of the state continues it, at every period and delta_sigma)."""
    return rotate_scene(config, dict(state, dsigma=canon(config["experiments"]["response"]["paths"]["delta_sigma"])))


def settle_delay_max(resp):
    """The longest a settle `until: arrested` can add to a rotate run (tau): for the job's
    runtime and the CPU budget."""
    settle = resp.get("settle") or {}
    if settle.get("until") != "arrested":
        return 0.0
    return max(0.0, float(settle.get("max", 0)) - float(resp["t_settle"]))


def cycle_scene(config, run):
    """The stress cycle from sigma = 0 on the packing: up to sigma_m in `ramp` tau, down
    in `ramp` tau, then t_after at sigma = 0."""
    cyc = config["experiments"]["cycle"]
    scene = run_scene(config, dict(run, sigma="0"))
    sigma_m, ramp = float(run["sigma_m"]), float(run["ramp"])
    scene["protocol"] = {"type": "cycle", "sigma_max": sigma_m, "rate": sigma_m / ramp}
    scene["stop"] = {"t_max": cycle_t_max(cyc, ramp)}
    return scene
