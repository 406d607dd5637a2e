#!/usr/bin/python3
"""The synthetic oracle of the precision-driven mapping (issue 13, item 2): no simulation.

What it does
  For each of --mappings synthetic (sigma, mu) states it draws three ordered transition
  lines phi_j1 < phi_j2 < phi_j3 (uniform in the inner 80 % of the mapped range
  --range, sorted) with widths drawn independently, log-uniform in --widths. A run at
  (phi, seed) draws one uniform u (a hash of mapping, phi, seed: the same packing gives the
  same u in every design) and its regime is the number of lines with P_k(phi) > u,
  P_k = 1/(1 + exp(-(phi - phi_k)/w_k)): 0 Flow, 1 Flow & Jam, 2 Slip & Jam, 3 Jam.

  Adaptive: `jamana propose` is driven round by round from its coarse start (no runs)
  until it says done (every line's se <= --precision) or --budget runs are spent.
  Coverage is scored on the last round's estimates: a (mapping, line) pair covers at
  68 % if |phi_true - phi| <= se and at 95 % if lo95 <= phi_true <= hi95.

  Uniform: the same estimator (`jamana phase --outcomes`, whose prior over the grid's
  range [lo, hi] is the one propose uses for the plan's range) on uniform grids
  phi = lo, lo + d, ..., hi with seeds 1..n at every phi, d in {0.01, 0.005, 0.0025,
  0.001}. For each mapping and d the oracle finds (doubling, then bisection) the fewest
  seeds n at which all three lines reach the target on that mapping's draws.
  runs_ratio (the last line) is "as a user would": one design (d, n) for every mapping,
  fixed before the lines are known, the cheapest that reaches the target in as many
  mappings as the adaptive mode did (the same precision at the same success rate),
  divided by the adaptive mode's mean runs per mapping. The summary line also gives the
  design that reaches the target in 95 % of the mappings, and the ratio "in hindsight":
  each mapping's own cheapest uniform design, which no user could pick in advance (a
  lower bound on what uniform could cost), summed, over the adaptive runs summed.

Truth vs prior
  The estimator's prior is phi_c flat over the range (+5 %), w log-uniform on
  [1e-4, range/4]. The truth is not drawn from it: lines avoid the outer 10 % of the
  range and widths come from --widths. Default 0.001-0.005: in the default sweep (issue
  13; 4 seeds, spacing 0.005-0.01) all three lines at sigma = 0.3 and phi_j3 at 0.5 came
  out separated, which widths >= 0.005 would make unlikely, and the two lines with an MLE
  had Fisher errors 0.0016-0.0024, as widths of a few 1e-3 give. bench/RESULTS.md also
  reports --widths 0.001 0.01.

Cost
  About 2.5 CPU-minutes for 200 mappings (most of it jamana); deterministic. --jobs N
  runs mappings in N processes (same output).

Usage
  bench/mapping_oracle.py [--jamana build/analysis/jamana] [--mappings 200] [--jobs 1]
      [--seed 1] [--precision 0.002] [--range 0.55 0.66] [--widths 0.001 0.005]
      [--batch 8] [--budget 600]
  Prints one line per mapping with -v, a summary, and last exactly:
  coverage68 <fraction> coverage95 <fraction> runs_ratio <uniform/adaptive>
Only /usr/bin/python3 and numpy. Deterministic for a given --seed.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor

import numpy as np

REGIMES = ["Flow", "Flow & Jam", "Slip & Jam", "Jam"]
LINES = ["phi_j1", "phi_j2", "phi_j3"]


def draw_truth(args, m):
    rng = np.random.default_rng([args.seed, m, 0])
    lo, hi = args.range
    span = hi - lo
    phis = np.sort(rng.uniform(lo + 0.1 * span, hi - 0.1 * span, 3))
    widths = np.exp(rng.uniform(math.log(args.widths[0]), math.log(args.widths[1]), 3))
    return phis, widths


def regime(args, m, truth, phi, seed):
    # One uniform per (mapping, phi, seed): a packing's "hardness", shared by all designs.
    u = np.random.default_rng([args.seed, m, 1, int(round(phi * 1e7)), seed]).random()
    phis, widths = truth
    p = 1 / (1 + np.exp(-(phi - phis) / widths))
    return int((p > u).sum())


def write_outcomes(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sigma", "mu", "phi", "seed", "regime", "t_jam", "observed_until"])
        for sigma, phi, seed, r in rows:
            # No t_jam: the lines use regimes only (and the t_jam law fit then stops at once).
            w.writerow([sigma, 0.8, repr(phi), seed, REGIMES[r], "", 100])


def run_jamana(args, argv):
    out = subprocess.run([args.jamana] + argv, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"jamana {' '.join(argv)}: exit {out.returncode}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def adaptive(args, m, truth, tmp):
    plan = {"targets": [{"sigma": 0.5, "mu": 0.8, "phi": list(args.range), "precision": args.precision,
                         "budget": args.budget}],
            "batch": args.batch, "phi_step": args.phi_step, "first_seed": 1, "t_max": 100}
    plan_path = os.path.join(tmp, f"plan{m}.json")
    with open(plan_path, "w") as f:
        json.dump(plan, f)
    rows, rounds = [], 0
    csv_path = os.path.join(tmp, f"adaptive{m}.csv")
    while True:
        write_outcomes(csv_path, rows)
        out = run_jamana(args, ["propose", "--plan", plan_path, "--outcomes", csv_path])
        if out["done"] or not out["proposals"]:
            return out, len(rows), rounds
        for p in out["proposals"]:
            rows.append((0.5, p["phi"], p["seed"], regime(args, m, truth, p["phi"], p["seed"])))
        rounds += 1


SPACINGS = (0.01, 0.005, 0.0025, 0.001)


def uniform_grid(args, d):
    lo, hi = args.range
    return [round(lo + k * d, 10) for k in range(int(round((hi - lo) / d)) + 1)]


def uniform(args, m, truth, tmp):
    """Per spacing d, the fewest seeds n per phi at which all three lines reach the target
    (doubling, then bisection; None beyond --uniform-cap runs). All spacings of a step are
    one `jamana phase` call, each design its own sigma."""
    grids = {d: uniform_grid(args, d) for d in SPACINGS}
    cap = {d: max(1, args.uniform_cap // len(grids[d])) for d in SPACINGS}
    lo = {d: 0 for d in SPACINGS}      # largest n known to fail
    hi = {d: None for d in SPACINGS}   # smallest n known to reach the target
    csv_path = os.path.join(tmp, f"uniform{m}.csv")
    while True:
        trial = {}
        for d in SPACINGS:
            if hi[d] is None:
                n = 1 if lo[d] == 0 else 2 * lo[d]
                if n <= cap[d] or lo[d] < cap[d]:
                    trial[d] = min(n, cap[d])
            elif hi[d] - lo[d] > 1:
                trial[d] = (lo[d] + hi[d]) // 2
        if not trial:
            break
        rows = []
        for i, (d, n) in enumerate(trial.items()):
            for phi in grids[d]:
                for seed in range(1, n + 1):
                    rows.append((i + 1, phi, seed, regime(args, m, truth, phi, seed)))
        write_outcomes(csv_path, rows)
        out = run_jamana(args, ["phase", "--outcomes", csv_path])
        reached = {int(round(l["sigma"])): all(l[k]["found"] and l[k]["error"] <= args.precision for k in LINES)
                   for l in out["lines"]}
        for i, (d, n) in enumerate(trial.items()):
            if reached.get(i + 1):
                hi[d] = n
            else:
                lo[d] = n
    return {d: (hi[d], len(grids[d])) for d in SPACINGS}


def one_mapping(job):
    args, m = job
    truth = draw_truth(args, m)
    with tempfile.TemporaryDirectory() as tmp:
        out, runs, rounds = adaptive(args, m, truth, tmp)
        u = uniform(args, m, truth, tmp)
    est = {l["line"]: l for l in out["lines"]}
    cover68 = [abs(truth[0][k] - est[n]["phi"]) <= est[n]["se"] for k, n in enumerate(LINES)]
    cover95 = [est[n]["lo95"] <= truth[0][k] <= est[n]["hi95"] for k, n in enumerate(LINES)]
    return {"m": m, "runs": runs, "rounds": rounds, "done": out["done"], "cover68": cover68, "cover95": cover95,
            "uniform": u, "truth": truth[0].tolist(), "widths": truth[1].tolist(),
            "se": [est[n]["se"] for n in LINES]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--jamana", default=os.path.join(here, "..", "build", "analysis", "jamana"))
    ap.add_argument("--mappings", type=int, default=200)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--precision", type=float, default=0.002)
    ap.add_argument("--range", type=float, nargs=2, default=[0.55, 0.66])
    ap.add_argument("--widths", type=float, nargs=2, default=[0.001, 0.005])
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--phi-step", type=float, default=0.0005)
    ap.add_argument("--budget", type=int, default=600)
    ap.add_argument("--uniform-cap", type=int, default=3000, help="largest uniform design tried (runs)")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args()
    if args.precision <= 0 or args.mappings < 1 or args.jobs < 1 or not (0 < args.range[0] < args.range[1] < 0.74):
        sys.exit("mapping_oracle: expected --precision > 0, --mappings >= 1, --jobs >= 1, 0 < lo < hi < 0.74")
    jobs = [(args, m) for m in range(args.mappings)]
    if args.jobs == 1:
        results = [one_mapping(j) for j in jobs]
    else:
        with ProcessPoolExecutor(args.jobs) as pool:
            results = list(pool.map(one_mapping, jobs))
    # Hindsight: each mapping's own cheapest uniform design (a lower bound on uniform's cost).
    for r in results:
        costs = [(n * size, d, n) for d, (n, size) in r["uniform"].items() if n is not None]
        r["hindsight"] = min(costs) if costs else None
    done = sum(r["done"] for r in results)
    # As a user would: one design (d, n) for every mapping, chosen before the lines are
    # known, the cheapest that reaches the target in at least as many mappings as the
    # adaptive mode did (same precision, same success rate).
    def user_design(successes):
        best = None
        for d in SPACINGS:
            ns = sorted(r["uniform"][d][0] if r["uniform"][d][0] is not None else math.inf for r in results)
            n = ns[successes - 1] if successes > 0 else math.inf
            if math.isfinite(n):
                cost = n * len(uniform_grid(args, d))
                if best is None or cost < best[0]:
                    best = (cost, d, n)
        return best

    user = user_design(done)
    # For information: a user content with the target in 95 % of the mappings.
    user95 = user_design(math.ceil(0.95 * len(results)))
    for r in results:
        if args.verbose:
            print(f"mapping {r['m']}: adaptive {r['runs']} runs in {r['rounds']} rounds (done {r['done']}), "
                  f"uniform hindsight {r['hindsight']}, truth {np.round(r['truth'], 4).tolist()} "
                  f"w {np.round(r['widths'], 4).tolist()} se {np.round(r['se'], 5).tolist()}")
    c68 = np.mean([c for r in results for c in r["cover68"]])
    c95 = np.mean([c for r in results for c in r["cover95"]])
    adaptive_runs = sum(r["runs"] for r in results)
    mean_adaptive = adaptive_runs / len(results)
    paired = [r for r in results if r["hindsight"] is not None]
    hindsight = sum(r["hindsight"][0] for r in paired) / max(1, sum(r["runs"] for r in paired))
    ratio = user[0] / mean_adaptive if user else math.inf
    print(f"mappings {len(results)}, converged {done}, adaptive runs {adaptive_runs} (mean {mean_adaptive:.1f}); "
          f"uniform as a user would: d = {user[1] if user else None}, n = {user[2] if user else None} seeds, "
          f"{user[0] if user else None} runs per mapping (ratio {user[0] / mean_adaptive if user else math.inf:.2f}); "
          f"reaching the target in 95 % of mappings: {user95} (ratio "
          f"{user95[0] / mean_adaptive if user95 else math.inf:.2f}); uniform in hindsight (each mapping's cheapest design): "
          f"ratio {hindsight:.2f} over {len(paired)} mappings; truth widths log-uniform {args.widths}, "
          f"range {args.range}, precision {args.precision}, seed {args.seed}")
    print(f"coverage68 {c68:.3f} coverage95 {c95:.3f} runs_ratio {ratio:.2f}")


if __name__ == "__main__":
    main()
