#!/usr/bin/python3
"""A bidisperse slab (50:50 at diameter ratio 1.4) in jamsim and in LAMMPS (gran/hooke/history).

jamsim prepares a small bidisperse packing between rough plates and loads it by shearing
for a few steps; that state is exported to a LAMMPS data file with each grain's diameter
and mass (small grains D = 1, m = 1; large D = 1.4, m = 1.4^3: docs/scene.md, "Grain
sizes") and both codes shear it on. Compared (docs/validation.md):

  1. per-grain contact forces and torques at the first steps (the pair's radii in the
     overlap and the lever arms, the pair's reduced mass in the dashpot), relative to
     the sum of contact force magnitudes on the grain, with the round-off floor of
     compare_lammps.py (c);
  2. positions after TRAJECTORY_STEPS steps.

Usage: compare_bidisperse.py --jamsim PATH [--lmp lmp] [--workdir DIR]
Exits 77 with 'SKIPPED: lmp not found' when LAMMPS is not installed (ctest: a skip).
"""
import argparse
import json
import math
import os
import shutil
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from lammps_bridge import DT, K_N, SKIN, Failure, JamsimRun, contact_json, fmt, lammps_preamble, run  # noqa: E402

FORCE_TOL = 1e-9       # relative per-grain force / torque agreement at the first steps
FLOOR_ULPS = 4         # absolute allowance per contact, in k_n x ULP of a coordinate
FIRST_STEPS = 10
TRAJECTORY_STEPS = 200
POSITION_TOL = 1e-10   # D, after TRAJECTORY_STEPS
RATIO = 1.4
SIGMA = 0.5
SKIP = 77


def scene(seed):
    return {"system": {"box": [6, 6, 4], "phi": 0.68, "seed": seed, "size_distribution": "bidisperse",
                       "small_fraction": 0.5, "size_ratio": RATIO},
            "contact": contact_json(0.8),
            "plates": {"enabled": True, "spacing": 0.85, "roughness": 0.2, "top_mass": 0},
            "prepare": {"t_grow": 2, "t_relax_max": 2},
            "protocol": {"type": "constant", "sigma": SIGMA},
            "integration": {"dt": DT, "skin": SKIN}}


def jamsim(args, wd, name, sc, packing):
    with open(os.path.join(wd, name + ".json"), "w") as f:
        json.dump(sc, f, indent=1)
    run([args.jamsim, "run", name + ".json", "--from", packing, "-o", name + ".h5"], wd, name + ".log")
    return os.path.join(wd, name + ".h5")


def diameters_and_masses(path):
    with h5py.File(path, "r") as f:
        return np.array(f["/particles/grains/diameter"][()]), np.array(f["/particles/grains/mass"][()])


def data_file(init, diameter):
    """The state as a LAMMPS data file: small grains type 1, large type 4, bottom plate 2,
    top plate 3; diameters as jamsim has them (masses are set in the script)."""
    box, x, img, v, w = init["box"], init["x"], init["img"], init["v"], init["w"]
    ng, nb, nt = init["ng"], init["nb"], init["nt"]
    n = ng + nb + nt
    lines = ["LAMMPS data file: jamsim bidisperse packing (jammap validation)", "", "%d atoms" % n, "4 atom types", "",
             "0 %s xlo xhi" % fmt(box[0]), "0 %s ylo yhi" % fmt(box[1]), "-2 %s zlo zhi" % fmt(box[2] + 2), "",
             "Atoms # sphere", ""]
    for k in range(n):
        if k < ng:
            typ, d = (1 if diameter[k] == 1.0 else 4), diameter[k]
            ix, iy = int(img[k][0]), int(img[k][1])
        else:
            typ, d, ix, iy = (2 if k < ng + nb else 3), 1.0, 0, 0
        lines.append("%d %d %s 1 %s %s %s %d %d 0" % (k + 1, typ, fmt(d), fmt(x[k][0]), fmt(x[k][1]), fmt(x[k][2]), ix, iy))
    lines += ["", "Velocities", ""]
    for k in range(n):
        if k < ng:
            vv = list(v[k]) + list(w[k])
        elif k >= ng + nb:
            vv = [init["plate_v"][0], init["plate_v"][1], 0.0, 0, 0, 0]
        else:
            vv = [0.0] * 6
        lines.append("%d %s" % (k + 1, " ".join(fmt(c) for c in vv)))
    return "\n".join(lines) + "\n"


