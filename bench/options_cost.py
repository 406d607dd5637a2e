#!/usr/bin/python3
"""What the scene options of issue 18 cost: nothing when they are off, and what when on.

  /usr/bin/python3 bench/options_cost.py --old OLD_JAMSIM --new NEW_JAMSIM [--reps 7] [--steps 3000]

  a. prepares one packing with NEW (16x16x8, phi = 0.62, the `paper` contact law);
  b. shears it at sigma = 0.5, mu = 0.8 from that packing with OLD and NEW alternately
     (OLD NEW OLD NEW ...), the same scene, and prints the median of the paired
     ratios NEW/OLD of each run's loop time (/jammap/timing wall_seconds) with its
     range: a scene that uses none of the options must cost what it did;
  c. runs NEW with each option switched on (limit_damping; first_contact "zero" with
     gamma_t = 25 and the same scene otherwise; grain_rotation "frozen"), paired with
     NEW's default run, and prints those ratios too.

Both jamsims run on one thread, pinned to one core (taskset -c 0) when taskset exists.
Nothing is asserted: the figures are printed (docs/architecture.md, "Disabled means absent").
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile

import h5py

BASE = {
    "fidelity": "paper",
    "system": {"box": [16, 16, 8], "phi": 0.62, "seed": 11},
    "contact": {"mu": 0.8},
    "prepare": {"t_grow": 2, "t_relax_max": 2},
    "protocol": {"type": "constant", "sigma": 0.5},
    "output": {"series_interval": 0.05},
}

OPTIONS = {
    "limit_damping": {"contact": {"mu": 0.8, "limit_damping": True}},
    "first_contact_zero_gamma_t25": {"contact": {"mu": 0.8, "first_contact": "zero", "gamma_t": 25}},
    "gamma_t25_cap": {"contact": {"mu": 0.8, "gamma_t": 25}},
    "grain_rotation_frozen": {"integration": {"grain_rotation": "frozen"}},
}


def scene(steps, extra=None):
    s = json.loads(json.dumps(BASE))
    s["stop"] = {"t_max": steps * 9.9424e-5}  # paper dt = t_c/50 = 9.9424e-5
    for key, value in (extra or {}).items():
        s[key] = value
    return s


def wall(path):
    with h5py.File(path, "r") as h5:
        profile = json.loads(h5["jammap/timing"].attrs["profile"])
    return profile["wall_seconds"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    pin = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    wd = tempfile.mkdtemp(prefix="jammap_options_cost_")

    def write(name, s):
        path = os.path.join(wd, name + ".json")
        with open(path, "w") as f:
            json.dump(s, f)
        return path

    def run(exe, scene_path, out):
        subprocess.run(pin + [exe, "run", scene_path, "--from", "packing.h5", "-o", out], cwd=wd, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return wall(os.path.join(wd, out))

    subprocess.run([args.new, "prepare", write("prep", scene(1)), "-o", "packing.h5"], cwd=wd, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    default = write("default", scene(args.steps))
    # The old jamsim does not know the new fields: its scene is the default one.
    ratios, old_t, new_t = [], [], []
    for r in range(args.reps):
        a = run(args.old, default, "old.h5")
        b = run(args.new, default, "new.h5")
        old_t.append(a)
        new_t.append(b)
        ratios.append(b / a)
    print(f"steps {args.steps}, {args.reps} paired repetitions, one thread{' pinned to core 0' if pin else ''}")
    print(f"default scene: old {statistics.median(old_t):.3f} s, new {statistics.median(new_t):.3f} s (medians); "
          f"paired new/old median {statistics.median(ratios):.4f}, range [{min(ratios):.4f}, {max(ratios):.4f}]")
    for name, extra in OPTIONS.items():
        path = write(name, scene(args.steps, extra))
        on = []
        for r in range(max(3, args.reps // 2)):
            base = run(args.new, default, "new.h5")
            with_option = run(args.new, path, name + ".h5")
            on.append(with_option / base)
        print(f"new with {name}: paired option/default median {statistics.median(on):.4f}, "
              f"range [{min(on):.4f}, {max(on):.4f}]")
    shutil.rmtree(wd)


if __name__ == "__main__":
    main()
