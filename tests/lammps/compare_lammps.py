#!/usr/bin/python3
"""Validation of jamsim against LAMMPS (pair_style gran/hooke/history).

Builds the same scenes in jamsim and in LAMMPS, runs both, compares, prints a table
and exits non-zero on failure (docs/validation.md explains the figures):

  (a) head-on frictional collision of two grains: forces step by step, restitution;
  (b) oblique frictional collision with spin (sliding and sticking phases);
  (c) a jamsim-prepared frictional packing between rough plates, exported to a
      LAMMPS data file with %.17g, sheared at sigma = 0.5: per-grain forces and
      torques at the first steps, then the step at which trajectories part at
      round-off thresholds.

Usage: compare_lammps.py --jamsim PATH [--lmp lmp] [--workdir DIR] [--steps N]
Exits 77 with 'SKIPPED: lmp not found' when LAMMPS is not installed: ctest reports a skip
(SKIP_RETURN_CODE 77), never a pass. ./jammap.sh installs Debian's lammps, so CI runs it.
"""
import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import agreement_table  # noqa: E402  (docs/validation.md's "Measured agreement", from this run)
import marked_block  # noqa: E402
# the parameters both codes get, run files as arrays, the export to LAMMPS (tools/)
from lammps_bridge import (DT, GAMMA_N, GAMMA_T, K_N, SKIN, Failure, JamsimRun, contact_json,  # noqa: E402
                           fmt, lammps_preamble, packing_data, run, sheared_slab)

# ---- tolerances (docs/validation.md) ----------------------------------------------------
FORCE_TOL = 1e-9          # relative force / torque agreement at the first steps
FIRST_STEPS = 10          # steps of (c) compared force by force
COLLISION_TOL = 1e-9      # (a), (b): relative agreement of force, torque, velocities
RESTITUTION_TOL = 1e-9    # |e_jamsim - e_lammps|
E_ANALYTIC = 0.883133     # docs/physics.md §2 (contact ends at delta = 0)
E_DISCRETISATION = 5e-3   # first-order error of the half-step dashpot at dt = 1e-4
THRESHOLDS = (1e-10, 1e-6, 1e-3)
SKIP = 77                 # ctest SKIP_RETURN_CODE: LAMMPS is not installed
FLOOR_ULPS = 4            # (c): absolute allowance per contact, in k_n x ULP of a coordinate
EARLIEST_1E10 = 500       # (c): trajectories must agree to 1e-10 for at least this many steps


def jamsim_run(args, wd, name, scene, packing=None):
    path = os.path.join(wd, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    cmd = [args.jamsim, "run", path, "-o", name + ".h5"]
    if packing:
        cmd[3:3] = ["--from", packing]
    run(cmd, wd, name + ".log")
    return os.path.join(wd, name + ".h5")


def lammps_run(args, wd, name, script):
    path = os.path.join(wd, name + ".in")
    with open(path, "w") as f:
        f.write(script)
    run([args.lmp, "-in", name + ".in", "-log", name + ".lmplog", "-screen", "none", "-nocite"], wd,
        name + ".out")


def read_dump(path, columns):
    """LAMMPS text dump (sorted by id) -> {step: array [n_atoms, len(columns)]}."""
    frames = {}
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            head = lines[k + 8].split()[2:]
            idx = [head.index(c) for c in columns]
            rows = np.array([[float(x) for x in lines[k + 9 + a].split()] for a in range(n)])
            frames[step] = rows[:, idx]
            k += 9 + n
        else:
            k += 1
    return frames


def rel(a, b, scale):
    return float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a - b)))


# ---- (a), (b): two-grain collisions ------------------------------------------------------

