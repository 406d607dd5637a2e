#!/usr/bin/python3
"""LAMMPS' own unit test of gran/hooke/history, run through jamsim as a scene.

Provenance: the configuration is that of LAMMPS' regression test
`unittest/force-styles/tests/atomic-pair-gran_hooke_history.yaml` (lammps/lammps): its
`pre_commands` (32 atoms of an fcc lattice at density 0.8442 in a 2x2x2 periodic box,
displaced at random by up to 0.05, diameter 1.25, mass 1, velocities at temperature 3)
and its `pair_style gran/hooke/history 1000.0 NULL 50.0 NULL 0.5 1 limit_damping`
(k_n = 1000, k_t = 2/7 k_n, gamma_n = 50, gamma_t = gamma_n/2 = 25, mu = 0.5). Nothing
is copied from the file: LAMMPS (Debian's `lmp`) regenerates the state and the
reference forces and torques from those commands here, at the first force evaluation
and after steps of fix nve/sphere. Debian's LAMMPS (29 Sep 2021) gives the yaml's
init_forces to all 17 digits.

jamsim gets the same state as a scene (docs/scene.md): explicit particles in a box
periodic in z (`system.periodic_z`), `contact.limit_damping`, `contact.first_contact`
"zero" (LAMMPS' rule for a contact whose dashpot exceeds the cap before it has a spring),
no plates, no protocol. jamsim's unit of length is the grain diameter, so lengths are
divided by 1.25 on the way in and forces multiplied by 1.25, torques by 1.25^2 on the
way out (the Hookean law is linear in length; masses and time are the same). Forces
and torques are summed from the run file's contact records.

Cases: the unit test as it is; without limit_damping; with frozen rotation (LAMMPS'
fix nve instead of nve/sphere: spheres at rest never turn); and a negative control, the
unit test with jamsim's default first-contact rule ("cap"), which must differ from
LAMMPS (it caps and keeps a spring where LAMMPS sets F_t = 0).

Usage: lammps_unit_test.py --jamsim PATH [--lmp lmp] [--workdir DIR]
Exits 77 with 'SKIPPED: lmp not found' when LAMMPS is not installed (ctest: skip).
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from lammps_bridge import Failure, fmt, run  # noqa: E402

SKIP = 77
DIAMETER = 1.25        # the unit test's grains; jamsim's unit of length
DT = 0.005             # LAMMPS' lj default time step, stated explicitly
STEPS = 4              # as LAMMPS' run test
LONG_STEPS = 200       # a longer stretch (a multiple of STEPS): round-off amplified by the dynamics
TOL = 1e-12            # relative, per atom: |dF| <= TOL |F| (and the same for torques)
# After LONG_STEPS the dashpots have taken nearly all the energy: the net forces are
# 1e-5 to 1e-11 of the contact forces that cancel in them, so a net force is compared on
# the scale of what it is the sum of (sum over the atom's contacts of |F_c|, and R |F_t|
# for torques), with the same tolerance.
LONG_TOL = 1e-12

# The unit test's pre_commands, as LAMMPS input (see the docstring for their source).
PRE_COMMANDS = """units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton off off
lattice fcc 0.8442
region box block 0 2 0 2 0 2
create_box 1 box
create_atoms 1 box
displace_atoms all random 0.05 0.05 0.05 623426
set group all diameter 1.25
set group all mass 1.0
velocity all create 3.0 4534624 loop geom
"""

CASES = {
    # name: (limit_damping, jamsim first_contact, frozen rotation, fixed atoms, must agree with LAMMPS)
    "unit_test": (True, "zero", False, (), True),
    "no_limit_damping": (False, "zero", False, (), True),
    # LAMMPS' fix nve on spheres at rest: they never turn (integration.grain_rotation "frozen")
    "frozen_rotation": (True, "zero", True, (), True),
    # atoms 1-4 held by LAMMPS' fix freeze (velocities set to zero first), fixed grains in
    # jamsim: the mobile atoms' forces and torques are compared
    "fixed_grains": (True, "zero", False, (1, 2, 3, 4), True),
    "cap_rule_differs": (True, "cap", False, (), False),
}

COLUMNS = "id x y z vx vy vz fx fy fz tqx tqy tqz"


def read_dump(path):
    with open(path) as f:
        lines = f.read().split("\n")
    n = int(lines[3])
    box = float(lines[5].split()[1]) - float(lines[5].split()[0])
    rows = np.array([[float(x) for x in lines[9 + a].split()] for a in range(n)])
    return box, rows[np.argsort(rows[:, 0])]


def lammps(args, wd, name, limit_damping, frozen, fixed):
    # One `run`: a second one would start with a set-up force evaluation at the full-step
    # velocities (the run's evaluations see half-step ones, as jamsim's do), which feeds
    # the next half-kick and rescales capped shear histories; the trajectories would part
    # at O(1) within a few steps (measured: 3 relative at step 10 after run 4 + run 196).
    dumps = f"""write_dump all custom {name}.0.dump {COLUMNS} modify format float %.17g sort id
