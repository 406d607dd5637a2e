# Configuration, the grid and the path helpers shared by every stage. The logic lives in
# the jammap package (workflow/scripts/jammap); this file binds it to the config.
import json
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.join(workflow.basedir, "scripts"))
from jammap import config as jm_config, grid as jm_grid, jamsim as jm_jamsim, mapping, paths as jm_paths  # noqa: E402
from jammap import provenance as jm_provenance, summaries as jm_summaries  # noqa: E402
from jammap.paths import canon  # noqa: E402
from jammap.scenes import prepare_scene, run_scene, scene_text  # noqa: E402
from snakemake.utils import Paramspace  # noqa: E402

REPO = os.path.abspath(os.path.join(workflow.basedir, ".."))
SCRIPTS = os.path.join(workflow.basedir, "scripts")
# a mapping config (map:) or a grid config (grid:); the mapping's own checks before and
# after the schema (jammap.mapping: a map key on a grid config, budget vs coarse start, ...)
if mapping.check_shape(config):
    raise WorkflowError("invalid config: " + mapping.check_shape(config))
jm_config.load(config, os.path.join(workflow.basedir, "schemas", "config.schema.yaml"))
MAPPING = "map" in config
if MAPPING and mapping.check_values(config):
    raise WorkflowError("invalid config: " + mapping.check_values(config))
OUT = config["results"]
# committed results come from committed code (jammap.provenance.dirty_refusal)
_refusal = jm_provenance.dirty_refusal(OUT, REPO, config["allow_dirty"])
if _refusal:
    raise WorkflowError(_refusal)
FID = config["fidelity"]
LAYOUT = jm_paths.Layout(OUT, jm_grid.NAMES, jm_grid.PACKING_NAMES)
WORK = LAYOUT.work
RUN_PATTERN = LAYOUT.run_levels
PACKING = LAYOUT.packing
LINE_LEVELS = jm_paths.levels(jm_grid.LINE_NAMES)  # one phase line and its fits per (sigma, mu)
# the config that shapes the results, for the tables' provenance
SHAPING = jm_config.shaping(config)


def _tool(name, sub):
    build = config["build_dir"]
    build = build if os.path.isabs(build) else os.path.join(REPO, build)
    return os.path.join(build, sub, name)


JAMSIM = _tool("jamsim", "engine")
JAMANA = _tool("jamana", "analysis")

# The grid: a Paramspace over a table of canonical strings, one row per run. RUN_SETS[i]
# is the directory level {fid} of row i: the fidelity, or FID-tT for a mapping's run
# extended to t_max = T (jammap.mapping.run_set).
if MAPPING:
    # The points of the recorded rounds (round 0 alone, in memory, before it is recorded):
    # every run, and the effective ones (an extended run supersedes its shorter self).
    MAP_ROUNDS = mapping.planned_rounds(config, WORK)
    ALL_RUNS, _effective = mapping.runs_of(config, MAP_ROUNDS)
    EFFECTIVE = sorted(_effective, key=lambda r: (float(r[3]), float(r[2]), float(r[1]), int(r[4])))
    SEEDS = sorted({int(r[4]) for r in ALL_RUNS})
    GRID = pd.DataFrame([r[1:] for r in EFFECTIVE], columns=jm_grid.NAMES, dtype=str)
    RUN_SETS = [r[0] for r in EFFECTIVE]
    PACKINGS = pd.DataFrame(sorted({(r[1], r[4]) for r in ALL_RUNS}, key=lambda p: (float(p[0]), int(p[1]))),
                            columns=jm_grid.PACKING_NAMES, dtype=str)
    # Summarised runs: the run file is gone but its compact summaries are there (a mapping
    # restored on another machine, jammap.summaries). They are not made again: no rule
    # asks for their run file or for an output of `simulate`; the tables read the
    # summaries. Their packings likewise, unless a run still to be made needs one.
    SUMMARISED_RUNS = {r for r in ALL_RUNS if jm_summaries.summarised_run(WORK, r)}
    _to_make = {(r[1], r[4]) for r in ALL_RUNS
                if r not in SUMMARISED_RUNS and not os.path.exists(jm_summaries.run_file(WORK, r))}
    SUMMARISED_PACKINGS = {p for p in zip(PACKINGS["phi"], PACKINGS["seed"])
                           if p not in _to_make and jm_summaries.summarised_packing(WORK, FID, *p)}
    # the repro sample is drawn from the runs at the config's t_max that have their run file
    RUNS = Paramspace(GRID[[s == FID and r not in SUMMARISED_RUNS for s, r in zip(RUN_SETS, EFFECTIVE)]]
                      .reset_index(drop=True), param_sep="~")
