"""The jamsim CPU an experiments config asks for, from a measured cost per simulated tau
(issue 20, item 1): every run the config's targets make (grid, rotate, cycle), each once,
its simulated time (rotate: t_hold + turns x period + t_after, plus at most
settle.max - t_settle when the settle waits for the arrest test, whose settle the runs of a
state share at every delta_sigma and period: counted once, with the state's first run; cycle: 2 ramp + t_after;
grid: t_max), times the cost per tau. With several configs, each line counts only the runs
the configs before it did not have (the stages of one campaign share their run files).
A config may name its Snakemake target, CONFIG:TARGET (cycles, fragility, force_network,
experiments: the runs that target makes; default experiments).

    /usr/bin/python3 workflow/scripts/campaign_budget.py --s-per-tau 0.55 \\
        config/experiments-paper-stage1.yaml:cycles config/experiments-paper.yaml:cycles \\
        config/experiments-paper.yaml:fragility config/experiments-paper.yaml:experiments
"""
import argparse
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import experiments as jm_exp  # noqa: E402
from jammap.grid import seeds  # noqa: E402


def runs_of(config):
    """{(kind, key): (tau, tau_worst)} of every run the config's experiments target makes."""
    exp = config["experiments"]
    resp, cyc = exp["response"], exp["cycle"]
    out = {}
    g = config["grid"]
    for phi in g["phi"]:
        for sigma in g["sigma"]:
            for mu in g["mu"]:
                for s in seeds(g["seeds"]):
                    t = float(config["t_max"])
                    out[("grid", (phi, sigma, mu, s))] = (t, t)
    extra = jm_exp.settle_delay_max(resp)
    # a shared settle (jamsim settle, rule rotate_settled) is counted once per state, with the
    # state's first run; the others simulate only what comes after it
    shared, settled = jm_exp.shares_settle(resp), set()
    for r in jm_exp.rotate_runs(exp):
        t = jm_exp.rotate_t_max(resp, r["period"])
        state = tuple(sorted(jm_exp.settle_state(resp, r).items()))
        if shared and state in settled:
            t_settle = float(resp["t_settle"])
            out[("rotate", tuple(sorted(r.items())))] = (t - t_settle, t - t_settle)
        else:
            out[("rotate", tuple(sorted(r.items())))] = (t, t + extra)
        settled.add(state)
    for r in jm_exp.cycle_runs(exp):
        t = jm_exp.cycle_t_max(cyc, r["ramp"])
        out[("cycle", tuple(sorted(r.items())))] = (t, t)
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="+")
    ap.add_argument("--s-per-tau", type=float, required=True, help="measured jamsim CPU seconds per simulated tau")
    a = ap.parse_args(argv)
    seen, total, total_worst = set(), 0.0, 0.0
    print("| config | new runs (grid / rotate / cycle) | simulated tau | CPU-h | CPU-h if every settle runs to max |")
    print("|---|---|---|---|---|")
    kinds = {"cycles": {"cycle"}, "fragility": {"rotate"}, "force_network": {"grid"},
             "experiments": {"grid", "rotate", "cycle"}}
    for spec in a.configs:
        path, _, target = spec.partition(":")
        if (target or "experiments") not in kinds:
            ap.error(f"{spec}: target {target!r}: expected one of {', '.join(kinds)}")
        with open(path) as f:
            runs = {k: v for k, v in runs_of(yaml.safe_load(f)).items() if k[0] in kinds[target or "experiments"]}
        new = {k: v for k, v in runs.items() if k not in seen}
        seen.update(new)
        counts = [sum(1 for k in new if k[0] == kind) for kind in ("grid", "rotate", "cycle")]
        tau = sum(v[0] for v in new.values())
        worst = sum(v[1] for v in new.values())
        total += tau * a.s_per_tau
        total_worst += worst * a.s_per_tau
        print(f"| {spec} | {sum(counts)} ({' / '.join(map(str, counts))}) | {tau:.0f} | "
              f"{tau * a.s_per_tau / 3600:.2f} | {worst * a.s_per_tau / 3600:.2f} |")
    print(f"| total | {len(seen)} | | {total / 3600:.2f} | {total_worst / 3600:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
