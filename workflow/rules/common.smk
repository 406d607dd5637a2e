# Configuration, the grid and the path helpers shared by every stage.
import hashlib
import json
import os
import random
import subprocess
import sys

import jsonschema
import pandas as pd
import yaml
from snakemake.utils import Paramspace, validate

REPO = os.path.abspath(os.path.join(workflow.basedir, ".."))
SCHEMA = os.path.join(workflow.basedir, "schemas", "config.schema.yaml")
SCRIPTS = os.path.join(workflow.basedir, "scripts")
sys.path.insert(0, SCRIPTS)
from jammap import mapping  # noqa: E402


# --- configuration ---------------------------------------------------------------
def _path_of(error):
    """JSON path of a jsonschema error, written as in jamsim's messages: grid.phi[0]."""
    out = ""
    for part in error.absolute_path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def _message(error):
    """One line naming the key: `grid.phi[1]: expected a number ..., got "a"`."""
    path = _path_of(error)
    if error.validator == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        where = path + "." if path != "(top level)" else ""
        return f"{where}{extra[0]}: unknown key (expected one of {', '.join(allowed)})"
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        where = path + "." if path != "(top level)" else ""
        return f"{where}{missing[0]}: required key missing"
    if error.validator == "minItems" and error.validator_value == 1:
        return f"{path}: expected a non-empty list (an empty grid axis gives no runs), got []"
    if error.validator == "not" and path == "scene":
        return ("scene: the grid keys (system.phi, system.seed, system.particles, contact.mu, "
                "protocol.sigma, stop.t_max, fidelity) are set by the workflow, not here")
    if path.startswith("map.") and error.validator in ("exclusiveMinimum", "minimum"):
        op = ">" if error.validator == "exclusiveMinimum" else ">="
        return f"{path}: expected a number {op} {error.validator_value}, got {json.dumps(error.instance)}"
    if path == "map.budget" and error.validator == "oneOf":
        return f"{path}: expected {{runs: N}} or {{cpu_seconds: S}}, got {json.dumps(error.instance)}"
    if error.validator == "oneOf" and error.context:
        deepest = max(error.context, key=lambda e: len(e.absolute_path))
        return _message(deepest) if len(deepest.absolute_path) > len(error.absolute_path) else \
            f"{path}: expected a list of seeds or {{first, count}}, got {json.dumps(error.instance)}"
    return f"{path}: {error.message}"


def load_config(config):
    shape = mapping.check_shape(config)
    if shape:
        raise WorkflowError("invalid config: " + shape)
    with open(SCHEMA) as f:
        schema = yaml.safe_load(f)
    errors = sorted(jsonschema.Draft7Validator(schema).iter_errors(config),
                    key=lambda e: (len(list(e.absolute_path)), str(list(e.absolute_path))))
    if errors:
        raise WorkflowError("invalid config: " + _message(errors[-1] if errors[-1].validator in
                            ("additionalProperties", "required") else errors[0]))
    validate(config, SCHEMA, set_default=True)  # fills the schema defaults
    if "map" in config:
        bad = mapping.check_values(config)
        if bad:
            raise WorkflowError("invalid config: " + bad)
    return config


load_config(config)
OUT = config["results"]
WORK = f"{OUT}/work"
FID = config["fidelity"]


def _tool(name, sub):
    build = config["build_dir"]
    build = build if os.path.isabs(build) else os.path.join(REPO, build)
    return os.path.join(build, sub, name)


JAMSIM = _tool("jamsim", "engine")
JAMANA = _tool("jamana", "analysis")


# --- canonical numbers and the grid ----------------------------------------------
def canon(x):
    """The one spelling of a number in paths: shortest round-trip form, no trailing zeros
    (0.60 -> 0.6, 1.0 -> 1, 1e-05 -> 1e-05)."""
    if isinstance(x, bool):
        raise ValueError(x)
    if isinstance(x, int):
        return str(x)
    s = repr(float(x))
    if s.endswith(".0"):
        s = s[:-2]
    return s


def _seeds(spec):
    if isinstance(spec, list):
        return spec
    first = spec.get("first", 1)
    return list(range(first, first + spec["count"]))


