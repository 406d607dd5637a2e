"""The line-level accuracy study (docs/accuracy.md, "What accuracy costs at the level of the
lines"): each setting of config/accuracy-lines.yaml is an ordinary mapping (its own config,
written by `configs`, run by workflow/scripts/map.py); this module writes those configs,
keeps a per-run ledger (CPU seconds, particle-steps, simulated time) that survives the run
files, classifies the reference's runs at shorter t_max (`classify --until`), and reads
every setting's lines with `jamana propose` on its finished runs.

Everything it reads of a run after the run is done is in small JSON files under the
setting's work directory (classify/, cost/, ledger/, replay/), so the tables can be made
again on a machine that has only the committed summaries."""
import copy
import glob
import json
import math
import os
import subprocess

import yaml

from jammap import cost as cost_module
from jammap import mapping
from jammap.paths import canon

LINES = ("phi_j1", "phi_j2", "phi_j3")
KNOBS = ("k_n", "dt_over_tc", "box", "scene")
FIDELITIES = ("draft", "standard", "paper")
PAPER_K_N, PAPER_GAMMA_N = 2.0e5, 50.0  # the paper preset (docs/scene.md, Fidelity presets)


class StudyError(Exception):
    """A bad study config: the message names the key."""


# --- the study config ----------------------------------------------------------------
def _number(value, where, positive=True):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (positive and value <= 0):
        raise StudyError(f"{where}: expected a number > 0, got {value!r}")
    return float(value)


def load(path):
    try:
        with open(path) as f:
            study = yaml.safe_load(f)
    except OSError as e:
        raise StudyError(f"{path}: cannot read ({e.strerror})")
    except yaml.YAMLError as e:
        raise StudyError(f"{path}: not YAML ({str(e).splitlines()[0]})")
    if not isinstance(study, dict):
        raise StudyError(f"{path}: expected a mapping of keys, got {type(study).__name__}")
    for key in ("name", "results", "tables", "reference", "t_max", "map", "settings"):
        if key not in study:
            raise StudyError(f"{key}: required key missing in {path}")
    allowed = {"name", "engine", "build_dir", "results", "tables", "reference", "t_max", "t_max_replay", "map", "scene", "settings"}
    for key in study:
        if key not in allowed:
            raise StudyError(f"{key}: unknown key (expected one of {', '.join(sorted(allowed))})")
    if "engine" in study and not isinstance(study["engine"], str):
        raise StudyError(f"engine: expected a git revision as a string (quote it), got {study['engine']!r}")
    _number(study["t_max"], "t_max")
    for i, t in enumerate(study.get("t_max_replay", [])):
        if _number(t, f"t_max_replay[{i}]") >= float(study["t_max"]):
            raise StudyError(f"t_max_replay[{i}]: expected a value below t_max = {study['t_max']:g}, got {t:g}")
    if not isinstance(study["settings"], dict) or not study["settings"]:
        raise StudyError("settings: expected a mapping of setting names to {fidelity, knobs}")
    for name, s in study["settings"].items():
        where = f"settings.{name}"
        if not isinstance(s, dict):
            raise StudyError(f"{where}: expected a mapping like {{fidelity: paper, k_n: 2.0e4}}, got {s!r}")
        if s.get("fidelity") not in FIDELITIES:
            raise StudyError(f"{where}.fidelity: expected one of {', '.join(FIDELITIES)}, got {s.get('fidelity')!r}")
        for k in s:
            if k != "fidelity" and k not in KNOBS:
                raise StudyError(f"{where}.{k}: unknown knob (expected one of {', '.join(KNOBS)})")
        if "k_n" in s:
            _number(s["k_n"], f"{where}.k_n")
        if "dt_over_tc" in s:
            _number(s["dt_over_tc"], f"{where}.dt_over_tc")
        if "box" in s and (not isinstance(s["box"], list) or len(s["box"]) != 3):
            raise StudyError(f"{where}.box: expected [l_x, l_y, l_z], got {s['box']!r}")
    if study["reference"] not in study["settings"]:
        raise StudyError(f"reference: expected one of the settings ({', '.join(study['settings'])}), "
                         f"got {study['reference']!r}")
    return study


