#!/usr/bin/python3
"""jamsim vs LAMMPS on the sheared slab between rough plates (project issue 4).

One command, one run:

  /usr/bin/python3 bench/vs_lammps.py --jamsim build/engine/jamsim [--quick]

  a. prepares (once, cached under bench/cache/) the reference states with jamsim:
     jammed  16x16x8, phi = 0.62, sigma = 0.5, mu = 0.8, sheared until the plate stopped;
     flowing 16x16x8, phi = 0.56 (or the first of 0.55, 0.54 that flows steadily), taken
     while flowing; and exports each to a LAMMPS data file (same positions, images,
     velocities, angular velocities, plate spheres and plate velocity; the springs start
     from zero in both codes, as in tests/lammps/compare_lammps.py; tools/lammps_bridge.py);
  b. picks LAMMPS' best neighbour settings once per state (skin 0.1/0.2/0.3 x
     `neigh_modify every 1 delay 0 check yes` vs LAMMPS' defaults; cached), then runs
     jamsim and lmp alternately (A B A B) for 20000 steps at dt = 1e-4 on each state,
     `taskset -c 0`, minimal output, timed by each program's own loop timer
     (jamsim: RUN.timing.json wall_seconds of the run loop; LAMMPS: "Loop time");
  c. prints particle-steps/s per core for both codes, counting ALL particles (grains +
     plate spheres, in both codes), the median ratio of paired runs and jamsim's
     per-stage profile;
  d. measures the cost per particle-step as the box grows (l_z = 8), the peak memory per
     particle, frictionless vs frictional cost, and the 2-thread speed-up if jamsim
     accepts --threads;
  e. prints every target beside its figure with PASS/FAIL;
  f. writes bench/results.csv and its own block of bench/RESULTS.md (the rest of the page kept).

--quick: 1 repetition, 2000 steps (and shorter scaling runs). Nothing here is a timed
test: the figures are printed, never asserted.
"""
import argparse
import datetime
import hashlib
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import threading
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import lammps_bridge as lb  # noqa: E402  (the parameters, run files as arrays, the export to LAMMPS)
import marked_block  # noqa: E402  (bench/RESULTS.md: this script's block; the hand-written sections kept)
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from jammap import provenance  # noqa: E402  (the code revision the page names)

fmt = lb.fmt
K_N, GAMMA_N, DT = lb.K_N, lb.GAMMA_N, lb.DT
SIGMA = 0.5
MU = 0.8
JAMSIM_SKIN = 0.2          # jamsim's default skin (docs/scene.md); LAMMPS gets its best
BOX = [16, 16, 8]
JAMMED_PHI = 0.62
FLOWING_PHIS = (0.56, 0.55, 0.54)
FLOW_TIME = 10.0           # tau of shear before the flowing state is taken
JAM_T_MAX = 200.0          # tau; the run stops early once the plate has stopped
SCALING_SIDES_FULL = (8, 16, 32, 64, 96)
SCALING_SIDES_QUICK = (8, 16, 32, 64)
SCALING_STEPS = {8: 20000, 16: 10000, 32: 4000, 64: 2000, 96: 1000}
LMP_SKINS = (0.1, 0.2, 0.3)
LMP_MODES = ("every1", "default")
TUNE_STEPS = 5000
LOAD_TIME = 3.0            # tau of shear that loads each scaling packing before it is timed

# targets (issue 15's "must" column; issue 4 asked for 2.0 and 1.8 threads, 20 % flat)
TARGET_RATIO, AIM_RATIO = 2.5, 3.0
TARGET_THREADS = 1.6
TARGET_MEMORY = 500        # bytes per particle at N ~ 1e5
JAMSIM_SKINS = (0.1, 0.15, 0.2, 0.3)  # the skins of the jamsim skin survey (LAMMPS': 0.1/0.2/0.3)
THREAD_PAIRS_PER_REP = 3   # 2-thread/1-thread pairs per repetition (placements vary: threads())
NEAR_CPUS_NS = 200         # a round trip below this: the two CPUs share a cache (one L3)
THREAD_CHECK_STEPS = 100   # threads vs one thread compared after this many steps ...
THREAD_TOLERANCE = 1e-12   # ... to within this (D): summation-order round-off only
TARGET_FLAT = 0.30
TARGET_FRICTIONLESS = 0.95   # "measurably cheaper": median paired cost ratio mu=0 / mu=0.8


class BenchError(lb.Failure):
    pass


def log(msg=""):
    print(msg, flush=True)


run = lb.run
contact = lb.contact_json


def scene(box, phi, mu, t_max, series, seed=1, early=False, prepare=None):
    s = {"system": {"box": list(box), "phi": phi, "seed": seed}, "contact": contact(mu),
         "plates": {"enabled": True, "spacing": 0.85, "roughness": 0.2, "top_mass": 0},
         "protocol": {"type": "constant", "sigma": SIGMA},
         "integration": {"dt": DT, "skin": JAMSIM_SKIN},
         "stop": {"t_max": t_max, "early": early},
         "output": {"series_interval": series, "snapshot_interval": 0}}
    if prepare:
        s["prepare"] = prepare
    return s


def key_of(obj):
    return hashlib.sha1(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:10]


# ---- jamsim ------------------------------------------------------------------------------

