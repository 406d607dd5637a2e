"""The mapping mode (docs/workflow.md, "Mapping"): rounds of runs placed by `jamana propose`
until every transition line's standard error is at the target or the budget is spent.

A config with a `map:` section has no `grid:`. Its runs are the points of the rounds
recorded under WORK/map/round-K.json:

- round 0 is the coarse start, a function of the config alone (map.coarse.phi inside each
  target's phi range x map.coarse.seeds seeds);
- round K > 0 is what `jamana propose` answered for the finished runs of rounds < K (the
  answer is kept next to it, WORK/map/propose/round-K/), cut to the budget.

A recorded round that holds points is history and is never recomputed, so an interrupted
mapping resumed proposes the same points (the runs it reads are the same files); a round
that holds only the decision to stop is recomputed when the map settings changed (a
tighter precision, a larger budget, another target). A target added later starts with its
coarse points in the next round, and every finished run, packing and round is reused.

The driver (`python3 workflow/scripts/map.py`, `main` below) re-invokes Snakemake once
per round on the target `map_runs`; the Snakefile reads the recorded rounds when it
loads, so every point is an ordinary run of the ordinary rules.
"""
import argparse
import hashlib
import json
import math
import os
import subprocess
import sys

from jammap import cost as cost_module, summaries
from jammap.paths import canon

# Keys that only belong under map: (a grid config that has one is refused by name).
DRY_RUN_FLAGS = ("-n", "--dry-run", "--dryrun")  # Snakemake's, passed through
MAP_ONLY_KEYS = ("precision", "budget", "coarse", "targets", "phi_step", "max_rounds", "first_seed")
PHI_MAX = 0.74
# Lower estimate of jamsim CPU seconds per simulated tau of one run (a flowing run, the
# cheapest; docs/workflow.md, "Costs"), used only to refuse a cpu_seconds budget that
# cannot pay for the coarse start.
LOW_SECONDS_PER_TAU = {"draft": 0.04, "standard": 0.32, "paper": 0.96}


def on_step(phi, step):
    """phi on the grid of step (0.5875000000000001 -> 0.5875)."""
    digits = max(0, -int(f"{step:e}".split("e")[1])) + 3
    return float(round(round(phi / step) * step, digits))


def run_set(fid, t_max, base_t_max):
    """The directory level of a run: the fidelity, plus -tT for a run extended to T."""
    return fid if float(t_max) == float(base_t_max) else f"{fid}-t{canon(float(t_max))}"


def base_fid(run_set):
    """The fidelity of a run set (draft-t200 -> draft): its packings are the fidelity's."""
    return run_set.split("-t")[0]


# --- validation --------------------------------------------------------------------
def misplaced_map_key(config):
    """A mapping key on a non-mapping config: the key's path, or None."""
    if "map" in config:
        return None
    for k in MAP_ONLY_KEYS:
        if k in config:
            return k
        if isinstance(config.get("grid"), dict) and k in config["grid"]:
            return f"grid.{k}"
    return None


def check_shape(config):
    """Checks before the schema: one line naming the key, or None."""
    bad = misplaced_map_key(config)
    if bad:
        return (f"{bad}: a mapping key, expected under a map: section (this config has none: it is a grid "
                f"sweep; docs/workflow.md, Mapping)")
    if "map" in config and "grid" in config:
        return "map: a mapping config takes its points from its rounds; expected no grid: section beside it"
    if "map" not in config and "grid" not in config:
        return "grid: required key missing (or a map: section)"
    return None


def coarse_points(config, target):
    lo, hi = target["phi"]
    return [phi for phi in config["map"]["coarse"]["phi"] if lo <= phi <= hi]


def coarse_seeds(config):
    first = config["map"].get("first_seed", 1)
    return list(range(first, first + config["map"]["coarse"]["seeds"]))