def check_engine(study, jamsim):
    """A study's runs come from one engine: the `engine` revision, if the study names one,
    must be the build's (jamsim --version: "jamsim 0.1.0 (REVISION)")."""
    want = study.get("engine")
    if not want:
        return
    try:
        version = subprocess.run([jamsim, "--version"], text=True, capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        raise StudyError(f"engine: expected a jamsim built from {want} at {jamsim}, found none "
                         f"(build it from that commit, docs/accuracy.md)")
    rev = version.rsplit("(", 1)[-1].rstrip(")")
    if not (rev.startswith(str(want)) or str(want).startswith(rev)) or rev.endswith("-dirty"):
        raise StudyError(f"engine: expected jamsim built from {want}, got {version} at {jamsim} "
                         f"(build it from that commit, docs/accuracy.md)")


def _merge(base, extra):
    out = copy.deepcopy(base)
    for k, v in extra.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def scene_of(study, name):
    """The explicit scene values of a setting: the study's, then its knobs."""
    s = study["settings"][name]
    scene = copy.deepcopy(study.get("scene", {}))
    if "k_n" in s:  # gamma_n with sqrt(k_n): the restitution of the paper preset is kept
        k_n = float(s["k_n"])
        scene = _merge(scene, {"contact": {"k_n": k_n, "gamma_n": PAPER_GAMMA_N * math.sqrt(k_n / PAPER_K_N)}})
    if "dt_over_tc" in s:
        scene = _merge(scene, {"integration": {"dt_over_tc": float(s["dt_over_tc"])}})
    if "box" in s:
        scene = _merge(scene, {"system": {"box": list(s["box"])}})
    return _merge(scene, s.get("scene", {}))


def setting_dir(study, name):
    return os.path.join(study["results"], name)


def summaries_dir(study):
    """Where `save` puts the compact set to commit (the work directories are not committed)."""
    return os.path.join(study["results"], "summaries")


def config_path(study, name):
    return os.path.join(study["results"], "configs", f"{name}.yaml")


def mapping_config(study, name):
    return {"name": f"{study['name']}-{name}", "results": setting_dir(study, name),
            "fidelity": study["settings"][name]["fidelity"], "t_max": study["t_max"],
            "map": copy.deepcopy(study["map"]), "scene": scene_of(study, name),
            "repro": {"sample": 1, "seed": 0}, **({"build_dir": study["build_dir"]} if "build_dir" in study else {})}


def write_configs(study):
    paths = {}
    for name in study["settings"]:
        path = config_path(study, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        text = (f"# written by workflow/scripts/accuracy_lines.py from the study config ({study['name']}),\n"
                f"# setting {name}; run with workflow/scripts/map.py --configfile {path}\n"
                + yaml.safe_dump(mapping_config(study, name), sort_keys=False))
        if not os.path.exists(path) or open(path).read() != text:
            with open(path, "w") as f:
                f.write(text)
        paths[name] = path
    return paths


# --- the runs of a setting -----------------------------------------------------------
def work_of(study, name):
    return os.path.join(setting_dir(study, name), "work")


def finished_runs(study, name):
    """The effective runs of the setting's recorded rounds that have a classification."""
    cfg = mapping_config(study, name)
    work = work_of(study, name)
    rounds = mapping.read_rounds(work)
    if not rounds:
        return []
    _, effective = mapping.runs_of(cfg, rounds)
    return [r for r in effective if os.path.exists(os.path.join(work, "classify", mapping.run_pattern(r) + ".json"))]


def ledger_path(work, run):
    return os.path.join(work, "ledger", mapping.run_pattern(run) + ".json")


def write_ledger(study, name):
    """One JSON per finished run: CPU seconds (getrusage), particle-steps, simulated time.
    Written from the run file while it exists; kept when it is gone. Returns how many new."""
    import h5py  # only here: the tables read the ledger alone

    work = work_of(study, name)
    new = 0
    for run in finished_runs(study, name):
        path = ledger_path(work, run)
        if os.path.exists(path):
            continue
        h5 = os.path.join(work, "runs", mapping.run_pattern(run) + ".h5")
        cost = os.path.join(work, "cost", "runs", mapping.run_pattern(run) + ".json")
        if not (os.path.exists(h5) and os.path.exists(cost)):
            continue
        with h5py.File(h5, "r") as f:
            summary = json.loads(f["/jammap"].attrs["summary"])
            creator = f["/h5md/creator"].attrs["version"]
            plates = sum(len(f[f"/particles/{p}/id"]) for p in ("bottom_plate", "top_plate") if f"/particles/{p}" in f)
        particles = int(summary["grains"]) + plates
        cost_module.atomic_json(path, {
            "cpu_seconds": cost_module.cpu_seconds(cost), "steps": int(summary["steps"]),
            "particles": particles, "particle_steps": particles * int(summary["steps"]),
            "time": float(summary["time"]), "dt": float(summary["dt"]),
            "counted": "grains + plate spheres, as jamsim's particle_steps_per_second",
            "jamsim": creator.decode() if isinstance(creator, bytes) else str(creator)})
        new += 1
    return new + write_packing_ledger(study, name)


def write_packing_ledger(study, name):
    """One JSON per packing of a finished run: its CPU seconds and particle-steps (grow +
    relax time / dt), so the quiet-machine CPU can be estimated without the packing file."""
    from jammap import accuracy_lines_calibrate as calibration

    work = work_of(study, name)
    fid = study["settings"][name]["fidelity"]
    runs = finished_runs(study, name)
    dts = [cost_module.load(ledger_path(work, r))["dt"] for r in runs if os.path.exists(ledger_path(work, r))]
    new = 0
    for phi, seed in sorted({(r[1], r[4]) for r in runs}):
        path = calibration.packing_ledger_path(work, fid, phi, seed)
        h5 = os.path.join(work, "packings", fid, f"phi~{phi}", f"seed~{seed}.h5")
        cost = os.path.join(work, "cost", "packings", fid, f"phi~{phi}", f"seed~{seed}.json")
        if os.path.exists(path) or not dts or not (os.path.exists(h5) and os.path.exists(cost)):
            continue
        ps, steps, particles = calibration.packing_steps(h5, float(dts[0]))
        cost_module.atomic_json(path, {"cpu_seconds": cost_module.cpu_seconds(cost), "particle_steps": ps,
                                       "steps": steps, "particles": particles,
                                       "counted": "(grow + relax time) / dt steps of grains + plate spheres"})
        new += 1
    return new


def packing_cpu(study, name, runs):
    work = work_of(study, name)
    fid = study["settings"][name]["fidelity"]
    total = 0.0
    for phi, seed in sorted({(r[1], r[4]) for r in runs}):
        p = os.path.join(work, "cost", "packings", fid, f"phi~{phi}", f"seed~{seed}.json")
        if os.path.exists(p):
            total += cost_module.cpu_seconds(p)
    return total


# --- t_max replays -------------------------------------------------------------------
def replay_path(work, run, t):
    return os.path.join(work, "replay", f"t~{canon(float(t))}", mapping.run_pattern(run) + ".json")


def write_replays(study, jamana):
    """The reference's runs classified as if they had ended at each t_max_replay."""
    name = study["reference"]
    work = work_of(study, name)
    new = 0
    for t in study.get("t_max_replay", []):
        for run in finished_runs(study, name):
            out = replay_path(work, run, t)
            h5 = os.path.join(work, "runs", mapping.run_pattern(run) + ".h5")
            if os.path.exists(out) or not os.path.exists(h5):
                continue
            os.makedirs(os.path.dirname(out), exist_ok=True)
            p = subprocess.run([jamana, "classify", h5, "--until", f"{float(t):g}", "-o", out],
                               text=True, capture_output=True)
            if p.returncode != 0:
                raise RuntimeError(f"jamana classify --until {t:g} {h5}: {(p.stderr or p.stdout).strip()}")
            new += 1
    return new


# --- lines ---------------------------------------------------------------------------
def lines_of(study, jamana, target, classify_files, t_max, scratch):
    """jamana propose's posterior lines {line: (mean, sd)} of one target on these classifications."""
    os.makedirs(scratch, exist_ok=True)
    listing = os.path.join(scratch, "runs.txt")
    with open(listing, "w") as f:
        f.write("".join(p + "\n" for p in classify_files))
    m = study["map"]
    plan = {"targets": [{"sigma": target["sigma"], "mu": target["mu"], "phi": list(target["phi"]),
                         "precision": m["precision"]}],
            "batch": m["batch"], "phi_step": m["phi_step"], "first_seed": m.get("first_seed", 1),
            "t_max": float(t_max)}
    plan_path = os.path.join(scratch, "plan.json")
    cost_module.atomic_json(plan_path, plan)
    answer_path = os.path.join(scratch, "lines.json")
    p = subprocess.run([jamana, "propose", "--plan", plan_path, "--list", listing, "-o", answer_path],
                       text=True, capture_output=True)
    if p.returncode != 0:
        raise RuntimeError(f"jamana propose ({scratch}): {(p.stderr or p.stdout).strip()}")
    with open(answer_path) as f:
        answer = json.load(f)
    return {L["line"]: (float(L["phi"]), float(L["se"])) for L in answer.get("lines", [])}


def _mine(runs, sigma, mu):
    return [r for r in runs if float(r[2]) == sigma and float(r[3]) == mu]


def setting_rows(study, jamana, name, t_max=None):
    """Rows (one per target and line) of one setting, or of the reference replayed at t_max."""
    from jammap import accuracy_lines_calibrate as calibration

    work = work_of(study, name)
    runs = finished_runs(study, name)
    cal = ((calibration.load(study) or {}).get("settings", {})).get(name)
    if t_max is None:
        files = {r: os.path.join(work, "classify", mapping.run_pattern(r) + ".json") for r in runs}
        label, t = name, float(study["t_max"])
    else:
        files = {r: replay_path(work, r, t_max) for r in runs}
        label, t = f"{name}-t{canon(float(t_max))}", float(t_max)
    missing = [r for r, p in files.items() if not os.path.exists(p)]
    runs = [r for r in runs if r not in missing]
    rows = []
    for target in study["map"]["targets"]:
        sigma, mu = float(target["sigma"]), float(target["mu"])
        mine = _mine(runs, sigma, mu)
        if not mine:
            continue
        scratch = os.path.join(study["results"], "lines", label, f"sigma~{canon(sigma)}", f"mu~{canon(mu)}")
        by_line = lines_of(study, jamana, target, [os.path.abspath(files[r]) for r in mine], t, scratch)
        cpu, steps, known, builds = 0.0, 0, 0, set()
        quiet = 0.0 if cal is not None else float("nan")
        for r in mine:
            lp = ledger_path(work, r)
            if not os.path.exists(lp):
                continue
            L = cost_module.load(lp)
            fraction = 1.0 if t_max is None else min(1.0, float(t_max) / L["time"])
            cpu += L["cpu_seconds"] * fraction
            ps = int(round(L["steps"] * fraction)) * L["particles"]
            steps += ps
            if cal is not None:
                quiet += 1e-9 * ps * calibration.run_rate(cal, float(r[1]))
            known += 1
            builds.add(L.get("jamsim", "unknown"))
        cpu += packing_cpu(study, name, mine)
        fid = study["settings"][name]["fidelity"]
        for phi, seed in sorted({(r[1], r[4]) for r in mine}):
            pl = calibration.packing_ledger_path(work, fid, phi, seed)
            if os.path.exists(pl):
                P = cost_module.load(pl)
                steps += int(P["particle_steps"])
                if cal is not None:
                    quiet += 1e-9 * P["particle_steps"] * calibration.prepare_rate(cal)
            elif cal is not None:
                quiet = float("nan")  # a packing without its particle-steps: no quiet estimate
        for line in LINES:
            if line not in by_line:
                continue
            phi, se = by_line[line]
            rows.append({"setting": label, "sigma": sigma, "mu": mu, "line": line, "phi": phi, "se": se,
                         "runs": len(mine), "runs_costed": known, "cpu_loaded_seconds": cpu,
                         "cpu_quiet_seconds": quiet,
                         "quiet_rate_spread": calibration.spread(cal) if cal is not None else float("nan"),
                         "particle_steps": steps, "t_max": t, "jamsim": ", ".join(sorted(builds)),
                         "cpu_measure": "getrusage" if t_max is None else "getrusage x simulated-time fraction"})
    return rows
