#!/usr/bin/python3
"""jamana export, read back by a reader that is not ours (ASE's extended XYZ reader).

Runs a small frictional slab between plates with jamsim (snapshots every 0.1 tau),
exports it with `jamana export`, opens the export with ase.io.read and checks every
frame against the run file read with h5py: positions, radii, velocities and angular
velocities of the grains exactly (%.17g round-trips), the plates' spheres where the
top plate's motion puts them, and the forces as the sum of the snapshot's contact
forces (action on i, reaction on j). Also: one snapshot with --snapshot, and bad usage.

Usage: export_ase.py --jamsim PATH --jamana PATH
Exits 77 (ctest SKIP) when ASE is not installed (./jammap.sh installs python3-ase).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

try:
    import ase.io
except ImportError:
    print("SKIPPED: python3-ase not installed")
    sys.exit(77)

SCENE = {
    "fidelity": "draft",
    "system": {"box": [4, 4, 3], "phi": 0.62, "seed": 3},
    "contact": {"mu": 0.5},
    "prepare": {"t_grow": 2, "t_relax_max": 1},
    "protocol": {"type": "constant", "sigma": 0.5},
    "stop": {"t_max": 0.3},
    "output": {"snapshot_interval": 0.1},
}


def fail(what):
    print("FAIL: " + what)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--jamsim", required=True)
    ap.add_argument("--jamana", required=True)
    args = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="jamana_export_")
    scene = os.path.join(wd, "slab.json")
    with open(scene, "w") as f:
        json.dump(SCENE, f)
    run = os.path.join(wd, "slab.h5")
    subprocess.run([args.jamsim, "run", scene, "-o", run], check=True, stdout=subprocess.DEVNULL)
    xyz = os.path.join(wd, "slab.xyz")
    subprocess.run([args.jamana, "export", run, "-o", xyz], check=True)
    frames = ase.io.read(xyz, index=":", format="extxyz")

    with h5py.File(run, "r") as h5:
        g = h5["particles/grains"]
        pos, vel, omega = g["position/value"][()], g["velocity/value"][()], g["angular_velocity/value"][()]
        diam = g["diameter"][()]
        times = g["position/time"][()]
        bottom = h5["particles/bottom_plate/position"][()]
        top_ref = h5["particles/top_plate/position"][()]
        top_frac = h5["particles/top_plate/motion_fraction/value"][()]
        top_vel = h5["particles/top_plate/motion_velocity/value"][()]
        pairs = h5["connectivity/contacts/value"][()]
        fn = h5["observables/contacts/normal_force/value"][()]
        ft = h5["observables/contacts/tangential_force/value"][()]
        count = h5["observables/contacts/count/value"][()]
        box = g["box/edges"][()]
    n, nb, nt = pos.shape[1], len(bottom), len(top_ref)
    if len(frames) != len(times) or len(frames) < 3:
        fail(f"{len(frames)} frames read, the run file has {len(times)} snapshots")
    contacts_seen = 0
    for k, atoms in enumerate(frames):
        if len(atoms) != n + nb + nt:
            fail(f"frame {k}: {len(atoms)} particles, expected {n + nb + nt}")
        if not np.array_equal(np.diag(atoms.cell[:]), box) or list(atoms.pbc) != [True, True, False]:
            fail(f"frame {k}: cell {atoms.cell[:]} pbc {atoms.pbc}")
        if atoms.info["Time"] != times[k]:
            fail(f"frame {k}: Time {atoms.info['Time']} != {times[k]}")
        kind = atoms.arrays["kind"]
        if list(kind) != ["grain"] * n + ["bottom"] * nb + ["top"] * nt:
            fail(f"frame {k}: kinds out of order")
        p, r = atoms.get_positions(), atoms.arrays["radius"]
        v, w = atoms.arrays["velo"], atoms.arrays["omega"]
        if not (np.array_equal(p[:n], pos[k]) and np.array_equal(v[:n], vel[k]) and np.array_equal(w[:n], omega[k])
                and np.array_equal(r[:n], diam / 2)):
            fail(f"frame {k}: grains differ from the run file")
        top_pos = top_ref.copy()
        top_pos[:, :2] = np.mod(top_pos[:, :2] + top_frac[k], box[:2])
        if not (np.array_equal(p[n:n + nb], bottom) and np.allclose(p[n + nb:], top_pos, rtol=0, atol=1e-12)):
            fail(f"frame {k}: plate spheres misplaced")
        if not (np.all(v[n:n + nb] == 0) and np.array_equal(v[n + nb:, :2], np.tile(top_vel[k], (nt, 1)))):
            fail(f"frame {k}: plate velocities")
        if not np.all(r[n:] == 0.5):
            fail(f"frame {k}: plate radii")
        expect = np.zeros((n + nb + nt, 3))
        m = int(count[k])
        contacts_seen += m
        for c in range(m):
            i, j = pairs[k, c]
            f = fn[k, c] + ft[k, c]
            expect[i] += f
            expect[j] -= f
        got = atoms.get_forces()
        scale = max(1e-300, np.abs(expect).max())
        if np.abs(got - expect).max() > 1e-14 * scale:
            fail(f"frame {k}: forces differ from the contacts' sum by {np.abs(got - expect).max()}")
    if contacts_seen == 0:
        fail("no contact in any snapshot: the force check checked nothing")

    one = os.path.join(wd, "last.xyz")
    subprocess.run([args.jamana, "export", run, "-o", one, "--snapshot", "-1"], check=True)
    last = ase.io.read(one, index=":", format="extxyz")
    if len(last) != 1 or not np.array_equal(last[0].get_positions(), frames[-1].get_positions()):
        fail("--snapshot -1 is not the last frame")
    bad = subprocess.run([args.jamana, "export", run], capture_output=True, text=True)
    if bad.returncode != 2 or bad.stderr.count("\n") != 1 or "-o" not in bad.stderr:
        fail(f"export without -o: exit {bad.returncode}, {bad.stderr!r}")
    print(f"PASS: {len(frames)} frames, {n} grains, {nb + nt} plate spheres, {contacts_seen} contacts read by ASE")


if __name__ == "__main__":
    main()