def check_values(config):
    """Checks after the schema (defaults filled in): one line naming the key, or None."""
    m = config["map"]
    for i, t in enumerate(m["targets"]):
        lo, hi = t["phi"]
        if not (0 < lo < hi < PHI_MAX):
            what = "an empty range" if lo >= hi else f"outside (0, {PHI_MAX})"
            return f"map.targets[{i}].phi: expected [lo, hi] with 0 < lo < hi < {PHI_MAX}, got {t['phi']} ({what})"
        if not coarse_points(config, t):
            return (f"map.coarse.phi: expected at least one value inside map.targets[{i}].phi {t['phi']}, "
                    f"got {m['coarse']['phi']}")
    keys = [(t["sigma"], t["mu"]) for t in m["targets"]]
    if len(set(keys)) != len(keys):
        return "map.targets: expected each (sigma, mu) once"
    n = sum(len(coarse_points(config, t)) for t in m["targets"]) * m["coarse"]["seeds"]
    budget = m["budget"]
    if "runs" in budget and budget["runs"] < n:
        return (f"map.budget.runs: {budget['runs']} is smaller than the coarse start "
                f"({n} runs: map.coarse.phi inside each target's range x {m['coarse']['seeds']} seeds); expected >= {n}")
    if "cpu_seconds" in budget:
        low = n * config["t_max"] * LOW_SECONDS_PER_TAU[config["fidelity"]]
        if budget["cpu_seconds"] < low:
            return (f"map.budget.cpu_seconds: {budget['cpu_seconds']:g} is smaller than the coarse start "
                    f"(at least {low:g} s: {n} runs x {config['t_max']:g} tau x "
                    f"{LOW_SECONDS_PER_TAU[config['fidelity']]} s/tau at {config['fidelity']} fidelity)")
    if config.get("batch", {}).get("seeds", 1) != 1:
        return "batch.seeds: expected 1 in a mapping (every proposed point is its own job)"
    return None


