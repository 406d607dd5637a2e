#!/usr/bin/python3
"""Print a short summary of a jamsim run file (H5MD 1.1), using h5py only."""
import json
import os
import sys

import h5py
import numpy as np


def read_timing(path, f):
    """jamsim's wall clock: RUN.timing.json beside the file (older files: /jammap/timing)."""
    sidecar = (path[:-3] if path.endswith(".h5") else path) + ".timing.json"
    if os.path.exists(sidecar):
        with open(sidecar) as s:
            return json.load(s)
    return json.loads(f["jammap/timing"].attrs["profile"]) if "jammap/timing" in f else {}


def main(path):
    with h5py.File(path, "r") as f:
        h5md = f["h5md"]
        creator = h5md["creator"].attrs
        text = lambda v: v.decode() if isinstance(v, bytes) else str(v)  # fixed-length strings
        print(f"{path}: H5MD {tuple(int(x) for x in h5md.attrs['version'])}, "
              f"created by {text(creator['name'])} {text(creator['version'])}")
        summary = json.loads(f["jammap"].attrs["summary"])
        timing = read_timing(path, f)
        obs = f["observables"]
        t = obs["plate_velocity/time"][:]
        x = obs["plate_position/value"][:, 0]
        v = obs["plate_velocity/value"][:, 0]
        z = obs["mean_contact_number/value"][:]
        n = summary["grains"]
        if "phi" in summary:
            print(f"  {n} grains, phi = {summary['phi']:.4f} (bulk {summary['phi_bulk']:.4f})")
        print(f"  t = {t[-1]:.4g} tau in {summary['steps']} steps of {summary['dt']:.3g} tau;"
              f" stop: {summary['stop_reason']}")
        print(f"  top plate: x = {x[-1]:.6g} D, v = {v[-1]:.4g} D/tau "
              f"(max v {np.max(np.abs(v)):.4g}); Z = {z[-1]:.3f}")
        if "particle_steps_per_second" in timing:
            print(f"  cost: {timing['wall_seconds']:.3g} s, "
                  f"{timing['particle_steps_per_second']:.3g} particle-steps/s "
                  f"({timing['particles_counted']})")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: summarize_run.py RUN.h5")
    main(sys.argv[1])