def two_grain_lammps(particles, box, mu, steps):
    lines = ["LAMMPS data file: two grains (jammap validation)", "", "2 atoms", "1 atom types", "",
             "0 %s xlo xhi" % fmt(box[0]), "0 %s ylo yhi" % fmt(box[1]), "0 %s zlo zhi" % fmt(box[2]), "",
             "Atoms # sphere", ""]
    for k, p in enumerate(particles):
        x = p["position"]
        lines.append("%d 1 1 %s %s %s %s 0 0 0" % (k + 1, fmt(6 / math.pi), fmt(x[0]), fmt(x[1]), fmt(x[2])))
    lines += ["", "Velocities", ""]
    for k, p in enumerate(particles):
        v, w = p.get("velocity", [0, 0, 0]), p.get("angular_velocity", [0, 0, 0])
        lines.append("%d %s" % (k + 1, " ".join(fmt(c) for c in list(v) + list(w))))
    data = "\n".join(lines) + "\n"
    script = lammps_preamble("two.data", mu) + f"""pair_coeff * *
neighbor {fmt(SKIN)} bin
neigh_modify delay 0 every 1 check yes
timestep {fmt(DT)}
fix integrate all nve/sphere
dump d all custom 1 two.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz
dump_modify d sort id format float %.17g
thermo 0
run {steps}
"""
    return data, script


COLUMNS = ["x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz", "tqx", "tqy", "tqz"]


def collision(args, wd, name, particles, mu, steps):
    box = [10.0, 10.0, 10.0]
    scene = {"system": {"box": box, "particles": particles}, "contact": contact_json(mu),
             "plates": {"enabled": False}, "protocol": {"type": "none"},
             "integration": {"dt": DT, "skin": SKIN}, "stop": {"t_max": steps * DT},
             "output": {"series_interval": DT, "snapshot_interval": DT}}
    sub = os.path.join(wd, name); os.makedirs(sub, exist_ok=True)
    t0 = time.time()
    jr = JamsimRun(jamsim_run(args, sub, "jamsim", scene))
    t1 = time.time()
    data, script = two_grain_lammps(particles, box, mu, steps)
    with open(os.path.join(sub, "two.data"), "w") as f:
        f.write(data)
    lammps_run(args, sub, "lammps", script)
    t2 = time.time()
    lf = read_dump(os.path.join(sub, "two.dump"), COLUMNS)

    worst_f = worst_t = worst_v = 0.0
    contact_steps = sliding = sticking = 0
    phases = ""
    for t, step in enumerate(jr.steps):
        step = int(step)
        L = lf[step]
        force, torque, fscale, tscale, nc = jr.grain_loads(t)
        # state after the step: positions, velocities, angular velocities
        worst_v = max(worst_v, rel(jr.pos[t], L[:, 0:3], 1.0),
                      rel(jr.vel[t], L[:, 3:6], np.max(np.abs(L[:, 3:6]))),
                      rel(jr.omega[t], L[:, 6:9], max(np.max(np.abs(L[:, 6:9])), 1.0)))
        if nc[0] == 0:
            if np.max(np.abs(L[:, 9:15])) != 0:
                raise Failure("%s step %d: LAMMPS has a force, jamsim has no contact" % (name, step))
            continue
        contact_steps += 1
        worst_f = max(worst_f, rel(force, L[:, 9:12], np.max(fscale)))
        if np.max(tscale) > 0:
            worst_t = max(worst_t, rel(torque, L[:, 12:15], np.max(tscale)))
        fn = np.linalg.norm(jr.fn[t, 0]); ft = np.linalg.norm(jr.ft[t, 0])
        if ft >= mu * fn * (1 - 1e-12):
            sliding += 1; phases += "S"
        else:
            sticking += 1; phases += "s"
    # restitution: normal relative velocity after / before, along the final contact normal
    r = jr.pos[-1, 0] - jr.pos[-1, 1]
    n = r / np.linalg.norm(r)
    v0 = np.array(particles[0]["velocity"]) - np.array(particles[1]["velocity"])
    last = lf[int(jr.steps[-1])]
    e_j = -((jr.vel[-1, 0] - jr.vel[-1, 1]) @ n) / (v0 @ n)
    e_l = -((last[0, 3:6] - last[1, 3:6]) @ n) / (v0 @ n)
    return {"force": worst_f, "torque": worst_t, "state": worst_v, "contact_steps": contact_steps,
            "sliding": sliding, "sticking": sticking, "phases": phases, "e_jamsim": e_j, "e_lammps": e_l,
            "seconds": (t1 - t0, t2 - t1)}


