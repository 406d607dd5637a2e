#!/usr/bin/python3
"""What grain sizes cost: nothing for a monodisperse scene, and what for a bidisperse one.

  /usr/bin/python3 bench/grain_sizes.py --old OLD_JAMSIM --new NEW_JAMSIM [--steps 100] [--reps 5] [--wall-steps 2000]

  a. NEW prepares a monodisperse packing and a bidisperse one (50:50 at ratio 1.4), both
     16x16x8 at phi = 0.62 with the `paper` contact law;
  b. NEW shears each packing for --pre-steps steps at sigma = 0.5 (flowing) and 0.002
     (jammed); from those states, monodisperse: instruction counts of OLD and NEW inside Simulation::step over --steps steps
     (callgrind, one thread: deterministic, the primary figure on a shared machine), and
     their ratio NEW/OLD; then --reps paired wall-clock repetitions (OLD NEW OLD NEW ...,
     loop time from RUN.timing.json) and the median of the paired ratios with its range;
  c. bidisperse, the same two stresses, NEW only: instructions per particle-step (grains +
     plate spheres, as timing.json counts them) beside the monodisperse run's, and paired
     wall-clock ratios of the time per particle-step, bidisperse / monodisperse.

One thread, pinned to core 0 when taskset exists. Nothing is asserted: figures are printed
(bench/RESULTS.md, "Grain sizes"; docs/architecture.md).
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import tempfile

DT = 9.9424e-5  # the paper preset's dt = t_c / 50

BASE = {
    "fidelity": "paper",
    "system": {"box": [16, 16, 8], "phi": 0.62, "seed": 11},
    "contact": {"mu": 0.8},
    "prepare": {"t_grow": 2, "t_relax_max": 2},
    "output": {"series_interval": 0.05},
}
BIDISPERSE = {"size_distribution": "bidisperse", "small_fraction": 0.5, "size_ratio": 1.4}
STRESSES = {"flowing": 0.5, "jammed": 0.002}


def scene(steps, sigma, bidisperse=False):
    s = json.loads(json.dumps(BASE))
    if bidisperse:
        s["system"].update(BIDISPERSE)
    s["protocol"] = {"type": "constant", "sigma": sigma}
    s["stop"] = {"t_max": steps * DT}
    return s


def timing(out_path):
    with open(out_path[:-3] + ".timing.json") as f:
        t = json.load(f)
    return t["wall_seconds"], t["particle_steps_per_second"] * t["wall_seconds"] / t["steps"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--steps", type=int, default=100, help="steps under callgrind")
    ap.add_argument("--reps", type=int, default=5, help="paired wall-clock repetitions")
    ap.add_argument("--wall-steps", type=int, default=2000)
    ap.add_argument("--pre-steps", type=int, default=3000)
    args = ap.parse_args()
    old, new = os.path.abspath(args.old), os.path.abspath(args.new)
    pin = ["taskset", "-c", "0"] if shutil.which("taskset") else []
    wd = tempfile.mkdtemp(prefix="jammap_grain_sizes_")

    def write(name, s):
        path = os.path.join(wd, name + ".json")
        with open(path, "w") as f:
            json.dump(s, f)
        return path

    def run(exe, scene_path, packing, out, prefix=()):
        subprocess.run(pin + list(prefix) + [exe, "run", scene_path, "--from", packing, "-o", out, "--threads", "1"],
                       cwd=wd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return os.path.join(wd, out)

    def instructions(exe, scene_path, packing, tag):
        out = os.path.join(wd, "callgrind." + tag)
        vg = ["valgrind", "--tool=callgrind", "--collect-atstart=no",
              "--toggle-collect=jammap::Simulation::step(*", "--callgrind-out-file=" + out]
        h5 = run(exe, scene_path, packing, tag + ".h5", vg)
        with open(out) as f:
            text = f.read()
        m = re.search(r"^(?:summary|totals):\s+(\d+)", text, re.M)
        return int(m.group(1)), timing(h5)[1]

    for name, bi in (("mono", False), ("bi", True)):
        subprocess.run([new, "prepare", write("prep_" + name, scene(1, 0.5, bi)), "-o", name + ".h5"], cwd=wd,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    print(f"16x16x8, phi = 0.62, paper law, one thread{' pinned to core 0' if pin else ''}")
    for regime, sigma in STRESSES.items():
        mono_state, bi_state = f"pre_{regime}.h5", f"pre_bi_{regime}.h5"
        run(new, write(f"pre_{regime}", scene(args.pre_steps, sigma)), "mono.h5", mono_state)
        run(new, write(f"pre_bi_{regime}", scene(args.pre_steps, sigma, True)), "bi.h5", bi_state)
        cg = write(f"cg_{regime}", scene(args.steps, sigma))
        cg_bi = write(f"cg_bi_{regime}", scene(args.steps, sigma, True))
        i_old, particles = instructions(old, cg, mono_state, "old_" + regime)
        i_new, _ = instructions(new, cg, mono_state, "new_" + regime)
        i_bi, particles_bi = instructions(new, cg_bi, bi_state, "bi_" + regime)
        print(f"{regime} (sigma = {sigma}, after {args.pre_steps} steps): callgrind, {args.steps} steps in Simulation::step")
        print(f"  monodisperse: old {i_old} , new {i_new} instructions; new/old {i_new / i_old:.6f}")
        per_mono, per_bi = i_new / (args.steps * particles), i_bi / (args.steps * particles_bi)
        print(f"  bidisperse: {i_bi / 1e6:.2f} M for {particles_bi:.0f} particles (mono: {particles:.0f}); "
              f"per particle-step {per_bi:.0f} vs {per_mono:.0f} instructions, ratio {per_bi / per_mono:.3f}")
        wall_scene = write(f"wall_{regime}", scene(args.wall_steps, sigma))
        wall_bi = write(f"wall_bi_{regime}", scene(args.wall_steps, sigma, True))
        ratios, bi_ratios = [], []
        for r in range(args.reps):
            w_old = timing(run(old, wall_scene, mono_state, "w_old.h5"))[0]
            w_new, p_new = timing(run(new, wall_scene, mono_state, "w_new.h5"))
            w_bi, p_bi = timing(run(new, wall_bi, bi_state, "w_bi.h5"))
            ratios.append(w_new / w_old)
            bi_ratios.append((w_bi / p_bi) / (w_new / p_new))
        print(f"  wall, {args.wall_steps} steps, {args.reps} paired repetitions: monodisperse new/old median "
              f"{statistics.median(ratios):.4f} [{min(ratios):.4f}, {max(ratios):.4f}]; bidisperse/monodisperse "
              f"per particle-step median {statistics.median(bi_ratios):.3f} [{min(bi_ratios):.3f}, {max(bi_ratios):.3f}]")
    shutil.rmtree(wd)


if __name__ == "__main__":
    main()