else:
    SEEDS = jm_grid.seeds(config["grid"]["seeds"])
    GRID = jm_grid.grid_table(config["grid"])
    RUNS = Paramspace(GRID, param_sep="~")
    RUN_SETS = [FID] * len(GRID)
    # One packing per (phi, seed), shared by every sigma and mu of the same fidelity.
    PACKINGS = GRID[jm_grid.PACKING_NAMES].drop_duplicates()
    SUMMARISED_RUNS, SUMMARISED_PACKINGS = set(), set()  # a grid sweep makes every run
    if config.get("experiments"):
        # ... but an experiments config's runs may be summarised (restored on another
        # machine, jammap.experiment_summaries): its constant-sigma runs (the force network)
        # and packings here, its rotate and cycle runs in experiments.smk
        from jammap import experiment_summaries as jm_expsum

        EXP_PLAN = jm_expsum.Plan(config, WORK)
        EXP_SUMMARISED, SUMMARISED_PACKINGS, EXP_SUMMARISED_THRESHOLDS = EXP_PLAN.status()
        SUMMARISED_RUNS = {(FID,) + tuple(jm_paths.params_of(key)[n] for n in jm_grid.NAMES)
                           for kind, key in EXP_SUMMARISED if kind == "runs"}
LINES = GRID[jm_grid.LINE_NAMES].drop_duplicates()
# (set, phi, sigma, mu, seed) of every row of GRID, in run_files order
EFFECTIVE_KEYS = [(s,) + tuple(r) for s, r in zip(RUN_SETS, GRID[jm_grid.NAMES].itertuples(index=False))]
# batch.seeds = K > 1: K seeds of one (phi, sigma, mu) in one jamsim process.
BATCH = config["batch"]["seeds"]
SEED_CHUNKS = jm_grid.seed_chunks(SEEDS, BATCH)
CHUNK_OF_SEED = {seed: chunk for chunk in SEED_CHUNKS for seed in chunk.split("_")}
if os.environ.get("JAMMAP_PRINT_CONFIG"):  # the mapping driver reads the effective config
    print("MAPCONFIG " + json.dumps(dict(config, _jamana=JAMANA)))

NUM = jm_paths.NUM
workflow.global_wildcard_constraints(**jm_grid.wildcard_constraints())
wildcard_constraints:
    seeds=r"[0-9]+(_[0-9]+)*", fid=r"(draft|standard|paper)(-t[0-9]+(\.[0-9]+)?)?", law=r"jam_time|residual_strain_log|residual_strain"


def run_files(kind, ext):
    """One file per (effective) run: WORK/KIND/SET/phi~…/seed~….EXT (SET: RUN_SETS)."""
    return [LAYOUT.per_run(kind, ext).format(fid=run_set, **dict(r._asdict()))
            for run_set, r in zip(RUN_SETS, GRID.itertuples(index=False))]


def run_key(w):
    """(set, phi, sigma, mu, seed) of a run's wildcards, as in ALL_RUNS."""
    return (w.fid, w.phi, w.sigma, w.mu, w.seed)


def run_file_unless_summarised(w):
    """A per-run rule's input: the run file, or nothing for a summarised run (its output
    is there and stays; asking for the run file would make the run again)."""
    return [] if run_key(w) in SUMMARISED_RUNS else LAYOUT.run.format(**dict(w.items()))