# ---- (c): the sheared packing --------------------------------------------------------------

def packing_scene(args):
    return {"system": {"box": [8, 8, 6], "phi": 0.62, "seed": args.seed},
            "contact": contact_json(0.8),
            "plates": {"enabled": True, "spacing": 0.85, "roughness": 0.2, "top_mass": 0},
            "prepare": {"t_grow": 5, "t_relax_max": 20},
            "protocol": {"type": "constant", "sigma": args.sigma},
            "integration": {"dt": DT, "skin": SKIN}}


def packing_lammps(init, sigma, steps, dump_every):
    """LAMMPS data file and input script for the state `init` (JamsimRun.final_state):
    forces dumped at the first steps, trajectories every dump_every steps."""
    script = lammps_preamble("packing.data", 0.8) + sheared_slab(
        sigma, init["box"], init["nt"], SKIN, "neigh_modify delay 0 every 1 check yes") + f"""fix out all print 1 "$(step) $(f_plate[1][1]:%.17g) $(f_plate[1][2]:%.17g) $(f_plate[1][4]:%.17g) $(f_plate[1][5]:%.17g) $(f_plate[1][13]) $(f_plate[1][14]) $(f_freeze[1]:%.17g) $(f_freeze[2]:%.17g)" file plate.txt screen no
variable fnext equal "(step<{FIRST_STEPS})*(step+1)+(step>={FIRST_STEPS})*1000000000"
dump f grains custom 1 forces.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz
dump_modify f sort id format float %.17g every v_fnext first yes
dump t grains custom {dump_every} traj.dump id x y z ix iy iz vx vy vz
dump_modify t sort id format float %.17g
thermo 1000
thermo_style custom step atoms ke
thermo_modify lost error
run {steps}
"""
    return packing_data(init), script


def first_exceed(steps, values, thresholds):
    out = {}
    for th in thresholds:
        hit = np.nonzero(values > th)[0]
        out[th] = int(steps[hit[0]]) if len(hit) else None
    return out