MAPPING = "map" in config
if MAPPING:
    # The points of the recorded rounds (round 0 alone, in memory, before the first one is
    # recorded): every run, and the effective ones (an extended run supersedes its shorter
    # self). RUN_SETS[i] is the directory level of EFFECTIVE[i]: the fidelity, or
    # FID-tT for a run extended to t_max = T.
    MAP_ROUNDS = mapping.planned_rounds(config, WORK)
    ALL_RUNS, _effective = mapping.runs_of(config, MAP_ROUNDS)
    EFFECTIVE = sorted(_effective, key=lambda r: (float(r[3]), float(r[2]), float(r[1]), int(r[4])))
    SEEDS = sorted({int(r[4]) for r in ALL_RUNS})
    GRID = pd.DataFrame([r[1:] for r in EFFECTIVE], columns=["phi", "sigma", "mu", "seed"], dtype=str)
    RUN_SETS = [r[0] for r in EFFECTIVE]
    # the repro sample is drawn from the runs at the config's t_max
    RUNS = Paramspace(GRID[[s == FID for s in RUN_SETS]].reset_index(drop=True), param_sep="~")
    ALL_PACKINGS = sorted({(r[1], r[4]) for r in ALL_RUNS}, key=lambda p: (float(p[0]), int(p[1])))
else:
    SEEDS = _seeds(config["grid"]["seeds"])
    GRID = pd.DataFrame(
        [(canon(phi), canon(sigma), canon(mu), canon(seed))
         for mu in config["grid"]["mu"] for sigma in config["grid"]["sigma"]
         for phi in config["grid"]["phi"] for seed in SEEDS],
        columns=["phi", "sigma", "mu", "seed"], dtype=str)
    RUNS = Paramspace(GRID, param_sep="~")
    RUN_SETS = [FID] * len(GRID)

# batch.seeds = K > 1: K seeds of one (phi, sigma, mu) run in one jamsim process
# (`jamsim batch`), in chunks of the seed list in config order. The chunk's seeds name
# it (seeds~1_2_3_4), so adding seeds in whole chunks leaves existing batches alone.
BATCH = config["batch"]["seeds"]
SEED_CHUNKS = ["_".join(canon(s) for s in SEEDS[k:k + BATCH]) for k in range(0, len(SEEDS), BATCH)]
CHUNK_OF_SEED = {seed: chunk for chunk in SEED_CHUNKS for seed in chunk.split("_")}
# One packing per (phi, seed), shared by every sigma and mu of the same fidelity.
PACKINGS = GRID[["phi", "seed"]].drop_duplicates()
if MAPPING:
    PACKINGS = pd.DataFrame(ALL_PACKINGS, columns=["phi", "seed"], dtype=str)
LINES = GRID[["sigma", "mu"]].drop_duplicates()

if os.environ.get("JAMMAP_PRINT_CONFIG"):  # the mapping driver reads the effective config
    print("MAPCONFIG " + json.dumps(dict(config, _jamana=JAMANA)))

NUM = r"[0-9]+(\.[0-9]+)?(e-?[0-9]+)?"
wildcard_constraints:
    phi=NUM, sigma=NUM, mu=NUM, seed=r"[0-9]+", seeds=r"[0-9]+(_[0-9]+)*",
    fid=r"(draft|standard|paper)(-t[0-9]+(\.[0-9]+)?)?",
    law=r"jam_time|residual_strain"

RUN_PATTERN = "phi~{phi}/sigma~{sigma}/mu~{mu}/seed~{seed}"


def run_files(kind, ext):
    """One file per (effective) run: WORK/KIND/SET/phi~…/sigma~…/mu~…/seed~….EXT, SET the
    fidelity (or FID-tT for a mapping's run extended to t_max = T)."""
    return [f"{WORK}/{kind}/{run_set}/phi~{r.phi}/sigma~{r.sigma}/mu~{r.mu}/seed~{r.seed}.{ext}"
            for run_set, r in zip(RUN_SETS, GRID.itertuples())]


def base_fid(fid):
    """The fidelity of a run set (draft-t200 -> draft): its packings are the fidelity's."""
    return fid.split("-t")[0]


