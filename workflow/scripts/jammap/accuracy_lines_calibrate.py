"""Quiet-machine CPU for the line-level accuracy study (docs/accuracy.md, "What accuracy costs
at the level of the lines", item "cost is CPU time on a quiet machine").

The study's runs share the cores with other work for hours, so their getrusage CPU is
inflated by an unknown, time-varying factor (cache and memory-bandwidth contention, SMT).
Their particle-steps are exact. `calibrate` measures, on a quiet machine and with the
study's own engine, the CPU per particle-step of each setting on a few of its own states:
short runs (stop.t_max = T, no early stop) from the packings of the setting's finished runs
at low, middle and high phi, plus full prepares of a few of its packings, each repeated.
The quiet CPU of a setting is then

    sum over its runs       particle_steps(run)     x rate_run(setting, phi of the run)
  + sum over its packings   particle_steps(packing) x rate_prepare(setting)

with rate_run interpolated linearly in phi between the calibration states (clamped at the
ends). The calibration is a small JSON committed beside the study's summaries; the tables
read it, so a fresh clone makes the same tables."""
import json
import os
import shutil
import statistics
import subprocess
import tempfile

from jammap import accuracy_lines as al
from jammap import cost as cost_module
from jammap import mapping

QUIET_LOAD = 1.5   # 1-minute load average (the measurement itself counts ~1) above which it is flagged "not quiet"


def path_of(study):
    return os.path.join(study["results"], "calibration", "calibration.json")


def load(study):
    p = path_of(study)
    if not os.path.exists(p):
        return None
    with open(p) as f:
        return json.load(f)


# --- what a calibration measures -------------------------------------------------------
def _states(study, name, count):
    """(phi, seed) of `count` finished runs spread over the setting's phi range (low, middle,
    high), the lowest seed at each."""
    runs = al.finished_runs(study, name)
    phis = sorted({float(r[1]) for r in runs})
    if not phis:
        return []
    picks = []
    for q in ([0.5] if count == 1 else [i / (count - 1) for i in range(count)]):
        phi = phis[round(q * (len(phis) - 1))]
        seed = min(int(r[4]) for r in runs if float(r[1]) == phi)
        if (phi, seed) not in picks:
            picks.append((phi, seed))
    # one run per state (with several targets a (phi, seed) has a run at each sigma: the first)
    return [next((r, phi, seed) for r in runs if float(r[1]) == phi and int(r[4]) == seed) for phi, seed in picks]


def _particles(h5):
    import h5py

    with h5py.File(h5, "r") as f:
        summary = json.loads(f["/jammap"].attrs["summary"])
        plates = sum(len(f[f"/particles/{p}/id"]) for p in ("bottom_plate", "top_plate") if f"/particles/{p}" in f)
    return summary, int(summary["grains"]) + plates


def packing_steps(packing_h5, dt):
    """Particle-steps of a prepare: (grow + relax time) / dt steps of grains + plate spheres."""
    summary, particles = _particles(packing_h5)
    steps = int(round((float(summary.get("grow_time", 0.0)) + float(summary.get("relax_time", 0.0))) / dt))
    return steps * particles, steps, particles


def _measure(command):
    load_before = os.getloadavg()[0]
    rc, cost = cost_module.measure(command)
    if rc != 0:
        raise RuntimeError(f"{' '.join(command)}: exit {rc}")
    return cost["cpu_seconds"], max(load_before, os.getloadavg()[0])


def _pinned(command):
    return (["taskset", "-c", "0"] + command) if shutil.which("taskset") else command