fix 1 all {'nve' if frozen else 'nve/sphere'}
dump d all custom {STEPS} {name}.*.dump {COLUMNS}
dump_modify d format float %.17g sort id
run {LONG_STEPS} post no
"""
    freeze = ""
    if fixed:
        freeze = (f"group fixed id {' '.join(str(i) for i in fixed)}\nvelocity fixed set 0 0 0\n"
                  "fix 2 fixed freeze\n")
    script = (PRE_COMMANDS + freeze + f"timestep {fmt(DT)}\n"
              + f"pair_style gran/hooke/history 1000.0 NULL 50.0 NULL 0.5 1{' limit_damping' if limit_damping else ''}\n"
              + "pair_coeff * *\nrun 0 post no\n" + dumps)
    with open(os.path.join(wd, name + ".in"), "w") as f:
        f.write(script)
    run([args.lmp, "-in", name + ".in", "-log", name + ".lmplog", "-screen", "none", "-nocite"], wd, name + ".out")
    return {k: read_dump(os.path.join(wd, f"{name}.{k}.dump")) for k in (0, STEPS, LONG_STEPS)}


def jamsim_scene(box, rows, limit_damping, first_contact, frozen, fixed):
    s = 1.0 / DIAMETER
    particles = []
    for r in rows:
        p = {"position": [x * s for x in r[1:4]]}
        if int(r[0]) in fixed:
            p["fixed"] = True
        else:
            p["velocity"] = [v * s for v in r[4:7]]
        particles.append(p)
    return {
        "system": {"box": [box * s] * 3, "periodic_z": True, "particles": particles},
        "contact": {"k_n": 1000.0, "kt_over_kn": 2.0 / 7.0, "gamma_n": 50.0, "gamma_t": 25.0, "mu": 0.5,
                    "cap": "total", "rotation": "project", "limit_damping": limit_damping,
                    "first_contact": first_contact},
        "plates": {"enabled": False},
        "protocol": {"type": "none"},
        "integration": {"dt": DT, "skin": 0.2, "grain_rotation": "frozen" if frozen else "free"},
        "stop": {"t_max": LONG_STEPS * DT},
        "output": {"series_interval": DT, "snapshot_interval": DT},
    }


def jamsim_forces(path, lammps_ids):
    """{step: (forces, torques, force scale, torque scale)} in LAMMPS units, summed from
    the contact records; the scales are per atom, sum of |F_c| and of R |F_t,c|. Rows in
    jamsim's id order (mobile grains, then fixed grains) are put back in LAMMPS' order
    `lammps_ids` (the LAMMPS id of each jamsim id)."""
    out = {}
    with h5py.File(path, "r") as h5:
        g = h5["particles/grains"]
        pos, steps = g["position/value"][()], g["position/step"][()]
        box = g["box/edges"][()]
        pairs = h5["connectivity/contacts/value"][()]
        fn = h5["observables/contacts/normal_force/value"][()]
        ft = h5["observables/contacts/tangential_force/value"][()]
        count = h5["observables/contacts/count/value"][()]
        fixed = h5["particles/fixed_grains/position"][()] if "particles/fixed_grains" in h5 else np.zeros((0, 3))
    pos = np.concatenate([pos, np.repeat(fixed[None], len(pos), axis=0)], axis=1)
    n = pos.shape[1]
    order = np.argsort(lammps_ids)
    for k, step in enumerate(steps):
        f, t = np.zeros((n, 3)), np.zeros((n, 3))
        fs, ts = np.zeros(n), np.zeros(n)
        for c in range(int(count[k])):
            i, j = pairs[k, c]
            r = pos[k, i] - pos[k, j]
            r -= box * np.round(r / box)  # minimum image, all three periodic
            nrm = r / np.linalg.norm(r)
            f[i] += fn[k, c] + ft[k, c]
            f[j] -= fn[k, c] + ft[k, c]
            tq = np.cross(nrm, ft[k, c])
            t[i] -= 0.5 * tq  # lever arm R = D/2 = 0.5 in jamsim's units
            t[j] -= 0.5 * tq
            for a in (i, j):
                fs[a] += np.linalg.norm(fn[k, c] + ft[k, c])
                ts[a] += 0.5 * np.linalg.norm(ft[k, c])
        out[int(step)] = (f[order] * DIAMETER, t[order] * DIAMETER ** 2, fs[order] * DIAMETER,
                          ts[order] * DIAMETER ** 2)
    return out, int(count[0])


def worst(got, ref, scale=None):
    """Largest per-atom |got - ref| / scale, the scale being |ref| unless given."""
    norm = np.linalg.norm(ref, axis=1) if scale is None else scale
    return float(np.max(np.linalg.norm(got - ref, axis=1) / np.where(norm > 0, norm, 1.0)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--workdir")
    args = ap.parse_args()
    if shutil.which(args.lmp) is None:
        print("SKIPPED: lmp not found")
        return SKIP
    wd = args.workdir or tempfile.mkdtemp(prefix="jamsim_lammps_unit_")
    os.makedirs(wd, exist_ok=True)
    failures = []
    print(f"{'case':<18} {'step':>5} {'contacts':>8} {'force rel':>10} {'torque rel':>10}  verdict"
          f"  (step {LONG_STEPS}: relative to the atom's summed contact forces)")
    for name, (limit_damping, first_contact, frozen, fixed, agree) in CASES.items():
        ref = lammps(args, wd, name, limit_damping, frozen, fixed)
        box, rows = ref[0]
        scene = os.path.join(wd, name + ".json")
        with open(scene, "w") as f:
            json.dump(jamsim_scene(box, rows, limit_damping, first_contact, frozen, fixed), f, indent=1)
        run([args.jamsim, "run", name + ".json", "-o", name + ".h5"], wd, name + ".log")
        ids = [int(i) for i in rows[:, 0]]
        lammps_ids = [i for i in ids if i not in fixed] + [i for i in ids if i in fixed]
        got, contacts = jamsim_forces(os.path.join(wd, name + ".h5"), lammps_ids)
        mobile = np.array([int(i) not in fixed for i in rows[:, 0]])
        for step, tol in ((0, TOL), (STEPS, TOL), (LONG_STEPS, LONG_TOL)):
            if not agree and step != 0:
                continue
            lf, lt = ref[step][1][mobile, 7:10], ref[step][1][mobile, 10:13]
            jf, jt, fscale, tscale = (a[mobile] for a in got[step])
            if step == LONG_STEPS:
                ef, et = worst(jf, lf, fscale), worst(jt, lt, tscale)
            else:
                ef, et = worst(jf, lf), worst(jt, lt)
            ok = (ef <= tol and et <= tol) if agree else (ef > 1e-3 or et > 1e-3)
            print(f"{name:<18} {step:>5} {contacts:>8} {ef:>10.2e} {et:>10.2e}  "
                  f"{'ok' if ok else 'FAIL'} ({'<=' if agree else 'must differ, >'} {tol if agree else 1e-3:g})")
            if not ok:
                failures.append(f"{name} step {step}")
    if failures:
        print("FAIL: " + ", ".join(failures) + f" (files in {wd})")
        return 1
    print("PASS")
    if not args.workdir:
        shutil.rmtree(wd)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print("FAIL: " + str(e))
        sys.exit(1)