def present_runs(kind, ext):
    """run_files of the runs that are not summarised: a rule's inputs (for the DAG)."""
    return [f for f, r in zip(run_files(kind, ext), EFFECTIVE_KEYS) if r not in SUMMARISED_RUNS]


base_fid = mapping.base_fid


def t_max_of(fid):
    """t_max of a run set: the config's, or T for FID-tT (a mapping's extended run)."""
    return float(fid.split("-t")[1]) if "-t" in fid else float(config["t_max"])


def packing_of_run(w):
    """The packing a run starts from: its fidelity's, shared by every t_max."""
    return PACKING.format(**dict(w.items(), fid=base_fid(w.fid)))


def check_run_set(fid):
    """A run set must be the config's fidelity, or FID-tT (canonical T) in a mapping. Any
    canonical point is accepted: a mapping's points are not on a config grid."""
    if base_fid(fid) != FID or ("-t" in fid and (not MAPPING or mapping.canon(t_max_of(fid)) != fid.split("-t")[1])):
        raise WorkflowError(f"{fid}: not a run set of this config (expected {FID}"
                            f"{' or ' + FID + '-tT, an extended run' if MAPPING else ''})")


def extended_run_scene(config, point):
    """run_scene at the run set's t_max."""
    check_run_set(point.get("fid", FID))
    return run_scene(dict(config, t_max=t_max_of(point.get("fid", FID))), point)


PACKING_FILES = expand(PACKING, zip, fid=[FID] * len(PACKINGS), **{k: list(PACKINGS[k]) for k in PACKINGS})
PACKING_KEYS = list(zip(PACKINGS["phi"], PACKINGS["seed"]))  # (phi, seed) of each of PACKING_FILES


def scene_param(build, names):
    """A rule's scene param: the scene of the wildcards' point, after refusing a path whose
    numbers are not canonical."""
    def param(w):
        jm_paths.check_canonical(w, names)
        return scene_text(build(config, dict(w.items())))
    return param


# Let jamsim validate one scene of the grid at load time, so that a bad value under
# `scene:` fails with jamsim's message before any job runs.
if jm_jamsim.built(JAMSIM):
    try:
        jm_jamsim.check(JAMSIM, run_scene(config, GRID.iloc[0]))
    except jm_jamsim.SceneError as e:
        raise WorkflowError(f"invalid config: scene.{e} (jamsim check)")
else:
    logger.warning(f"jammap: {JAMSIM} not built yet; scene values are checked when jobs run")


# Measured single-core cost per simulated tau (docs/workflow.md), with a 3x margin below.
SECONDS_PER_TAU = {"draft": 0.17, "standard": 1.5, "paper": 5.0}


def run_minutes(runs=1, t_max=config["t_max"]):
    """Minutes of a job of `runs` runs of t_max (SLURM's --time)."""
    if "runtime" in config["resources"]:
        return runs * config["resources"]["runtime"]
    return int(3 * SECONDS_PER_TAU[FID] * t_max * runs / 60) + 5


# jamsim's CPU seconds (getrusage of the process, workflow/scripts/jammap/cost.py)
COST = f"PYTHONPATH={SCRIPTS} /usr/bin/python3 -m jammap.cost"
PACKING_COST = f"{WORK}/cost/packings/{{fid}}/{LAYOUT.packing_levels}.json"
PACKING_COST_FILES = expand(PACKING_COST, zip, fid=[FID] * len(PACKINGS), **{k: list(PACKINGS[k]) for k in PACKINGS})
# a mapping's runs superseded by an extension (their CPU stays in the totals)
SUPERSEDED = [r for r in ALL_RUNS if r not in EFFECTIVE] if MAPPING else []
RUN_COST = LAYOUT.per_run("cost/runs", "json")


def flags(section):
    return " ".join(f"--{k} {v}" for k, v in sorted(config[section].items()))