def calibrate_setting(study, jamsim, name, t_cal, reps, states, log):
    work = al.work_of(study, name)
    fid = study["settings"][name]["fidelity"]
    out = {"runs": [], "prepares": []}
    with tempfile.TemporaryDirectory(prefix="jammap-calibrate-") as scratch:
        for run, phi, seed in _states(study, name, states):
            pattern = mapping.run_pattern(run)
            with open(os.path.join(work, "scenes", pattern, "run.json")) as f:
                scene = json.load(f)
            scene["stop"] = {"t_max": float(t_cal), "early": False}
            scene_path = os.path.join(scratch, "run.json")
            with open(scene_path, "w") as f:
                json.dump(scene, f)
            packing = os.path.join(work, "packings", fid, f"phi~{run[1]}", f"seed~{run[4]}.h5")
            cpus, loads, ps = [], [], None
            for _ in range(reps):
                h5 = os.path.join(scratch, "run.h5")
                cpu, load_avg = _measure(_pinned([jamsim, "run", scene_path, "--from", packing, "--threads", "1",
                                                  "-o", h5]))
                summary, particles = _particles(h5)
                ps = int(summary["steps"]) * particles
                cpus.append(cpu)
                loads.append(load_avg)
            out["runs"].append({"phi": phi, "seed": seed, "t_max": float(t_cal), "particle_steps": ps,
                                "cpu_seconds": cpus, "load_average": loads,
                                "ns_per_particle_step": 1e9 * statistics.median(cpus) / ps})
            log(f"{name}: run phi {phi:g}: {1e9 * statistics.median(cpus) / ps:.1f} ns/particle-step "
                f"({', '.join(f'{c:.2f}' for c in cpus)} s, load {max(loads):.2f})")
        dt = _run_dt(work, study, name)
        for run, phi, seed in _states(study, name, 1):
            pattern = f"{fid}/phi~{run[1]}/seed~{run[4]}"
            prepare = os.path.join(work, "scenes", pattern, "prepare.json")
            cpus, loads = [], []
            for _ in range(reps):
                h5 = os.path.join(scratch, "packing.h5")
                cpu, load_avg = _measure(_pinned([jamsim, "prepare", prepare, "--threads", "1", "-o", h5]))
                ps, _, _ = packing_steps(h5, dt)
                cpus.append(cpu)
                loads.append(load_avg)
            out["prepares"].append({"phi": phi, "seed": seed, "particle_steps": ps, "cpu_seconds": cpus,
                                    "load_average": loads, "ns_per_particle_step": 1e9 * statistics.median(cpus) / ps})
            log(f"{name}: prepare phi {phi:g}: {1e9 * statistics.median(cpus) / ps:.1f} ns/particle-step "
                f"({', '.join(f'{c:.2f}' for c in cpus)} s, load {max(loads):.2f})")
    return out


def _run_dt(work, study, name):
    for run in al.finished_runs(study, name):
        lp = al.ledger_path(work, run)
        if os.path.exists(lp):
            return float(cost_module.load(lp)["dt"])
    raise RuntimeError(f"{name}: no ledgered run to take dt from (run `summarise` first)")


def calibrate(study, jamsim, names, t_cal, reps, states, log):
    """Measure and write the calibration (merged into an existing one, setting by setting)."""
    previous = load(study) or {}
    settings = dict(previous.get("settings", {}))
    cpu_model = _cpu_model()
    for name in names:
        settings[name] = calibrate_setting(study, jamsim, name, t_cal, reps, states, log)
        settings[name].update({"cpu": cpu_model, "jamsim": _version(jamsim)})
    loads = [x for s in settings.values() for kind in ("runs", "prepares") for m in s[kind] for x in m["load_average"]]
    cal = {"what": "CPU per particle-step of each setting on a quiet machine (jammap/accuracy_lines_calibrate.py)",
           "engine": study.get("engine"), "quiet_load_limit": QUIET_LOAD,
           "quiet": all(x <= QUIET_LOAD + 0.0 for x in loads) if loads else None,
           "measure": "getrusage (os.wait4) of one single-threaded jamsim process pinned to core 0; "
                      "median over the repetitions",
           "settings": settings}
    cost_module.atomic_json(path_of(study), cal)
    return cal


def _version(jamsim):
    p = subprocess.run([jamsim, "--version"], text=True, capture_output=True)
    return p.stdout.strip()


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


# --- what the tables use ---------------------------------------------------------------
def run_rate(cal_setting, phi):
    """ns per particle-step of a run at phi: linear between the calibration states, clamped."""
    pts = sorted((m["phi"], m["ns_per_particle_step"]) for m in cal_setting["runs"])
    if phi <= pts[0][0]:
        return pts[0][1]
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if phi <= x1:
            return y0 + (y1 - y0) * (phi - x0) / (x1 - x0) if x1 > x0 else y1
    return pts[-1][1]


def prepare_rate(cal_setting):
    return statistics.median(m["ns_per_particle_step"] for m in cal_setting["prepares"])


def spread(cal_setting):
    """max/min - 1 of the run rates over the calibration states: how much the phi weighting can matter."""
    rates = [m["ns_per_particle_step"] for m in cal_setting["runs"]]
    return max(rates) / min(rates) - 1 if rates else float("nan")


def packing_ledger_path(work, fid, phi, seed):
    return os.path.join(work, "ledger", "packings", fid, f"phi~{phi}", f"seed~{seed}.json")