def t_max_of(fid):
    """t_max of a run set: the config's, or T for FID-tT (a mapping's extended run)."""
    return float(fid.split("-t")[1]) if "-t" in fid else float(config["t_max"])


def packing_of(w):
    return f"{WORK}/packings/{base_fid(w.fid)}/phi~{w.phi}/seed~{w.seed}.h5"


def checked(w, *keys):
    """Refuse a path whose numbers are not in canonical form (phi~0.60 would be a second
    name for phi~0.6 and silently duplicate a run). Any canonical point is accepted: a
    mapping's points are not on a config grid. A run set must be the config's fidelity,
    and an extended one (FID-tT) only in a mapping."""
    for k in keys:
        v = w[k]
        if canon(int(v) if k == "seed" else float(v)) != v:
            raise WorkflowError(f"{k}~{v}: not the canonical spelling {canon(float(v))}")
    fid = getattr(w, "fid", FID)
    if base_fid(fid) != FID or ("-t" in fid and (not MAPPING or canon(t_max_of(fid)) != fid.split("-t")[1])):
        raise WorkflowError(f"{fid}: not a run set of this config (expected {FID}"
                            f"{' or ' + FID + '-tT for an extended run' if MAPPING else ''})")


# --- scenes ----------------------------------------------------------------------
def _merge(base, extra):
    out = dict(base)
    for k, v in extra.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def run_scene(phi, sigma, mu, seed, t_max=None):
    scene = {"fidelity": FID,
             "system": {"phi": float(phi), "seed": int(seed)},
             "contact": {"mu": float(mu)},
             "protocol": {"type": "constant", "sigma": float(sigma)},
             "stop": {"t_max": float(config["t_max"] if t_max is None else t_max)}}
    return _merge(scene, config["scene"])


def prepare_scene(phi, seed):
    """The preparation is frictionless and undriven: only system, plates, prepare,
    integration and the normal contact matter. mu and sigma are left out so that one
    packing serves them all."""
    scene = run_scene(phi, 0, 0, seed)
    del scene["protocol"]
    scene["contact"] = {k: v for k, v in scene["contact"].items() if k != "mu"}
    scene["stop"] = {}
    scene.pop("output", None)
    return scene


def scene_text(scene):
    return json.dumps(scene, sort_keys=True, separators=(",", ":"))


def _check_scenes_with_jamsim():
    """Let jamsim validate one scene of the grid at load time, so that a bad value under
    `scene:` fails with jamsim's message before any job runs."""
    if not os.access(JAMSIM, os.X_OK):
        logger.warning(f"jammap: {JAMSIM} not built yet; scene values are checked when jobs run")
        return
    row = GRID.iloc[0]
    scene = run_scene(row.phi, row.sigma, row.mu, row.seed)
    p = subprocess.run([JAMSIM, "check", "/dev/stdin"], input=scene_text(scene), text=True,
                       capture_output=True)
    if p.returncode != 0:
        message = (p.stderr or p.stdout).strip().removeprefix("jamsim: ").removeprefix("/dev/stdin: ")
        raise WorkflowError(f"invalid config: scene.{message} (jamsim check)")


_check_scenes_with_jamsim()


# --- resources -------------------------------------------------------------------
# Measured single-core cost per simulated tau (docs/workflow.md), with a 3x margin below.
SECONDS_PER_TAU = {"draft": 0.17, "standard": 1.5, "paper": 5.0}


def run_minutes(runs=1, t_max=None):
    if "runtime" in config["resources"]:
        return runs * config["resources"]["runtime"]
    return int(3 * SECONDS_PER_TAU[FID] * (t_max or config["t_max"]) * runs / 60) + 5


# jamsim's CPU seconds (getrusage of the process, workflow/scripts/jammap/cost.py)
COST = f"PYTHONPATH={SCRIPTS} /usr/bin/python3 -m jammap.cost"


def flags(section):
    return " ".join(f"--{k} {v}" for k, v in sorted(config[section].items()))


# --- the reproducibility sample --------------------------------------------------
def repro_sample():
    rows = list(RUNS.instance_patterns)
    k = min(config["repro"]["sample"], len(rows))
    return sorted(random.Random(config["repro"]["seed"]).sample(rows, k))