def sheared_packing(args, wd):
    sub = os.path.join(wd, "packing"); os.makedirs(sub, exist_ok=True)
    scene = packing_scene(args)
    t0 = time.time()
    with open(os.path.join(sub, "prepare.json"), "w") as f:
        json.dump(scene, f, indent=1)
    run([args.jamsim, "prepare", "prepare.json", "-o", "packing.h5"], sub, "prepare.log")
    with h5py.File(os.path.join(sub, "packing.h5"), "r") as f:
        summary = json.loads(f["/jammap"].attrs["summary"])
    # Load the packing: jamsim shears it for pre_shear steps, so that the comparison starts
    # from a moving, loaded contact network (the relaxed frictionless packing has overlaps
    # of 1e-15..1e-9 D, i.e. forces at the round-off floor k_n ulp(x); docs/validation.md).
    s0 = dict(scene, stop={"t_max": args.pre_shear * DT},
              output={"series_interval": 100 * DT, "snapshot_interval": 0})
    jamsim_run(args, sub, "jamsim_preshear", s0, "packing.h5")
    t_prep = time.time() - t0
    # The common initial state, exactly as the engine starts its run from that file.
    pk = JamsimRun(os.path.join(sub, "jamsim_preshear.h5"))
    init = pk.final_state()
    ng, nb, nt = init["ng"], init["nb"], init["nt"]

    # jamsim: the first steps with a snapshot (and every contact) per step, then the long run.
    s1 = dict(scene, stop={"t_max": FIRST_STEPS * DT},
              output={"series_interval": DT, "snapshot_interval": DT})
    s2 = dict(scene, stop={"t_max": args.steps * DT},
              output={"series_interval": DT, "snapshot_interval": args.dump_every * DT})
    t0 = time.time()
    j1 = JamsimRun(jamsim_run(args, sub, "jamsim_first", s1, "jamsim_preshear.h5"))
    j2 = JamsimRun(jamsim_run(args, sub, "jamsim_long", s2, "jamsim_preshear.h5"))
    t_jam = time.time() - t0
    data, script = packing_lammps(init, args.sigma, args.steps, args.dump_every)
    with open(os.path.join(sub, "packing.data"), "w") as f:
        f.write(data)
    t0 = time.time()
    lammps_run(args, sub, "lammps", script)
    t_lmp = time.time() - t0

    # 1. forces and torques at the first steps, grain by grain
    lf = read_dump(os.path.join(sub, "forces.dump"), COLUMNS)
    # The round-off floor: LAMMPS computes the separation of a pair across a periodic
    # boundary from a ghost copy x_j + l (rounded), and the top plate's spheres as
    # xcm + R.d (rounded); jamsim uses (x_i - x_j) + shift and reference + displacement.
    # The two separations then differ by up to one unit in the last place of a coordinate,
    # ULP, and the contact forces by k_n ULP, whatever the size of the overlap.
    ulp = float(np.spacing(0.5 * float(np.max(pk.box))))
    force_rows = []
    # step 0 (the forces of the initial state, springs not advanced) when jamsim writes it
    for step in [k for k in range(0, FIRST_STEPS + 1) if k in set(int(v) for v in j1.steps)]:
        t = j1.snapshot(step)
        L = lf[step]
        force, torque, fscale, tscale, nc = j1.grain_loads(t)
        loaded = nc > 0
        if np.any(np.abs(L[~loaded, 9:15]) > 0):
            raise Failure("step %d: LAMMPS loads a grain that has no contact in jamsim" % step)
        # grains with a contact across a periodic boundary or with the top plate
        x = j1.all_positions(t)
        special = np.zeros(ng, dtype=bool)
        for i, j in j1.pairs[t]:
            if i < 0:
                continue
            if j >= ng + nb or np.any(np.abs(x[i, :2] - x[j, :2]) > 0.5 * pk.box[:2]):
                special[i] = True
                if j < ng:
                    special[j] = True
        df = np.linalg.norm(force - L[:, 9:12], axis=1)
        dtq = np.linalg.norm(torque - L[:, 12:15], axis=1)
        fr = np.where(loaded, df / np.where(loaded, fscale, 1), 0)
        tr = np.where(tscale > 0, dtq / np.where(tscale > 0, tscale, 1), 0)
        floor_units = df / np.maximum(nc, 1) / (K_N * ulp)
        tfloor_units = dtq / np.maximum(nc, 1) / (0.5 * K_N * ulp)
        inner = loaded & ~special
        ok_f = bool(np.all(df <= FORCE_TOL * fscale + FLOOR_ULPS * nc * K_N * ulp))
        ok_t = bool(np.all(dtq <= FORCE_TOL * tscale + FLOOR_ULPS * nc * 0.5 * K_N * ulp))
        force_rows.append({
            "step": step, "contacts": int(np.sum(j1.pairs[t, :, 0] >= 0)),
            "f_all": float(np.max(fr)), "t_all": float(np.max(tr)),
            "f_inner": float(np.max(fr[inner])) if np.any(inner) else 0.0,
            "t_inner": float(np.max(tr[inner])) if np.any(inner) else 0.0,
            "n_inner": int(np.sum(inner)), "n_special": int(np.sum(loaded & special)),
            "f_ulps": float(np.max(floor_units)), "t_ulps": float(np.max(tfloor_units)),
            "ok": ok_f and ok_t, "dx": float(np.max(np.abs(j1.pos[t] - L[:, 0:3])))})

    # 2. trajectories: grains every dump_every steps, the plate every step
    traj = read_dump(os.path.join(sub, "traj.dump"), ["x", "y", "z", "ix", "iy", "iz", "vx", "vy", "vz"])
    steps, dpos, dvel = [], [], []
    for t, step in enumerate(j2.steps):
        step = int(step)
        if step not in traj:
            continue
        L = traj[step]
        xj = j2.pos[t] + j2.img[t] * j2.box
        xl = L[:, 0:3] + L[:, 3:6] * j2.box
        steps.append(step)
        dpos.append(float(np.max(np.abs(xj - xl))))
        vs = max(float(np.max(np.abs(L[:, 6:9]))), 1e-300)
        dvel.append(float(np.max(np.abs(j2.vel[t] - L[:, 6:9]))) / vs)
    steps, dpos, dvel = np.array(steps), np.array(dpos), np.array(dvel)

    plate = np.loadtxt(os.path.join(sub, "plate.txt"), comments="#")
    plate = plate[plate[:, 0] >= 0]
    pl = {int(r[0]): r for r in plate}
    x0 = pl[0][1] + pl[0][5] * pk.box[0]
    p_steps, p_rel, p_abs = [], [], []
    disp_j0 = j2.plate_position[0, 0]
    for r, step in enumerate(j2.series_step):
        step = int(step)
        if step == 0 or step not in pl:
            continue
        dj = j2.plate_position[r, 0] - disp_j0
        dl = (pl[step][1] + pl[step][5] * pk.box[0]) - x0
        p_steps.append(step); p_abs.append(abs(dj - dl)); p_rel.append(abs(dj - dl) / abs(dj))
    p_steps, p_rel, p_abs = np.array(p_steps), np.array(p_rel), np.array(p_abs)
    final_disp = j2.plate_position[-1, 0] - disp_j0
    # e-folding time of the separation while it grows from 1e-12 to 1e-4 D
    grow = (dpos > 1e-12) & (dpos < 1e-4)
    efold = float(1.0 / np.polyfit(steps[grow] * DT, np.log(dpos[grow]), 1)[0]) if np.sum(grow) > 3 else float("nan")
    return {"force_rows": force_rows, "grains": ng, "bottom": nb, "top": nt, "summary": summary,
            "pos_exceed": first_exceed(steps, dpos, THRESHOLDS),
            "vel_exceed": first_exceed(steps, dvel, THRESHOLDS),
            "plate_exceed": first_exceed(p_steps, p_rel, THRESHOLDS),
            "final": (int(steps[-1]), float(dpos[-1]), float(dvel[-1]), float(p_rel[-1]), float(final_disp)),
            "curve": (steps, dpos, p_steps, p_rel), "efold": efold, "ulp": ulp,
            "seconds": (t_prep, t_jam, t_lmp)}