def lammps_script(init, steps):
    fx = SIGMA * init["box"][0] * init["box"][1] / init["nt"]
    return lammps_preamble("slab.data", 0.8) + f"""set type 4 mass {fmt(RATIO * RATIO * RATIO)}
group grains type 1 4
group bottom type 2
group top type 3
pair_coeff * *
neighbor {fmt(SKIN)} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
timestep {fmt(DT)}
fix freeze bottom freeze
fix push top addforce {fmt(fx)} 0.0 0.0
fix plate top rigid single force * on on off torque * off off off
fix integrate grains nve/sphere
variable fnext equal "(step<{FIRST_STEPS})*(step+1)+(step>={FIRST_STEPS})*1000000000"
dump f grains custom 1 forces.dump id x y z ix iy iz fx fy fz tqx tqy tqz mass radius
dump_modify f sort id format float %.17g every v_fnext first yes
dump t grains custom {steps} traj.dump id x y z ix iy iz
dump_modify t sort id format float %.17g
thermo_modify lost error
run {steps}
"""


def read_dump(path):
    frames, lines, k = {}, open(path).read().split("\n"), 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            head = lines[k + 8].split()[2:]
            rows = np.array([[float(x) for x in lines[k + 9 + a].split()] for a in range(n)])
            frames[step] = {c: rows[:, i] for i, c in enumerate(head)}
            k += 9 + n
        else:
            k += 1
    return frames


def grain_loads(j, t, radius):
    """Per-grain force and torque from jamsim's contact records at snapshot t, with each
    grain's own lever arm (plate spheres: 1/2), and the scales they are compared with."""
    n, x = j.n, j.all_positions(t)
    force, torque = np.zeros((n, 3)), np.zeros((n, 3))
    fscale, tscale, nc = np.zeros(n), np.zeros(n), np.zeros(n, dtype=int)
    for c in range(j.pairs.shape[1]):
        a, b = (int(v) for v in j.pairs[t, c])
        if a < 0:
            continue
        f, ft = j.fn[t, c] + j.ft[t, c], j.ft[t, c]
        r = x[a] - x[b]
        for ax in range(2):
            r[ax] -= j.box[ax] * round(r[ax] / j.box[ax])
        nrm = r / math.sqrt(r @ r)
        ra, rb = radius[a], (radius[b] if b < n else 0.5)
        mag, tm = math.sqrt(f @ f), math.sqrt(ft @ ft)
        force[a] += f; torque[a] += -ra * np.cross(nrm, ft); fscale[a] += mag; tscale[a] += ra * tm; nc[a] += 1
        if b < n:
            force[b] -= f; torque[b] += -rb * np.cross(nrm, ft); fscale[b] += mag; tscale[b] += rb * tm; nc[b] += 1
    return force, torque, fscale, tscale, nc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--workdir")
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()
    if shutil.which(args.lmp) is None:
        print("SKIPPED: lmp not found")
        return SKIP
    args.jamsim = os.path.abspath(args.jamsim)
    if args.workdir:
        os.makedirs(args.workdir, exist_ok=True)
        return compare(args, args.workdir)
    with tempfile.TemporaryDirectory(prefix="jammap_bidisperse_") as wd:
        return compare(args, wd)