class Jamsim:
    def __init__(self, path, work):
        self.path = path
        self.work = work
        p = subprocess.run([path, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.help = p.stdout
        self.threads = "--threads" in self.help
        p = subprocess.run([path, "--version"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.version = p.stdout.strip().splitlines()[0] if p.stdout.strip() else "?"

    def write_scene(self, wd, name, sc):
        path = os.path.join(wd, name + ".json")
        with open(path, "w") as f:
            json.dump(sc, f, indent=1)
        return path

    def prepare(self, wd, name, sc, cpus="0"):
        self.write_scene(wd, name, sc)
        run(["taskset", "-c", cpus, self.path, "prepare", name + ".json", "-o", name + ".h5"], wd, name + ".log")
        return os.path.join(wd, name + ".h5")

    def run(self, wd, name, sc, start, cpus="0", threads=None, memory=False):
        """Runs `jamsim run` and returns the parsed timing (+ max RSS when memory=True)."""
        self.write_scene(wd, name, sc)
        out = os.path.join(wd, name + ".h5")
        if os.path.exists(out):
            os.remove(out)
        cmd = [self.path, "run", name + ".json"]
        if threads is not None:
            cmd += ["--threads", str(threads)]
        cmd += ["--from", start, "-o", name + ".h5"]
        cmd = ["taskset", "-c", cpus] + cmd
        if memory:
            cmd = ["/usr/bin/time", "-v"] + cmd
        run(cmd, wd, name + ".log")
        r = read_jamsim_run(out)
        if memory:
            with open(os.path.join(wd, name + ".log")) as f:
                m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", f.read())
            r["max_rss_kb"] = int(m.group(1)) if m else None
        return r


def read_jamsim_timing(path):
    """jamsim's wall clock: RUN.timing.json beside the run file (older files: /jammap/timing)."""
    sidecar = path[:-3] + ".timing.json" if path.endswith(".h5") else path + ".timing.json"
    if os.path.exists(sidecar):
        with open(sidecar) as f:
            return json.load(f)
    with h5py.File(path, "r") as f:
        return json.loads(f["/jammap/timing"].attrs["profile"])


def read_jamsim_run(path):
    timing = read_jamsim_timing(path)
    with h5py.File(path, "r") as f:
        summary = json.loads(f["/jammap"].attrs["summary"])
        ng = f["/particles/grains/position/value"].shape[1]
        nb = f["/particles/bottom_plate/position"].shape[0] if "/particles/bottom_plate/position" in f else 0
        nt = f["/particles/top_plate/position"].shape[0] if "/particles/top_plate/position" in f else 0
        pv = np.array(f["/observables/plate_velocity/value"][()]) if "/observables/plate_velocity" in f else None
        pp = np.array(f["/observables/plate_position/value"][()]) if "/observables/plate_position" in f else None
        st = np.array(f["/observables/kinetic_energy/step"][()]).reshape(-1) if "/observables/kinetic_energy" in f else None
        pos = np.array(f["/particles/grains/position/value"][-1])
        z = np.array(f["/observables/mean_contact_number/value"][()]).reshape(-1) if "/observables/mean_contact_number" in f else None
    n = ng + nb + nt
    steps = int(timing["steps"])
    wall = float(timing["wall_seconds"])
    return {"n": n, "grains": ng, "plates": nb + nt, "steps": steps, "wall": wall,
            "pss": n * steps / wall, "stages": timing.get("stages", {}),
            "neighbour_builds": timing.get("neighbour_builds"), "summary": summary,
            "plate_v": pv, "plate_x": pp, "z": float(z[-1]) if z is not None and len(z) else float("nan"), "series_step": st, "final_pos": pos,
            "final_plate_vx": float(pv[-1][0]) if pv is not None and len(pv) else float("nan")}


# ---- LAMMPS ------------------------------------------------------------------------------

def lammps_script(data_path, ntop, box, steps, mu, skin, mode):
    neigh = "neigh_modify every 1 delay 0 check yes" if mode == "every1" else "neigh_modify"
    return lb.lammps_preamble(data_path, mu) + lb.sheared_slab(SIGMA, box, ntop, skin, neigh) + f"""variable vtop equal vcm(top,x)
variable xtop equal xcm(top,x)
thermo 10000
thermo_style custom step atoms ke v_vtop v_xtop
thermo_modify lost error norm no format float %.10g
run {steps}
"""


def run_lammps(lmp, wd, name, script, cpus="0"):
    path = os.path.join(wd, name + ".in")
    with open(path, "w") as f:
        f.write(script)
    run(["taskset", "-c", cpus, lmp, "-in", name + ".in", "-log", name + ".lmplog", "-screen", "none", "-nocite"],
        wd, name + ".out")
    with open(os.path.join(wd, name + ".lmplog")) as f:
        text = f.read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        raise BenchError("%s: no 'Loop time' line in %s.lmplog" % (name, name))
    wall, procs, steps, n = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    r = {"wall": wall, "procs": procs, "steps": steps, "n": n, "pss": n * steps / wall}
    for key, pat in (("builds", r"Neighbor list builds = (\d+)"), ("dangerous", r"Dangerous builds = (\d+)")):
        mm = re.search(pat, text)
        r[key] = int(mm.group(1)) if mm else None
    mm = re.search(r"update every (\d+) steps, delay (\d+) steps, check (\w+)", text)
    r["neigh_line"] = "every %s delay %s check %s" % mm.groups() if mm else "?"
    r["breakdown"] = {}
    for mm in re.finditer(r"^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|.*?\|\s*([0-9.]+)\s*$", text, re.M):
        r["breakdown"][mm.group(1)] = float(mm.group(2))
    # last thermo row: step atoms ke vtop xtop
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+([-0-9.eE+]+)\s+([-0-9.eE+]+)\s+([-0-9.eE+]+)\s*$", text, re.M)
    r["final_plate_vx"] = float(rows[-1][3]) if rows else float("nan")
    r["version"] = text.splitlines()[0].strip() if text else "?"
    return r


# ---- reference states --------------------------------------------------------------------

def export_state(run_h5, out_dir, name):
    """Exports the final state of a jamsim run file: start file for jamsim (the run file
    itself) and a LAMMPS data file with the same positions, images, velocities, angular
    velocities, plate spheres and plate velocity (tests/lammps/compare_lammps.py)."""
    init = lb.JamsimRun(run_h5).final_state()
    data_path = os.path.join(out_dir, name + ".data")
    with open(data_path, "w") as f:
        f.write(lb.packing_data(init))
    return {"data": data_path, "grains": int(init["ng"]), "bottom": int(init["nb"]), "top": int(init["nt"]),
            "plate_v": [float(init["plate_v"][0]), float(init["plate_v"][1])],
            "max_grain_speed": float(np.max(np.linalg.norm(init["v"], axis=1)))}


def plate_stats(r, window):
    """Mean plate x-velocity over the last `window` fraction of the series, and over the window before."""
    v = r["plate_v"][:, 0]
    n = len(v)
    k = max(1, int(n * window))
    return float(np.mean(v[n - k:])), float(np.mean(v[n - 2 * k:n - k]))


def prepare_states(js, cache, refresh):
    meta_path = os.path.join(cache, "states.json")
    recipe = {"box": BOX, "sigma": SIGMA, "mu": MU, "jammed_phi": JAMMED_PHI, "flowing_phis": FLOWING_PHIS,
              "flow_time": FLOW_TIME, "jam_t_max": JAM_T_MAX, "k_n": K_N, "gamma_n": GAMMA_N, "dt": DT}
    key = key_of(recipe)
    if not refresh and os.path.exists(meta_path):
        with open(meta_path) as f:
            meta = json.load(f)
        if meta.get("key") == key and all(os.path.exists(s["start"]) and os.path.exists(s["data"])
                                          for s in meta["states"].values()):
            log("reference states: cached (%s; prepared %s with %s)" % (meta_path, meta["date"], meta["jamsim"]))
            return meta
    log("reference states: preparing (once; cached under %s)" % cache)
    wd = os.path.join(cache, "states")
    os.makedirs(wd, exist_ok=True)
    states = {}

    # jammed: prepare, then shear until the plate has stopped (stop.early)
    t0 = time.time()
    sc = scene(BOX, JAMMED_PHI, MU, JAM_T_MAX, 0.01, early=True)
    js.prepare(wd, "jammed_packing", sc)
    t_prep = time.time() - t0
    t0 = time.time()
    js.write_scene(wd, "jammed_shear", sc)
    run(["taskset", "-c", "0", js.path, "run", "jammed_shear.json", "--from", "jammed_packing.h5", "-o", "jammed_shear.h5"],
        wd, "jammed_shear.log")
    r = read_jamsim_run(os.path.join(wd, "jammed_shear.h5"))
    t_shear = time.time() - t0
    s = r["summary"]
    vend = float(np.hypot(*r["plate_v"][-1][:2]))
    if not str(s.get("stop_reason", "")).startswith("early"):
        raise BenchError("jammed state: the plate did not stop within t_max = %g tau (|v| = %.3g at the end)" % (JAM_T_MAX, vend))
    jam_v = 1e-5
    moving = np.nonzero(np.hypot(r["plate_v"][:, 0], r["plate_v"][:, 1]) > jam_v)[0]
    t_stop = float(r["series_step"][moving[-1]] * DT) if len(moving) else 0.0
    st = export_state(os.path.join(wd, "jammed_shear.h5"), wd, "jammed")
    st.update({"name": "jammed", "phi": JAMMED_PHI, "start": os.path.join(wd, "jammed_shear.h5"),
               "sheared_time": float(s["time"]), "plate_stopped_at": t_stop,
               "slip": float(r["plate_x"][-1][0] - r["plate_x"][0][0]), "final_plate_speed": vend,
               "stop_reason": s["stop_reason"], "phi_measured": s.get("phi"),
               "wall_prepare_s": t_prep, "wall_shear_s": t_shear})
    states["jammed"] = st
    log("  jammed: phi = %.4f, %d grains + %d plate spheres; plate stopped at t = %.2f tau after a slip of %.3g D; "
        "run stopped at t = %.2f tau (%s); |v_plate| = %.2g; %.0f s + %.0f s wall"
        % (st["phi_measured"] or JAMMED_PHI, st["grains"], st["bottom"] + st["top"], t_stop, st["slip"],
           st["sheared_time"], s["stop_reason"], vend, t_prep, t_shear))

    # flowing: the first phi at which the plate flows steadily at sigma
    tried = []
    for phi in FLOWING_PHIS:
        t0 = time.time()
        name = "flowing_%g" % phi
        sc = scene(BOX, phi, MU, FLOW_TIME, 0.01, early=True)
        js.prepare(wd, name + "_packing", sc)
        js.write_scene(wd, name + "_shear", sc)
        run(["taskset", "-c", "0", js.path, "run", name + "_shear.json", "--from", name + "_packing.h5", "-o", name + "_shear.h5"],
            wd, name + "_shear.log")
        r = read_jamsim_run(os.path.join(wd, name + "_shear.h5"))
        v_last, v_before = plate_stats(r, 0.2)
        steady = (str(r["summary"]["stop_reason"]) == "t_max" and v_last > 1e-2
                  and abs(v_last - v_before) <= 0.15 * v_last)
        tried.append({"phi": phi, "v_last": v_last, "v_before": v_before, "stop_reason": r["summary"]["stop_reason"],
                      "steady": steady})
        log("  flowing candidate phi = %g: plate velocity %.4g (last 20%% of %g tau) vs %.4g (the 20%% before), %s -> %s"
            % (phi, v_last, FLOW_TIME, v_before, r["summary"]["stop_reason"], "steady flow" if steady else "not steady"))
        if steady:
            st = export_state(os.path.join(wd, name + "_shear.h5"), wd, "flowing")
            st.update({"name": "flowing", "phi": phi, "start": os.path.join(wd, name + "_shear.h5"),
                       "sheared_time": float(r["summary"]["time"]), "plate_velocity_last": v_last,
                       "plate_velocity_before": v_before, "phi_measured": r["summary"].get("phi"),
                       "candidates": tried, "wall_s": time.time() - t0})
            states["flowing"] = st
            break
    if "flowing" not in states:
        raise BenchError("no steadily flowing state among phi = %s: %s" % (FLOWING_PHIS, tried))
    meta = {"key": key, "recipe": recipe, "date": datetime.datetime.now().isoformat(timespec="seconds"),
            "jamsim": js.version, "states": states}
    with open(meta_path, "w") as f:
        json.dump(meta, f, indent=1)
    return meta


def lammps_tuning(lmp, cache, meta, quick, retune, work):
    """LAMMPS' best neighbour settings per state, measured once and cached."""
    path = os.path.join(cache, "lammps_neighbour.json")
    key = meta["key"]
    steps = 2000 if quick else TUNE_STEPS
    passes = 1 if quick else 2
    if not retune and os.path.exists(path):
        with open(path) as f:
            t = json.load(f)
        # a full run does not reuse a --quick tuning (fewer, shorter trials)
        if t.get("key") == key and t["steps"] * t["passes"] >= steps * passes:
            log("LAMMPS neighbour settings: cached (%s, %d steps per trial)" % (path, t["steps"]))
            return t
    log("LAMMPS neighbour settings: trying skin %s x {every 1 delay 0 check yes, defaults}, %d steps, %d pass(es)"
        % ("/".join("%g" % s for s in LMP_SKINS), steps, passes))
    out = {"key": key, "steps": steps, "passes": passes, "states": {}}
    for name, st in meta["states"].items():
        trials = {}
        for p in range(passes):
            for skin in LMP_SKINS:
                for mode in LMP_MODES:
                    tag = "%s_%g" % (mode, skin)
                    sc = lammps_script(st["data"], st["top"], BOX, steps, MU, skin, mode)
                    r = run_lammps(lmp, work, "tune_%s_%s" % (name, tag), sc)
                    trials.setdefault(tag, []).append(r)
        rows = {}
        for tag, rs in trials.items():
            rows[tag] = {"skin": float(tag.split("_")[1]), "mode": tag.split("_")[0],
                         "pss": statistics.median(r["pss"] for r in rs),
                         "builds": rs[0]["builds"], "dangerous": max(r["dangerous"] or 0 for r in rs),
                         "neigh_line": rs[0]["neigh_line"]}
        safe = {t: r for t, r in rows.items() if r["dangerous"] == 0} or rows
        best = max(safe, key=lambda t: safe[t]["pss"])
        out["states"][name] = {"trials": rows, "best": best}
        for tag in sorted(rows):
            r = rows[tag]
            log("  %-8s skin %.1f %-8s (%s)  %.3g particle-steps/s  builds %s dangerous %s%s"
                % (name, r["skin"], r["mode"], r["neigh_line"], r["pss"], r["builds"], r["dangerous"],
                   "  <- best" if tag == best else ""))
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
    return out


# ---- measurements ------------------------------------------------------------------------

def bench_scene(st, mu, steps):
    sc = scene(BOX, st["phi"], mu, steps * DT, steps * DT)
    return sc


def head_to_head(js, lmp, meta, tuning, steps, reps, work):
    res = {}
    for name, st in meta["states"].items():
        best = tuning["states"][name]["best"]
        tr = tuning["states"][name]["trials"][best]
        res[name] = {"jamsim": [], "lammps": [], "lmp_setting": tr}
    for rep in range(reps):
        for name, st in meta["states"].items():
            tr = res[name]["lmp_setting"]
            a = js.run(work, "h2h_%s_jamsim" % name, bench_scene(st, MU, steps), st["start"])
            b = run_lammps(lmp, work, "h2h_%s_lammps" % name,
                           lammps_script(st["data"], st["top"], BOX, steps, MU, tr["skin"], tr["mode"]))
            res[name]["jamsim"].append(a)
            res[name]["lammps"].append(b)
            log("  rep %d %-8s jamsim %.3g  LAMMPS %.3g particle-steps/s  ratio %.2f   (plate v_x at the end: %.4g vs %.4g)"
                % (rep + 1, name, a["pss"], b["pss"], a["pss"] / b["pss"], a["final_plate_vx"], b["final_plate_vx"]))
    return res


def scaling(js, sides, quick, reps, work, cache, cpus="0", prepare_only=False):
    wd = os.path.join(cache, "scaling")
    os.makedirs(wd, exist_ok=True)
    prep = {"t_grow": 5, "t_relax_max": 20}
    packs = {}
    for L in sides:
        box = [L, L, 8]
        sc = scene(box, JAMMED_PHI, MU, 1.0, 1.0, prepare=prep)
        name = "packing_%d_%s" % (L, key_of(sc))
        path = os.path.join(wd, name + ".h5")
        if not os.path.exists(path):
            t0 = time.time()
            js.prepare(wd, name, sc, cpus=cpus)
            log("  prepared %dx%dx8 (phi = 0.62, t_grow 5, t_relax_max 20) in %.0f s" % (L, L, time.time() - t0))
        # Load it: a fresh frictionless packing has almost no contacts (mean contact
        # number ~0.1); shearing it for LOAD_TIME builds the contact network (~2.3 at
        # 16x16), so that every size is measured in a comparable, loaded state.
        loaded = os.path.join(wd, "loaded_%d_%s.h5" % (L, key_of([sc, LOAD_TIME])))
        if not os.path.exists(loaded):
            t0 = time.time()
            tmp = "loading_%d" % L
            js.run(wd, tmp, scene(box, JAMMED_PHI, MU, LOAD_TIME, 0.1), path, cpus=cpus)
            os.replace(os.path.join(wd, tmp + ".h5"), loaded)
            log("  loaded %dx%dx8 by %g tau of shear in %.0f s" % (L, L, LOAD_TIME, time.time() - t0))
        packs[L] = loaded
    if prepare_only:
        return packs
    out = {L: [] for L in sides}
    for rep in range(reps):
        for L in sides:
            steps = SCALING_STEPS.get(L, 1000) // (5 if quick else 1)
            sc = scene([L, L, 8], JAMMED_PHI, MU, steps * DT, steps * DT)
            r = js.run(work, "scale_%d" % L, sc, packs[L], memory=(rep == 0))
            out[L].append(r)
            log("  rep %d %3dx%-3d N = %6d  %5d steps  Z = %.2f  %.3g particle-steps/s  %.1f ns/particle-step%s"
                % (rep + 1, L, L, r["n"], steps, r["z"], r["pss"], 1e9 / r["pss"],
                   ("  max RSS %d MB" % (r["max_rss_kb"] // 1024)) if r.get("max_rss_kb") else ""))
    return out


def memory_baseline(js, work):
    # A tiny run: two grains, no plates (the fixed cost of the executable, HDF5, ...).
    sc = {"system": {"box": [10, 10, 10], "particles": [{"position": [4.5, 5, 5]}, {"position": [5.6, 5, 5]}]},
          "contact": contact(MU), "plates": {"enabled": False}, "protocol": {"type": "none"},
          "integration": {"dt": DT}, "stop": {"t_max": 100 * DT}, "output": {"series_interval": 100 * DT}}
    js.write_scene(work, "tiny", sc)
    run(["/usr/bin/time", "-v", js.path, "run", "tiny.json", "-o", "tiny.h5"], work, "tiny.log")
    with open(os.path.join(work, "tiny.log")) as f:
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", f.read())
    return int(m.group(1)), 2


def frictionless(js, st, steps, reps, work):
    rows = []
    for rep in range(reps):
        f = js.run(work, "mu0", bench_scene(st, 0.0, steps), st["start"])
        g = js.run(work, "mu08", bench_scene(st, MU, steps), st["start"])
        rows.append((f, g))
        log("  rep %d  mu = 0: %.1f ns/particle-step   mu = 0.8: %.1f ns/particle-step   ratio %.3f"
            % (rep + 1, 1e9 / f["pss"], 1e9 / g["pss"], g["pss"] / f["pss"]))
    return rows


def skins(js, meta, steps, reps, work):
    """jamsim's cost at the skins LAMMPS is tried at, per state (its default is JAMSIM_SKIN):
    information for users, not part of the head-to-head. The skins take turns in each
    repetition."""
    out = {}
    for name in ("jammed", "flowing"):
        st = meta["states"][name]
        rates = {sk: [] for sk in JAMSIM_SKINS}
        for rep in range(reps):
            for sk in JAMSIM_SKINS:
                sc = bench_scene(st, MU, steps)
                sc["integration"]["skin"] = sk
                r = js.run(work, "skin_%s_%g" % (name, sk), sc, st["start"])
                rates[sk].append((r["pss"], r["neighbour_builds"]))
        out[name] = {sk: (statistics.median(p for p, b in v), v[-1][1]) for sk, v in rates.items()}
        log("  %-8s " % name + "   ".join("skin %g: %.3g particle-steps/s (%d builds)" % (sk, p, b)
                                          for sk, (p, b) in out[name].items()))
    return out


def core_latency(exe):
    """The CPUs 0 and 1 cache-line round trip in ns (bench_core_latency), or None."""
    if not exe or not os.path.exists(exe):
        return None
    p = subprocess.run([exe, "0", "1", "100000"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    m = re.search(r"round trip: ([0-9.]+) ns", p.stdout)
    return float(m.group(1)) if p.returncode == 0 and m else None


def threads(js, st, steps, reps, work, latency_exe, big=None):
    # The threads exchange ~10^3 cache lines a step, so the speed-up depends on how far
    # apart the host put the two CPUs, which a VM's host may change within minutes: each
    # pair is preceded by a measurement of the CPUs' round trip (bench_core_latency), and
    # more pairs than for the other figures sample the placements.
    # big = (side, packing, steps): the same pairs on the largest box of the scaling, where
    # the lines crossing per step (the slab faces) are a far smaller share of the work.
    rows, big_rows = [], []
    for rep in range(THREAD_PAIRS_PER_REP * reps):
        rtt = core_latency(latency_exe)
        a = js.run(work, "thr1", bench_scene(st, MU, steps), st["start"], cpus="0", threads=1)
        b = js.run(work, "thr2", bench_scene(st, MU, steps), st["start"], cpus="0,1", threads=2)
        dx = float(np.max(np.abs(a["final_pos"] - b["final_pos"])))
        rows.append((a, b, dx, rtt))
        log("  rep %d  1 thread %.3g, 2 threads %.3g particle-steps/s: speed-up %.2f; final positions differ by %.3g D;"
            " CPU round trip %s" % (rep + 1, a["pss"], b["pss"], b["pss"] / a["pss"], dx,
                                     "%.0f ns" % rtt if rtt is not None else "not measured"))
        if big:
            side, packing, big_steps = big
            sc = scene([side, side, 8], JAMMED_PHI, MU, big_steps * DT, big_steps * DT)
            rtt = core_latency(latency_exe)
            a = js.run(work, "thr1_big", sc, packing, cpus="0", threads=1)
            b = js.run(work, "thr2_big", sc, packing, cpus="0,1", threads=2)
            big_rows.append((a, b, None, rtt))
            log("         %dx%dx8, N = %d: 1 thread %.3g, 2 threads %.3g particle-steps/s: speed-up %.2f; CPU round trip %s"
                % (side, side, a["n"], a["pss"], b["pss"], b["pss"] / a["pss"],
                   "%.0f ns" % rtt if rtt is not None else "not measured"))
    # What this machine allows: threads split the grains evenly, so a 2-thread step
    # takes as long as the slower core's half. One thread on each core alone, in turn.
    core_speed = {}
    for cpu in ("0", "1"):
        r = js.run(work, "core" + cpu, bench_scene(st, MU, steps), st["start"], cpus=cpu, threads=1)
        core_speed[cpu] = r["pss"]
    ceiling = 2 * min(core_speed.values()) / core_speed["0"]
    log("  one thread alone on cpu 0: %.3g, on cpu 1: %.3g particle-steps/s: an even split can reach %.2f"
        % (core_speed["0"], core_speed["1"], ceiling))
    # The cores alone, in turn, are not the cores busy together: two single-thread runs
    # at once, one on each, show what they cost each other (caches, power, and on a VM
    # whatever shares the host's core), which no threading can win back.
    both = {}
    def alone_on(cpu):
        both[cpu] = js.run(work, "both" + cpu, bench_scene(st, MU, steps), st["start"], cpus=cpu, threads=1)["pss"]
    pair = [threading.Thread(target=alone_on, args=(cpu,)) for cpu in ("0", "1")]
    for p in pair:
        p.start()
    for p in pair:
        p.join()
    ceiling_both = 2 * min(both.values()) / core_speed["0"] if len(both) == 2 else float("nan")
    log("  one thread on each cpu at once: cpu 0 %.3g, cpu 1 %.3g particle-steps/s: an even split can reach %.2f"
        % (both.get("0", float("nan")), both.get("1", float("nan")), ceiling_both))
    # Threads sum the forces on a grain in another order (the halo), so the two runs
    # differ by round-off from the first step, and a sheared packing amplifies that over
    # 20000 steps. The tolerance is stated on a short run, where only round-off shows.
    a = js.run(work, "thr1s", bench_scene(st, MU, THREAD_CHECK_STEPS), st["start"], cpus="0", threads=1)
    b = js.run(work, "thr2s", bench_scene(st, MU, THREAD_CHECK_STEPS), st["start"], cpus="0,1", threads=2)
    short_dx = float(np.max(np.abs(a["final_pos"] - b["final_pos"])))
    log("  after %d steps final positions differ by %.3g D" % (THREAD_CHECK_STEPS, short_dx))
    return rows, short_dx, (core_speed, ceiling, both, ceiling_both), big_rows


# ---- report ------------------------------------------------------------------------------

def file_hash(path):
    with open(path, "rb") as f:
        return hashlib.sha1(f.read()).hexdigest()


def status(ok):
    return "PASS" if ok else "FAIL"


def machine():
    info = {}
    try:
        text = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True).stdout
        for k in ("Model name", "CPU(s)", "Thread(s) per core", "Core(s) per socket", "Socket(s)"):
            m = re.search(r"^%s:\s*(.+)$" % re.escape(k), text, re.M)
            info[k] = m.group(1).strip() if m else "?"
    except OSError:
        pass
    info["uptime"] = subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip()
    return info


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--quick", action="store_true", help="1 repetition, 2000 steps, shorter scaling runs")
    ap.add_argument("--reps", type=int, help="repetitions (default 3; --quick 1)")
    ap.add_argument("--steps", type=int, help="steps per head-to-head run (default 20000; --quick 2000)")
    ap.add_argument("--sizes", help="comma-separated box sides for the scaling (default 8,16,32,64,96; --quick 8,16,32,64)")
    ap.add_argument("--refresh", action="store_true", help="prepare the reference states again")
    ap.add_argument("--retune", action="store_true", help="measure LAMMPS' neighbour settings again")
    ap.add_argument("--core-latency", help="bench_core_latency (default: beside the jamsim build's engine/, in bench/)")
    ap.add_argument("--no-write", action="store_true", help="do not write bench/RESULTS.md and bench/results.csv")
    args = ap.parse_args()
    reps = args.reps or (1 if args.quick else 3)
    steps = args.steps or (2000 if args.quick else 20000)
    sides = tuple(int(s) for s in args.sizes.split(",")) if args.sizes else (SCALING_SIDES_QUICK if args.quick else SCALING_SIDES_FULL)

    lmp = shutil.which(args.lmp)
    if lmp is None:
        log("lmp not found: install Debian's lammps (apt-get install lammps)")
        return 2
    js = Jamsim(os.path.abspath(args.jamsim), None)
    # bench/RESULTS.md is a published result (issue 17): never from a build of a dirty tree.
    if not args.no_write and "-dirty" in js.version:
        log("%s: its build is of a tree with uncommitted changes (%s); commit and rebuild, "
            "or run with --no-write" % (args.jamsim, js.version))
        return 2
    js_hash = file_hash(js.path)
    cache = os.path.join(HERE, "cache")
    work = os.path.join(cache, "work")
    os.makedirs(work, exist_ok=True)
    mach = machine()
    started = datetime.datetime.now()
    command = " ".join(["/usr/bin/python3", "bench/vs_lammps.py"] + sys.argv[1:])
    log("jammap benchmark vs LAMMPS (issue 4) -- %s" % started.isoformat(timespec="seconds"))
    log("machine: %s, %s CPU(s); load: %s" % (mach.get("Model name"), mach.get("CPU(s)"), mach["uptime"]))
    log("jamsim: %s (%s); lmp: %s" % (js.version, js.path, lmp))
    log("mode: %s, %d repetition(s), %d steps per run, dt = %g, one core each (taskset -c 0)"
        % ("quick" if args.quick else "full", reps, steps, DT))
    log()

    meta = prepare_states(js, cache, args.refresh)
    tuning = lammps_tuning(lmp, cache, meta, args.quick, args.retune, work)
    log()
    log("head to head (A B A B): jamsim skin %g (its default); LAMMPS with its best setting per state" % JAMSIM_SKIN)
    h2h = head_to_head(js, lmp, meta, tuning, steps, reps, work)
    lmp_version = h2h["jammed"]["lammps"][0]["version"]
    log()
    log("cost per particle-step vs box size (l_z = 8, phi = 0.62, sigma = 0.5, mu = 0.8; jamsim, one core)")
    scale = scaling(js, sides, args.quick, reps, work, cache)
    base_kb, _ = memory_baseline(js, work)
    log()
    log("jamsim's skin (its default %g; head to head uses the default)" % JAMSIM_SKIN)
    skin = skins(js, meta, steps, reps, work)
    log()
    log("frictionless vs frictional (jammed state, same start)")
    fric = frictionless(js, meta["states"]["jammed"], steps, reps, work)
    log()
    if js.threads:
        log("2 threads vs 1 (jammed state)")
        latency_exe = args.core_latency or os.path.join(os.path.dirname(os.path.dirname(js.path)), "bench",
                                                         "bench_core_latency")
        side = max(sides)
        big = (side, scaling(js, [side], args.quick, reps, work, cache, prepare_only=True)[side],
               SCALING_STEPS.get(side, 1000) // (5 if args.quick else 1))
        thr, thr_short_dx, thr_cores, thr_big = threads(js, meta["states"]["jammed"], steps, reps, work, latency_exe, big)
    else:
        thr = None
        log("threads: not supported by this jamsim")
    log()

    # ---- figures ----
    figs = []   # (quantity, value text, target text, status, raw value, unit)

    def fig(q, val, unit, text, target="", st=""):
        figs.append({"quantity": q, "value": val, "unit": unit, "text": text, "target": target, "status": st})

    log("=" * 100)
    log("particles counted: ALL particles = grains + plate spheres (bottom and top), in both codes")
    log("  (the LAMMPS figures of docs/peers.md count plates too; their plates have 904 spheres, these %d)"
        % (meta["states"]["jammed"]["bottom"] + meta["states"]["jammed"]["top"]))
    log()
    for name in ("jammed", "flowing"):
        st = meta["states"][name]
        h = h2h[name]
        pj = statistics.median(r["pss"] for r in h["jamsim"])
        pl = statistics.median(r["pss"] for r in h["lammps"])
        ratios = [a["pss"] / b["pss"] for a, b in zip(h["jamsim"], h["lammps"])]
        ratio = statistics.median(ratios)
        tr = h["lmp_setting"]
        label = "%s (phi = %g, %d grains + %d plate spheres)" % (name, st["phi"], st["grains"], st["bottom"] + st["top"])
        log(label)
        fig("%s: jamsim particle-steps/s per core" % name, pj, "1/s", "%.3g" % pj)
        fig("%s: LAMMPS particle-steps/s per core (skin %g, %s)" % (name, tr["skin"], "every 1 delay 0 check yes" if tr["mode"] == "every1" else "default neigh_modify"),
            pl, "1/s", "%.3g" % pl)
        fig("%s: median ratio of paired runs jamsim/LAMMPS" % name, ratio, "", "%.2f (runs: %s)" % (ratio, ", ".join("%.2f" % r for r in ratios)),
            ">= %g (aim %g)" % (TARGET_RATIO, AIM_RATIO), status(ratio >= TARGET_RATIO) + (" (aim met)" if ratio >= AIM_RATIO else ""))
        for f in figs[-3:]:
            log("  %-70s %-28s %-14s %s" % (f["quantity"], f["text"], f["target"], f["status"]))
        # LAMMPS breakdown, jamsim profile
        bd = h["lammps"][-1]["breakdown"]
        log("  LAMMPS time breakdown (last run, %%): %s; neighbour builds %s, dangerous %s"
            % (", ".join("%s %.1f" % kv for kv in bd.items()), h["lammps"][-1]["builds"], h["lammps"][-1]["dangerous"]))
        stages = {}
        for r in h["jamsim"]:
            for k, v in r["stages"].items():
                stages.setdefault(k, []).append(v / (r["n"] * r["steps"]) * 1e9)
        tot = sum(statistics.median(v) for v in stages.values())
        wall_ns = statistics.median(r["wall"] / (r["n"] * r["steps"]) * 1e9 for r in h["jamsim"])
        log("  jamsim profile (RUN.timing.json stages, median ns per particle-step; loop total %.1f ns, stages sum %.1f ns):"
            % (wall_ns, tot))
        log("    " + "  ".join("%s %.2f (%.0f%%)" % (k, statistics.median(v), 100 * statistics.median(v) / tot)
                               for k, v in stages.items()))
        log("  jamsim neighbour builds per run: %s; mean contact number at the end %.2f; plate v_x at the end: jamsim %.4g, LAMMPS %.4g"
            % (h["jamsim"][-1]["neighbour_builds"], h["jamsim"][-1]["z"], h["jamsim"][-1]["final_plate_vx"], h["lammps"][-1]["final_plate_vx"]))
        for k, v in stages.items():
            fig("%s: jamsim stage %s" % (name, k), statistics.median(v), "ns/particle-step", "%.2f ns" % statistics.median(v))
        log()

    # scaling
    log("scaling (jamsim, one core; l_z = 8)")
    costs = {}
    for L in sides:
        rs = scale[L]
        c = statistics.median(r["wall"] / (r["n"] * r["steps"]) for r in rs) * 1e9
        costs[L] = (rs[0]["n"], c)
        fig("scaling: %dx%dx8, N = %d (mean contact number %.2f): cost" % (L, L, rs[0]["n"], rs[0]["z"]), c, "ns/particle-step", "%.1f ns" % c)
        log("  %-70s %s" % (figs[-1]["quantity"], figs[-1]["text"]))
    inrange = [c for n, c in costs.values() if 1e3 <= n <= 1.2e5]
    allc = [c for n, c in costs.values()]
    spread = max(inrange) / min(inrange) - 1 if len(inrange) >= 2 else float("nan")
    nmin = min(n for n, c in costs.values() if 1e3 <= n <= 1.2e5) if inrange else 0
    nmax = max(n for n, c in costs.values() if 1e3 <= n <= 1.2e5) if inrange else 0
    reach = nmax >= 1e5
    fig("scaling: spread of cost, N = %d .. %d (max/min - 1)" % (nmin, nmax), spread, "", "%.1f %%" % (100 * spread),
        "<= %g %% over 1e3..1e5" % (100 * TARGET_FLAT), status(spread <= TARGET_FLAT) + ("" if reach else " (largest N < 1e5)"))
    log("  %-70s %-28s %-14s %s" % (figs[-1]["quantity"], figs[-1]["text"], figs[-1]["target"], figs[-1]["status"]))
    fig("scaling: spread over all sizes incl. N < 1e3", max(allc) / min(allc) - 1, "", "%.1f %%" % (100 * (max(allc) / min(allc) - 1)))
    log("  %-70s %s" % (figs[-1]["quantity"], figs[-1]["text"]))
    # memory
    Lmax = max(sides)
    big = scale[Lmax][0]
    if big.get("max_rss_kb"):
        mem = (big["max_rss_kb"] - base_kb) * 1024.0 / big["n"]
        fig("peak memory per particle (%dx%dx8, N = %d; RSS %d MB - tiny run %d MB)" % (Lmax, Lmax, big["n"], big["max_rss_kb"] // 1024, base_kb // 1024),
            mem, "bytes", "%.0f bytes" % mem, "<= %d bytes" % TARGET_MEMORY, status(mem <= TARGET_MEMORY))
        log("  %-70s %s" % (figs[-1]["quantity"], figs[-1]["text"]))
        for L in sides:
            r = scale[L][0]
            if r.get("max_rss_kb") and L != Lmax:
                log("    %dx%d: N = %d, max RSS %d kB -> %.0f bytes/particle" % (L, L, r["n"], r["max_rss_kb"], (r["max_rss_kb"] - base_kb) * 1024.0 / r["n"]))
    log()
    # friction
    cr = [f["wall"] / (f["n"] * f["steps"]) / (g["wall"] / (g["n"] * g["steps"])) for f, g in fric]
    c0 = statistics.median(f["wall"] / (f["n"] * f["steps"]) for f, g in fric) * 1e9
    c8 = statistics.median(g["wall"] / (g["n"] * g["steps"]) for f, g in fric) * 1e9
    ratio = statistics.median(cr)
    fig("frictionless (mu = 0) cost", c0, "ns/particle-step", "%.1f ns" % c0)
    fig("frictional (mu = 0.8) cost", c8, "ns/particle-step", "%.1f ns" % c8)
    fig("frictionless / frictional cost, median of paired runs", ratio, "", "%.3f (runs: %s)" % (ratio, ", ".join("%.3f" % r for r in cr)),
        "<= %g" % TARGET_FRICTIONLESS, status(ratio <= TARGET_FRICTIONLESS))
    p0 = statistics.median(f["stages"].get("pair_forces", 0) / (f["n"] * f["steps"]) for f, g in fric) * 1e9
    p8 = statistics.median(g["stages"].get("pair_forces", 0) / (g["n"] * g["steps"]) for f, g in fric) * 1e9
    fig("pair_forces stage only: mu = 0 / mu = 0.8", p0 / p8 if p8 else float("nan"), "",
        "%.3f (%.1f vs %.1f ns)" % (p0 / p8 if p8 else float("nan"), p0, p8))
    pv0 = statistics.median(abs(f["final_plate_vx"]) for f, g in fric)
    log("  (the frictionless slab is not jammed at sigma = %g: its plate ends at v_x = %.3g D/tau, neighbour builds %s vs %s)"
        % (SIGMA, pv0, fric[-1][0]["neighbour_builds"], fric[-1][1]["neighbour_builds"]))
    for f in figs[-4:]:
        log("  %-70s %-28s %-14s %s" % (f["quantity"], f["text"], f["target"], f["status"]))
    # jamsim's skin
    for name, by_skin in skin.items():
        best = max(by_skin, key=lambda sk: by_skin[sk][0])
        gain = by_skin[best][0] / by_skin[JAMSIM_SKIN][0]
        fig("%s: jamsim at its best skin (%g) vs its default (%g), medians" % (name, best, JAMSIM_SKIN), gain, "",
            "%.2f (%s)" % (gain, ", ".join("%g: %.3g" % (sk, p) for sk, (p, b) in by_skin.items())), "", "")
    for f in figs[-2:]:
        log("  %-70s %-28s %-14s %s" % (f["quantity"], f["text"], f["target"], f["status"]))
    # threads
    if thr:
        sp = statistics.median(b["pss"] / a["pss"] for a, b, dx, rtt in thr)
        dx = max(dx for a, b, dx, rtt in thr)
        fig("2-thread speed-up (jammed state, taskset -c 0,1), median of %d paired runs" % len(thr), sp, "", "%.2f" % sp,
            ">= %g" % TARGET_THREADS, status(sp >= TARGET_THREADS))
        # The same by where the host had put the two CPUs when the pair ran, on the jammed
        # state and on the largest box of the scaling.
        big_n = thr_big[0][0]["n"] if thr_big else 0
        for pairs, where in ((thr, ""), (thr_big, ", %dx%dx8 (N = %d)" % (max(sides), max(sides), big_n))):
            for near, label in ((True, "sharing a cache (round trip < %d ns)" % NEAR_CPUS_NS),
                                (False, "apart (round trip >= %d ns)" % NEAR_CPUS_NS)):
                group = [(b["pss"] / a["pss"], rtt) for a, b, dx, rtt in pairs
                         if rtt is not None and (rtt < NEAR_CPUS_NS) == near]
                if group:
                    g_sp = statistics.median(x for x, _ in group)
                    g_rtt = statistics.median(r for _, r in group)
                    fig("2-thread speed-up%s with the CPUs %s: median of %d pairs, round trip %.0f ns"
                        % (where, label, len(group), g_rtt), g_sp, "", "%.2f" % g_sp, ">= %g" % TARGET_THREADS,
                        status(g_sp >= TARGET_THREADS))
                else:
                    fig("2-thread speed-up%s with the CPUs %s" % (where, label), float("nan"), "", "no pair ran so", "", "")
        cores, ceiling, both, ceiling_both = thr_cores
        fig("2-thread ceiling of this machine: 2 x (slower core / cpu 0), single-thread speeds %.3g and %.3g"
            % (cores["0"], cores["1"]), ceiling, "", "%.2f" % ceiling, "", "")
        fig("2-thread ceiling with both cores busy: 2 x (slower of two runs at once / cpu 0 alone), %.3g and %.3g"
            % (both.get("0", float("nan")), both.get("1", float("nan"))), ceiling_both, "", "%.2f" % ceiling_both, "", "")
        fig("2 threads vs 1: max |dx| of final grain positions after %d steps" % THREAD_CHECK_STEPS, thr_short_dx, "D",
            "%.3g D" % thr_short_dx, "<= %g D (round-off)" % THREAD_TOLERANCE,
            status(thr_short_dx <= THREAD_TOLERANCE))
        fig("2 threads vs 1: max |dx| of final grain positions after %d steps" % steps, dx, "D", "%.3g D" % dx,
            "", "bitwise identical" if dx == 0 else "differs (round-off, amplified by the shear)")
    else:
        fig("2-thread speed-up", float("nan"), "", "threads: not supported by this jamsim", ">= %g" % TARGET_THREADS, "n/a")
    for f in figs[-(9 if thr else 1):]:
        log("  %-70s %-28s %-14s %s" % (f["quantity"], f["text"], f["target"], f["status"]))
    if file_hash(js.path) != js_hash:
        log("WARNING: %s changed during this run (rebuilt?): the figures may mix two builds; run again" % js.path)
        fig("WARNING", float("nan"), "", "jamsim was rebuilt during the run: figures may mix builds", "", "")
    mach["uptime_end"] = subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip()
    log()
    log("load at the end: %s" % mach["uptime_end"])
    if not args.no_write:
        write_results(figs, meta, tuning, h2h, mach, started, command, js, lmp_version, steps, reps, args.quick)
        log("wrote bench/RESULTS.md and bench/results.csv")
    return 0


def write_results(figs, meta, tuning, h2h, mach, started, command, js, lmp_version, steps, reps, quick):
    with open(os.path.join(HERE, "results.csv"), "w") as f:
        f.write("date,mode,quantity,value,unit,target,status\n")
        for r in figs:
            f.write('%s,%s,"%s",%.6g,%s,"%s",%s\n' % (started.isoformat(timespec="seconds"), "quick" if quick else "full",
                                                      r["quantity"], r["value"], r["unit"], r["target"], r["status"]))
        for name, h in h2h.items():
            for k, (a, b) in enumerate(zip(h["jamsim"], h["lammps"])):
                f.write('%s,%s,"run %d %s jamsim particle-steps/s",%.6g,1/s,,\n' % (started.isoformat(timespec="seconds"), "quick" if quick else "full", k + 1, name, a["pss"]))
                f.write('%s,%s,"run %d %s LAMMPS particle-steps/s",%.6g,1/s,,\n' % (started.isoformat(timespec="seconds"), "quick" if quick else "full", k + 1, name, b["pss"]))
    st_j, st_f = meta["states"]["jammed"], meta["states"]["flowing"]
    lines = []
    if quick:
        lines += ["**Quick mode (1 repetition, 2000 steps): a development check, not the authoritative figures.**", ""]
    lines += [
             "| | |", "|---|---|",
             "| date | %s |" % started.isoformat(timespec="seconds"),
             "| command | `%s` |" % command,
             "| mode | %s: %d repetition(s), %d steps per head-to-head run, dt = %g |" % ("quick" if quick else "full", reps, steps, DT),
             "| machine | %s; %s CPU(s), %s thread(s) per core, %s core(s) per socket |" % (
                 mach.get("Model name"), mach.get("CPU(s)"), mach.get("Thread(s) per core"), mach.get("Core(s) per socket")),
             "| load | start: `%s`; end: `%s` |" % (mach["uptime"], mach["uptime_end"]),
             "| jamsim | %s |" % js.version,
             "| repository | %s (the code revision, as the results tables name it) |" % provenance.repository_version(ROOT),
             "| LAMMPS | %s (Debian `lmp`) |" % lmp_version, "",
             "Particles counted: **all particles, grains + plate spheres, in both codes** (as the LAMMPS",
             "figures of docs/peers.md). One core each (`taskset -c 0`); each code's own loop timer",
             "(jamsim `RUN.timing.json` `wall_seconds`; LAMMPS `Loop time`). Same law and parameters",
             "(gran/hooke/history, k_n = %g, k_t = 2/7 k_n, gamma_n = %g, gamma_t = 0, mu = %g, sigma = %g)."
             % (K_N, GAMMA_N, MU, SIGMA), "",
             "States (prepared by jamsim, exported to LAMMPS with positions, images, velocities, angular",
             "velocities, plates and plate velocity; springs start from zero in both codes):", "",
             "- jammed: 16x16x8, phi = %g, %d grains + %d plate spheres; sheared at sigma = %g until the plate"
             % (st_j["phi"], st_j["grains"], st_j["bottom"] + st_j["top"], SIGMA),
             "  stopped: it stopped at t = %.2f tau after a slip of %.3g D (run ended at t = %.2f tau by stop.early)."
             % (st_j["plate_stopped_at"], st_j["slip"], st_j["sheared_time"]),
             "- flowing: 16x16x8, phi = %g, %d grains + %d plate spheres; taken after %g tau of steady flow"
             % (st_f["phi"], st_f["grains"], st_f["bottom"] + st_f["top"], st_f["sheared_time"]),
             "  (plate velocity %.3g D/tau over the last 20 %%, %.3g over the 20 %% before)."
             % (st_f["plate_velocity_last"], st_f["plate_velocity_before"]), "",
             "LAMMPS neighbour settings tried once per state (particle-steps/s, %d steps):" % tuning["steps"], ""]
    lines += ["| state | skin | neigh_modify | in effect | particle-steps/s | builds | dangerous |", "|---|---|---|---|---|---|---|"]
    for name, t in tuning["states"].items():
        for tag in sorted(t["trials"]):
            r = t["trials"][tag]
            lines.append("| %s | %g | %s | %s | %.3g%s | %s | %s |" % (name, r["skin"], "every 1 delay 0 check yes" if r["mode"] == "every1" else "defaults",
                                                               r.get("neigh_line", "?"), r["pss"], " **best**" if tag == t["best"] else "",
                                                               r["builds"], r["dangerous"]))
    lines += ["", "## Figures", "", "| quantity | figure | target | status |", "|---|---|---|---|"]
    for r in figs:
        lines.append("| %s | %s | %s | %s |" % (r["quantity"], r["text"], r["target"], r["status"]))
    # Only the block this script owns is rewritten: the hand-written sections of the page
    # (partial rounds measured by hand) are kept (tools/marked_block.py).
    page = os.path.join(HERE, "RESULTS.md")
    if not os.path.exists(page):
        with open(page, "w") as f:
            f.write("# jamsim vs LAMMPS: benchmark figures (issue 4)\n\n" + RESULTS_BLOCK_BEGIN + "\n"
                    + "<!-- end %s -->\n" % RESULTS_BLOCK)
    marked_block.replace_block(page, RESULTS_BLOCK, "\n".join(lines) + "\n")


RESULTS_BLOCK = "vs_lammps"
RESULTS_BLOCK_BEGIN = ("<!-- begin vs_lammps: written by bench/vs_lammps.py (the rest of this page is kept; "
                       "workflow/scripts/regenerate_results.py, stage bench) -->")


if __name__ == "__main__":
    try:
        sys.exit(main())
    except lb.Failure as e:
        print("ERROR:", e)
        sys.exit(1)