def settings_hash(config):
    m = {k: v for k, v in config["map"].items() if k != "figures"}
    text = json.dumps({"map": m, "t_max": config["t_max"], "fidelity": config["fidelity"]}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# --- rounds ------------------------------------------------------------------------
def map_dir(work):
    return os.path.join(work, "map")


def round_path(work, k):
    return os.path.join(map_dir(work), f"round-{k}.json")


def read_rounds(work):
    rounds = []
    while os.path.exists(round_path(work, len(rounds))):
        with open(round_path(work, len(rounds))) as f:
            rounds.append(json.load(f))
    return rounds


def target_key(t):
    return (canon(float(t["sigma"])), canon(float(t["mu"])))


def round_zero(config):
    seeds = coarse_seeds(config)
    targets = []
    for t in sorted(config["map"]["targets"], key=lambda t: (t["mu"], t["sigma"])):
        targets.append({"sigma": t["sigma"], "mu": t["mu"], "lines": None, "done": False,
                        "reason": "coarse start",
                        "points": [{"phi": phi, "seed": s, "t_max": config["t_max"]}
                                   for phi in coarse_points(config, t) for s in seeds],
                        "extend": []})
    return {"round": 0, "settings": settings_hash(config), "basis": {"runs": 0, "cpu_seconds": 0.0},
            "targets": targets, "stop": None}


def planned_rounds(config, work):
    """The recorded rounds, or round 0 alone (in memory) when none is recorded yet."""
    rounds = read_rounds(work)
    return rounds if rounds else [round_zero(config)]


def runs_of(config, rounds):
    """(all, effective): every run of the rounds as (set, phi, sigma, mu, seed) strings,
    and the effective ones: per point, the run of the longest t_max (an extended run
    supersedes the shorter one; both are never counted)."""
    fid, base = config["fidelity"], config["t_max"]
    everything, longest = [], {}
    for r in rounds:
        for t in r["targets"]:
            for p in t["points"] + t["extend"]:
                key = (canon(float(p["phi"])), canon(float(t["sigma"])), canon(float(t["mu"])), canon(int(p["seed"])))
                run = (run_set(fid, p["t_max"], base),) + key
                if run not in everything:
                    everything.append(run)
                if key not in longest or float(p["t_max"]) > longest[key][0]:
                    longest[key] = (float(p["t_max"]), run)
    return everything, [v[1] for v in longest.values()]


def run_pattern(run):
    s, phi, sigma, mu, seed = run
    return f"{s}/phi~{phi}/sigma~{sigma}/mu~{mu}/seed~{seed}"


def spent(config, work, runs):
    """CPU seconds of jamsim so far (runs and their packings, each packing once) and the run count."""
    fid = config["fidelity"]
    total, packings = 0.0, set()
    for run in runs:
        path = os.path.join(work, "cost", "runs", run_pattern(run) + ".json")
        total += cost_module.cpu_seconds(path)
        packings.add((run[1], run[4]))
    for phi, seed in sorted(packings):
        total += cost_module.cpu_seconds(os.path.join(work, "cost", "packings", fid, f"phi~{phi}", f"seed~{seed}.json"))
    return total, len(runs)


def _write_json(path, obj):
    cost_module.atomic_json(path, obj)


def propose_target(config, work, jamana, k, target, effective):
    """Call `jamana propose` for one target on its effective finished runs."""
    m = config["map"]
    key = target_key(target)
    d = os.path.join(map_dir(work), "propose", f"round-{k}", f"sigma~{key[0]}", f"mu~{key[1]}")
    os.makedirs(d, exist_ok=True)
    mine = sorted((r for r in effective if (r[2], r[3]) == key), key=lambda r: (float(r[1]), int(r[4]), r[0]))
    listing = os.path.join(d, "runs.txt")
    with open(listing, "w") as f:
        f.write("".join(os.path.join(work, "classify", run_pattern(r) + ".json") + "\n" for r in mine))
    plan = {"targets": [{"sigma": target["sigma"], "mu": target["mu"], "phi": list(target["phi"]),
                         "precision": m["precision"]}],
            "batch": m["batch"], "phi_step": m["phi_step"], "first_seed": m.get("first_seed", 1),
            "t_max": config["t_max"]}
    plan_path = os.path.join(d, "plan.json")
    _write_json(plan_path, plan)
    out = os.path.join(d, "proposal.json")
    p = subprocess.run([jamana, "propose", "--plan", plan_path, "--list", listing, "-o", out],
                       text=True, capture_output=True)
    if p.returncode != 0:
        raise RuntimeError(f"jamana propose (round {k}, sigma {key[0]}, mu {key[1]}) failed: "
                           f"{(p.stderr or p.stdout).strip()}")
    with open(out) as f:
        answer = json.load(f)
    by_path = {os.path.realpath(os.path.join(work, "classify", run_pattern(r) + ".json")): r for r in mine}
    by_path.update({os.path.realpath(os.path.join(work, "runs", run_pattern(r) + ".h5")): r for r in mine})
    extend = []
    for e in answer.get("extend", []):
        run = by_path.get(os.path.realpath(e["source"]))
        if run is None:
            raise RuntimeError(f"jamana propose: extend source {e['source']} is not one of the runs it was given")
        # to a whole tau (propose doubles observed_until, which falls a step short of t_max)
        extend.append({"phi": float(run[1]), "seed": int(run[4]), "t_max": float(math.ceil(float(e["t_max"]) - 1e-3))})
    step = m["phi_step"]
    points = [{"phi": on_step(float(q["phi"]), step), "seed": int(q["seed"]), "t_max": config["t_max"]}
              for q in answer.get("proposals", [])]
    return {"sigma": target["sigma"], "mu": target["mu"], "lines": answer.get("lines", []),
            "done": bool(answer.get("done")), "reason": answer.get("reason", ""),
            "points": points, "extend": extend, "proposed": len(points) + len(extend)}


def cut_to_budget(config, targets, spent_cpu, spent_runs):
    """Keep proposals, taken round-robin over the targets (extensions first), while the
    budget lasts. Returns the number kept and why the rest was cut (or None)."""
    budget = config["map"]["budget"]
    queues = [[("extend", e) for e in t["extend"]] + [("points", p) for p in t["points"]] for t in targets]
    order = []
    while any(queues):
        for i, q in enumerate(queues):
            if q:
                order.append((i, q.pop(0)))
    mean = spent_cpu / spent_runs if spent_runs else 0.0
    kept, used_runs, used_cpu = [], 0, 0.0
    for i, (kind, item) in order:
        est = mean * float(item["t_max"]) / float(config["t_max"])
        if "runs" in budget and spent_runs + used_runs + 1 > budget["runs"]:
            break
        if "cpu_seconds" in budget and spent_cpu + used_cpu + est > budget["cpu_seconds"]:
            break
        kept.append((i, kind, item))
        used_runs += 1
        used_cpu += est
    for t in targets:
        t["points"], t["extend"] = [], []
    for i, kind, item in kept:
        targets[i][kind].append(item)
    return len(kept), len(kept) < len(order)


def next_round(config, work, jamana, rounds):
    """Round k = len(rounds), from the finished runs of rounds < k."""
    k = len(rounds)
    m = config["map"]
    everything, effective = runs_of(config, rounds)
    spent_cpu, spent_runs = spent(config, work, everything)
    seen = {target_key(t) for r in rounds for t in r["targets"]}
    targets = []
    for t in sorted(m["targets"], key=lambda t: (t["mu"], t["sigma"])):
        if target_key(t) not in seen:  # added to the config later: its coarse start
            z = next(x for x in round_zero(config)["targets"] if target_key(x) == target_key(t))
            targets.append(dict(z, proposed=len(z["points"])))
        else:
            targets.append(propose_target(config, work, jamana, k, t, effective))
    open_targets = [t for t in targets if not t["done"]]
    stop = None
    if not open_targets:
        stop = {"why": "precision", "message": f"every line's standard error is at or below {m['precision']:g}"}
    elif k > m["max_rounds"]:
        # rounds 0 (the coarse start) to max_rounds hold points: max_rounds after the start
        stop = {"why": "max_rounds", "message": f"map.max_rounds = {m['max_rounds']} rounds after the coarse start recorded"}
    else:
        kept, cut = cut_to_budget(config, targets, spent_cpu, spent_runs)
        if kept == 0 and cut:
            b = m["budget"]
            stop = {"why": "budget", "message": (f"budget spent: {spent_runs} runs of {b['runs']}" if "runs" in b else
                                                 f"budget spent: {spent_cpu:.1f} s of {b['cpu_seconds']:g} s of jamsim CPU"
                                                 " (the next run would exceed it)")}
        elif kept == 0:
            stop = {"why": "stalled", "message": "jamana propose proposed nothing for the open lines: " +
                    "; ".join(f"sigma {t['sigma']:g}: {t['reason']}" for t in open_targets)}
    if stop:
        for t in targets:
            t["points"], t["extend"] = [], []
    return {"round": k, "settings": settings_hash(config),
            "basis": {"runs": spent_runs, "cpu_seconds": spent_cpu}, "targets": targets, "stop": stop}


def finished(rounds):
    return bool(rounds) and rounds[-1].get("stop") is not None


# --- the driver --------------------------------------------------------------------
def _snakemake(args, extra, target):
    return subprocess.run(["/usr/bin/snakemake", "-s", args.snakefile, target] + extra)


def _load_config(args, extra, target="map_runs"):
    """The effective config as the Snakefile sees it (validated, schema defaults filled in):
    a dry run of the target, which also refuses a bad config before anything runs (also the
    experiments' driver's, jammap.experiment_summaries)."""
    env = dict(os.environ, JAMMAP_PRINT_CONFIG="1")
    p = subprocess.run(["/usr/bin/snakemake", "-s", args.snakefile, target, "-n"] + extra,
                       text=True, capture_output=True, env=env)
    for line in p.stdout.splitlines():
        if line.startswith("MAPCONFIG "):
            return (json.loads(line[len("MAPCONFIG "):]) if p.returncode == 0 else None), p
    return None, p


def _first_error(p):
    text = (p.stderr or "") + (p.stdout or "")
    for line in text.splitlines():
        if "invalid config:" in line:
            return line[line.index("invalid config:"):]
    tail = [line for line in text.splitlines() if line.strip()]
    return "\n".join(tail[-15:])


def save_summaries(config, work, dest):
    """map.py --save-summaries DIR (jammap.summaries.save)."""
    runs = runs_of(config, read_rounds(work))[0]
    try:
        m = summaries.save(work, config["fidelity"], runs, dest, config["name"])
    except summaries.SaveError as e:
        print(f"map: --save-summaries: {e}", file=sys.stderr)
        return 2
    print(f"map: saved {m['runs']} runs and {m['packings']} packings to {dest}: {m['files']} files, {m['bytes']} bytes "
          f"({m['bytes_per_run']} bytes of JSON per run; their run files were {m['run_file_bytes']} bytes)"
          + (f"; {len(m['unfinished_runs'])} runs not finished, made on resume" if m["unfinished_runs"] else ""),
          file=sys.stderr)
    return 0


def restore_summaries(config, work, src, args, extra):
    """map.py --restore-summaries DIR (jammap.summaries.restore). Then Snakemake forgets what
    it recorded for the summarised runs' classify and contacts outputs (a work dir
    restored where it once ran: their recorded input, the run file, is no longer theirs,
    and Snakemake would run them again for "Set of input files has changed")."""
    try:
        n = summaries.restore(src, work, config["name"])
    except summaries.RestoreError as e:
        print(f"map: --restore-summaries: {e}", file=sys.stderr)
        return 2
    runs = [r for r in runs_of(config, read_rounds(work))[0] if summaries.summarised_run(work, r)]
    outputs = [summaries.run_summaries(work, r)[k] for r in runs for k in ("classify", "contacts")]
    failed = forget_inputs(args, extra, outputs)
    if failed:
        print(f"map: --restore-summaries: {failed}", file=sys.stderr)
        return 1
    print(f"map: restored {n} files from {src} into {work}; run the mapping as before to resume it", file=sys.stderr)
    return 0


def forget_inputs(args, extra, outputs):
    """Have Snakemake forget what it recorded for these restored outputs (`--cleanup-metadata`):
    restored where their runs once ran, their recorded input is the run file, and Snakemake
    would make them again for "set of input files has changed". Why it failed, or None."""
    if not outputs:
        return None
    p = subprocess.run(["/usr/bin/snakemake", "-s", args.snakefile] + extra + ["--cleanup-metadata"] + outputs,
                       text=True, capture_output=True)
    return f"snakemake --cleanup-metadata failed: {_first_error(p)}" if p.returncode != 0 else None


def main(argv=None):
    ap = argparse.ArgumentParser(prog="workflow/scripts/map.py", description=(
        "Run a mapping config in rounds (docs/workflow.md, Mapping). Every other argument "
        "(--configfile, --profile, --cores, --config ...) goes to each Snakemake invocation."))
    ap.add_argument("--stop-after", type=int, default=None, metavar="K",
                    help="stop once round K has run (for tests: an interrupted mapping)")
    once = ap.add_mutually_exclusive_group()
    once.add_argument("--save-summaries", metavar="DIR", default=None,
                      help="write the compact set of the finished runs (rounds, classify, contacts, cost and "
                           "run-file summaries: docs/workflow.md, Resuming a mapping on another machine) into DIR, "
                           "replacing an earlier save there, and exit")
    once.add_argument("--restore-summaries", metavar="DIR", default=None,
                      help="copy a set saved by --save-summaries into the work directory (a fresh one, or one "
                           "holding the same files) and exit; the next invocation resumes the mapping")
    ap.add_argument("--snakefile", default=os.path.join(os.path.dirname(__file__), "..", "..", "Snakefile"))
    args, extra = ap.parse_known_args(argv)
    args.snakefile = os.path.abspath(args.snakefile)

    config, p = _load_config(args, extra)
    if config is None:
        print(_first_error(p), file=sys.stderr)
        return 2
    if "map" not in config:
        print("map: this config has no map: section; run it with snakemake (docs/workflow.md)", file=sys.stderr)
        return 2
    work = os.path.join(config["results"], "work")
    jamana = config["_jamana"]
    if args.save_summaries is not None:
        return save_summaries(config, work, args.save_summaries)
    if args.restore_summaries is not None:
        return restore_summaries(config, work, args.restore_summaries, args, extra)

    rounds = read_rounds(work)
    # A terminal round is a decision, not history: recompute it if the settings changed.
    if finished(rounds) and rounds[-1]["settings"] != settings_hash(config):
        os.remove(round_path(work, len(rounds) - 1))
        rounds = rounds[:-1]
        print(f"map: settings changed since round {len(rounds)}'s stop; deciding again", file=sys.stderr)
    if not rounds:
        r0 = round_zero(config)
        _write_json(round_path(work, 0), r0)
        rounds = [r0]
    if finished(rounds):
        print(f"map: finished in round {len(rounds) - 1}: {rounds[-1]['stop']['message']}", file=sys.stderr)
    if any(x in DRY_RUN_FLAGS for x in extra):
        # Later rounds depend on these runs' outcomes, so a dry run can only show this one.
        k = len(rounds) - 1
        print(f"map: dry run: the runs of round {k} (later rounds are decided from their outcomes)", file=sys.stderr)
        return 0 if _snakemake(args, extra, "map_runs").returncode == 0 else 1
    while True:
        k = len(rounds) - 1
        n = sum(len(t["points"]) + len(t["extend"]) for t in rounds[-1]["targets"])
        if n:
            print(f"map: round {k}: {n} runs", file=sys.stderr)
        if _snakemake(args, extra, "map_runs").returncode != 0:
            print(f"map: round {k}: snakemake failed; rerun the same command to resume", file=sys.stderr)
            return 1
        if finished(rounds) or (args.stop_after is not None and k >= args.stop_after):
            break
        r = next_round(config, work, jamana, rounds)
        _write_json(round_path(work, r["round"]), r)
        rounds.append(r)
        for t in r["targets"]:
            se = ", ".join(f"{L['line']} {L['phi']:.4f} ± {L['se']:.4f}" for L in (t["lines"] or []))
            print(f"map: round {r['round']} sigma {t['sigma']:g} mu {t['mu']:g}: {se or 'coarse start'}"
                  f"{' (done)' if t['done'] else ''}", file=sys.stderr)
        if r["stop"]:
            print(f"map: stop after round {k}: {r['stop']['message']}", file=sys.stderr)
    if _snakemake(args, extra, "all").returncode != 0:
        return 1
    return 0