def compare(args, wd):
    sc = scene(args.seed)
    with open(os.path.join(wd, "prepare.json"), "w") as f:
        json.dump(sc, f, indent=1)
    run([args.jamsim, "prepare", "prepare.json", "-o", "packing.h5"], wd, "prepare.log")
    # Loaded and moving: 200 steps of shear before the comparison starts.
    pre = jamsim(args, wd, "preshear", dict(sc, stop={"t_max": 200 * DT}, output={"series_interval": 100 * DT}),
                 "packing.h5")
    init = JamsimRun(pre).final_state()
    diameter, mass = diameters_and_masses(pre)
    ng = init["ng"]
    small = int(np.sum(diameter == 1.0))
    if not (np.all((diameter == 1.0) | (diameter == RATIO)) and 0 < small < ng):
        raise Failure("the packing is not bidisperse: %d of %d grains small" % (small, ng))
    if not np.array_equal(mass, diameter ** 3):
        raise Failure("run file masses are not d^3")
    first = JamsimRun(jamsim(args, wd, "first", dict(sc, stop={"t_max": FIRST_STEPS * DT},
                                                      output={"series_interval": DT, "snapshot_interval": DT}), pre))
    traj = JamsimRun(jamsim(args, wd, "trajectory", dict(sc, stop={"t_max": TRAJECTORY_STEPS * DT},
                                                          output={"series_interval": DT}), pre))
    with open(os.path.join(wd, "slab.data"), "w") as f:
        f.write(data_file(init, diameter))
    with open(os.path.join(wd, "lammps.in"), "w") as f:
        f.write(lammps_script(init, TRAJECTORY_STEPS))
    run([args.lmp, "-in", "lammps.in", "-log", "lammps.log", "-screen", "none", "-nocite"], wd, "lammps.out")
    dump = read_dump(os.path.join(wd, "forces.dump"))

    failures = []
    radius = 0.5 * diameter
    L0 = dump[0]
    if not (np.array_equal(L0["radius"], radius) and np.array_equal(L0["mass"], mass)):
        failures.append("LAMMPS' radii or masses differ from the run file's")
    ulp = float(np.spacing(0.5 * float(np.max(init["box"]))))
    worst_f = worst_t = 0.0
    contacts = []
    large_small = 0
    for step in range(0, FIRST_STEPS + 1):
        t = first.snapshot(step)
        L = dump[step]
        lf = np.stack([L["fx"], L["fy"], L["fz"]], axis=1)
        lt = np.stack([L["tqx"], L["tqy"], L["tqz"]], axis=1)
        force, torque, fscale, tscale, nc = grain_loads(first, t, radius)
        df, dt = np.linalg.norm(force - lf, axis=1), np.linalg.norm(torque - lt, axis=1)
        if not np.all(df <= FORCE_TOL * fscale + FLOOR_ULPS * nc * K_N * ulp):
            failures.append("step %d: a grain's force differs (max %.3g of its scale)" % (step, np.max(df / np.maximum(fscale, 1e-300))))
        if not np.all(dt <= FORCE_TOL * tscale + FLOOR_ULPS * nc * 0.5 * K_N * ulp):
            failures.append("step %d: a grain's torque differs (max %.3g of its scale)" % (step, np.max(dt / np.maximum(tscale, 1e-300))))
        loaded = nc > 0
        worst_f = max(worst_f, float(np.max(df[loaded] / fscale[loaded])))
        worst_t = max(worst_t, float(np.max(np.where(tscale > 0, dt / np.maximum(tscale, 1e-300), 0))))
        pairs = first.pairs[t]
        pairs = pairs[pairs[:, 0] >= 0]
        contacts.append(len(pairs))
        if step == 0:
            large_small = int(sum(1 for a, b in pairs if b < ng and diameter[a] != diameter[b]))
    if large_small == 0:
        failures.append("no small-large contact at step 0: the comparison would not test the pair radii")
    last = read_dump(os.path.join(wd, "traj.dump"))[TRAJECTORY_STEPS]
    lx = np.stack([last["x"], last["y"], last["z"]], axis=1) + np.stack([last["ix"], last["iy"], last["iz"]], axis=1) * traj.box
    jx = traj.pos[-1] + traj.img[-1] * traj.box
    dpos = float(np.max(np.abs(jx - lx)))
    if not dpos <= POSITION_TOL:
        failures.append("positions after %d steps differ by %.3g D (> %g)" % (TRAJECTORY_STEPS, dpos, POSITION_TOL))
    print("bidisperse slab: %d grains (%d small, %d large at ratio %g), %d-%d contacts (%d small-large at step 0)"
          % (ng, small, ng - small, RATIO, min(contacts), max(contacts), large_small))
    print("  forces at steps 0-%d: worst relative %.2e; torques %.2e (tolerance %g + %d k_n ULP per contact)"
          % (FIRST_STEPS, worst_f, worst_t, FORCE_TOL, FLOOR_ULPS))
    print("  positions after %d steps: max |x_jamsim - x_lammps| = %.2e D (tolerance %g)" % (TRAJECTORY_STEPS, dpos, POSITION_TOL))
    for f in failures:
        print("FAIL " + f)
    print("PASS" if not failures else "FAILED")
    return 1 if failures else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print("FAIL " + str(e))
        sys.exit(1)
