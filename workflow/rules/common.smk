# Configuration, the grid and the path helpers shared by every stage. The logic lives in
# the jammap package (workflow/scripts/jammap); this file binds it to the config.
import os
import sys

sys.path.insert(0, os.path.join(workflow.basedir, "scripts"))
from jammap import config as jm_config, grid as jm_grid, jamsim as jm_jamsim, paths as jm_paths  # noqa: E402
from jammap.paths import canon  # noqa: E402
from jammap.scenes import prepare_scene, run_scene, scene_text  # noqa: E402
from snakemake.utils import Paramspace  # noqa: E402

REPO = os.path.abspath(os.path.join(workflow.basedir, ".."))
jm_config.load(config, os.path.join(workflow.basedir, "schemas", "config.schema.yaml"))
OUT = config["results"]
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

# The grid: a Paramspace over a table of canonical strings, one row per run.
SEEDS = jm_grid.seeds(config["grid"]["seeds"])
GRID = jm_grid.grid_table(config["grid"])
RUNS = Paramspace(GRID, param_sep="~")
# One packing per (phi, seed), shared by every sigma and mu of the same fidelity.
PACKINGS = GRID[jm_grid.PACKING_NAMES].drop_duplicates()
LINES = GRID[jm_grid.LINE_NAMES].drop_duplicates()
# batch.seeds = K > 1: K seeds of one (phi, sigma, mu) in one jamsim process.
BATCH = config["batch"]["seeds"]
SEED_CHUNKS = jm_grid.seed_chunks(SEEDS, BATCH)
CHUNK_OF_SEED = {seed: chunk for chunk in SEED_CHUNKS for seed in chunk.split("_")}

NUM = jm_paths.NUM
workflow.global_wildcard_constraints(**jm_grid.wildcard_constraints())
wildcard_constraints:
    seeds=r"[0-9]+(_[0-9]+)*", fid=r"draft|standard|paper", law=r"jam_time|residual_strain"


def run_files(kind, ext):
    return LAYOUT.run_files(kind, ext, FID, RUNS.instance_patterns)


PACKING_FILES = expand(PACKING, zip, fid=[FID] * len(PACKINGS), **{k: list(PACKINGS[k]) for k in PACKINGS})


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
    if "runtime" in config["resources"]:
        return runs * config["resources"]["runtime"]
    return int(3 * SECONDS_PER_TAU[FID] * t_max * runs / 60) + 5


def flags(section):
    return " ".join(f"--{k} {v}" for k, v in sorted(config[section].items()))