# ---- main --------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--workdir", help="keep the files here (default: a temporary directory, removed)")
    ap.add_argument("--steps", type=int, default=6000, help="steps of the sheared packing")
    ap.add_argument("--dump-every", type=int, default=10, help="grain trajectory sampling of (c), steps")
    ap.add_argument("--sigma", type=float, default=0.5)
    ap.add_argument("--pre-shear", type=int, default=5000, help="steps jamsim shears the packing before the comparison")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--table", metavar="PAGE",
                    help="on success, write the agreement table into PAGE's block 'agreement' (docs/validation.md)")
    args = ap.parse_args()
    started = time.time()
    if args.table:
        try:
            marked_block.read_block(args.table, agreement_table.BLOCK)
        except (OSError, marked_block.BlockError) as e:
            print("--table: %s" % e)
            return 2

    lmp = shutil.which(args.lmp)
    if lmp is None:
        print("SKIPPED: lmp not found (install Debian's lammps to run the LAMMPS validation)")
        return SKIP
    args.lmp = lmp
    args.jamsim = os.path.abspath(args.jamsim)
    wd = os.path.abspath(args.workdir) if args.workdir else tempfile.mkdtemp(prefix="jammap_lammps_")
    os.makedirs(wd, exist_ok=True)
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)
        return "ok" if ok else "FAIL"

    try:
        # (a) head-on: relative speed 1, first touch between steps (docs/physics.md §2)
        a = collision(args, wd, "headon", [
            {"position": [4.49963, 5, 5], "velocity": [0.5, 0, 0]},
            {"position": [5.51, 5, 5], "velocity": [-0.5, 0, 0]}], 0.8, 200)
        # (b) oblique, with spin: slides first, then sticks
        b = collision(args, wd, "oblique", [
            {"position": [4.5, 5, 5], "velocity": [0.5, 0.6, 0], "angular_velocity": [0, 0, 6]},
            {"position": [5.42, 5.43, 5.05], "velocity": [-0.5, 0, 0], "angular_velocity": [3, 0, -4]}], 0.3, 200)
        c = sheared_packing(args, wd)
    except Failure as e:
        print("FAIL:", e)
        print("files kept: %s" % wd)
        return 1

    with open(os.path.join(wd, "headon", "lammps.lmplog")) as f:
        version = f.readline().strip()
    print("jamsim vs %s: gran/hooke/history, k_n = %g, k_t/k_n = 2/7, gamma_n = %g, gamma_t = %g, dt = %g"
          % (version, K_N, GAMMA_N, GAMMA_T, DT))
    print()
    print("%-34s %-12s %-10s %s" % ("quantity", "measured", "tolerance", ""))
    for tag, r in (("(a) head-on", a), ("(b) oblique+spin", b)):
        print("%-34s %-12.3g %-10.0e %s" % (tag + " force, max rel", r["force"], COLLISION_TOL, check(r["force"] <= COLLISION_TOL, tag + " force")))
        print("%-34s %-12.3g %-10.0e %s" % (tag + " torque, max rel", r["torque"], COLLISION_TOL, check(r["torque"] <= COLLISION_TOL, tag + " torque")))
        print("%-34s %-12.3g %-10.0e %s" % (tag + " x, v, w, max rel", r["state"], COLLISION_TOL, check(r["state"] <= COLLISION_TOL, tag + " state")))
        print("%-34s %d steps (sliding %d, sticking %d)" % (tag + " contact", r["contact_steps"], r["sliding"], r["sticking"]))
    print("%-34s jamsim %.9f, LAMMPS %.9f, analytic %.6f" % ("(a) restitution e", a["e_jamsim"], a["e_lammps"], E_ANALYTIC))
    de = abs(a["e_jamsim"] - a["e_lammps"])
    print("%-34s %-12.3g %-10.0e %s" % ("(a) |e_jamsim - e_lammps|", de, RESTITUTION_TOL, check(de <= RESTITUTION_TOL, "restitution")))
    check(abs(a["e_jamsim"] - E_ANALYTIC) < E_DISCRETISATION, "restitution vs analytic")
    print("%-34s %-12.3g %-10.0e %s" % ("(a) e - analytic", a["e_jamsim"] - E_ANALYTIC, E_DISCRETISATION,
                                        "ok" if abs(a["e_jamsim"] - E_ANALYTIC) < E_DISCRETISATION else "FAIL"))
    print("%-34s %s (s = stuck, S = sliding at the Coulomb cap)" % ("(b) phases, jamsim", b["phases"]))
    check("sS" in b["phases"] and "Ss" in b["phases"], "(b) has stick-to-slide and slide-to-stick transitions")
    check(a["sliding"] == 0, "(a) never slides")

    s = c["summary"]
    print()
    print("(c) packing: %d grains + %d bottom + %d top plate spheres, phi = %.4f, box 8x8x6, sigma = %g, mu = 0.8"
          % (c["grains"], c["bottom"], c["top"], s["phi"], args.sigma))
    print("    per-grain total force F and torque T, jamsim vs LAMMPS, |dF|/sum|f_c| and |dT|/sum(R|f_t,c|) over")
    print("    the grain's contacts; 'inner' grains have every contact computed from identical coordinates in both")
    print("    codes, 'all' includes contacts across a periodic boundary or with the top plate; 'ulps' = |dF| per")
    print("    contact in units of k_n ULP (ULP = %.3g D, a unit in the last place of a coordinate)" % c["ulp"])
    print("    %-4s %-8s %-11s %-11s %-11s %-11s %-7s %-7s %-9s" % ("step", "contacts", "F inner", "T inner", "F all", "T all",
                                                              "F ulps", "T ulps", "max |dx|"))
    for r in c["force_rows"]:
        print("    %-4d %-8d %-11.3g %-11.3g %-11.3g %-11.3g %-7.2f %-7.2f %-9.3g" % (
            r["step"], r["contacts"], r["f_inner"], r["t_inner"], r["f_all"], r["t_all"], r["f_ulps"], r["t_ulps"], r["dx"]))
    fi = max(r["f_inner"] for r in c["force_rows"]); ti = max(r["t_inner"] for r in c["force_rows"])
    fa = max(r["f_all"] for r in c["force_rows"]); ta = max(r["t_all"] for r in c["force_rows"])
    fu = max(r["f_ulps"] for r in c["force_rows"]); tu = max(r["t_ulps"] for r in c["force_rows"])
    print("%-40s %-12.3g %-10.0e %s" % ("(c) inner grains: force, max rel", fi, FORCE_TOL, check(fi <= FORCE_TOL, "(c) inner forces")))
    print("%-40s %-12.3g %-10.0e %s" % ("(c) inner grains: torque, max rel", ti, FORCE_TOL, check(ti <= FORCE_TOL, "(c) inner torques")))
    print("%-40s %-12.3g %-10s %s" % ("(c) all grains: force, max rel", fa, "(info)", "<= 1e-9" if fa <= FORCE_TOL else "> 1e-9: floor"))
    print("%-40s %-12.3g %-10s %s" % ("(c) all grains: torque, max rel", ta, "(info)", "<= 1e-9" if ta <= FORCE_TOL else "> 1e-9: floor"))
    ok = all(r["ok"] for r in c["force_rows"])
    print("%-44s %-12s %-10s %s" % ("(c) all grains: 1e-9 rel + %d k_n ULP/contact" % FLOOR_ULPS, "%.2f/%.2f ulps" % (fu, tu),
                                    "%d ulps" % FLOOR_ULPS, check(ok, "(c) forces beyond the round-off floor")))
    print("    first step at which the difference exceeds       " + "  ".join("%-8.0e" % th for th in THRESHOLDS))
    def row(label, d):
        return "    %-48s " % label + "  ".join("%-8s" % (d[th] if d[th] is not None else ">%d" % args.steps) for th in THRESHOLDS)
    print(row("grain positions, max |dx| / D (every %d steps)" % args.dump_every, c["pos_exceed"]))
    print(row("grain velocities, max |dv| / max |v|", c["vel_exceed"]))
    print(row("plate displacement, relative (every step)", c["plate_exceed"]))
    st, dx, dv, pr, disp = c["final"]
    print("    at step %d: max |dx| = %.3g D, plate displacement %.6g D, relative difference %.3g" % (st, dx, disp, pr))
    print("    the separation grows as exp(t / %.4g tau) (fit from 1e-12 to 1e-4 D): chaotic amplification of round-off" % c["efold"])
    first = c["pos_exceed"][THRESHOLDS[0]]
    pfirst = c["plate_exceed"][THRESHOLDS[0]]
    ok = (first is None or first >= EARLIEST_1E10) and (pfirst is None or pfirst >= EARLIEST_1E10)
    print("%-34s %-12s %-10s %s" % ("(c) agree to 1e-10 up to step", "%s/%s" % (first, pfirst), ">= %d" % EARLIEST_1E10,
                                    check(ok, "(c) trajectories part too early")))
    tp, tj, tl = c["seconds"]
    print()
    print("wall: prepare %.1f s, jamsim %.1f s, LAMMPS %.1f s; collisions %.1f s" % (tp, tj, tl, sum(a["seconds"]) + sum(b["seconds"])))
    print("files: %s%s" % (wd, "" if args.workdir or failures else " (removed)"))
    if failures:
        print("FAIL: " + "; ".join(failures))
        return 1
    if not args.workdir:
        shutil.rmtree(wd, ignore_errors=True)
    if args.table:
        # the page's table is this run's numbers, written only when every check passed
        marked_block.replace_block(args.table, agreement_table.BLOCK, agreement_table.markdown(
            a, b, c, args, lammps=version, total_seconds=time.time() - started, thresholds=THRESHOLDS))
        print("wrote the agreement table into %s" % args.table)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
