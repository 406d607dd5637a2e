#!/usr/bin/env python3
"""Does a state stop under a small shear stress? (issue 20, item 4: the fragility test needs
states that have stopped under sigma before delta_sigma comes in.) One packing at the paper
preset with the paper campaign's plates (cut from a packing, 1 D thick), then sigma applied
as a step or ramped, held for --t tau; the table follows the plate and the stresses in
windows of 20 tau: how far the plate moved, the normal stress sigma_zz on the plates
(pressure P), sigma_zx / P, the mean contact number, and whether the settle's arrest test
(x and y each within a band of 1e-4 D for 20 tau: the settle's test when the probe ran; from its
findings the config's settle now asks 1e-6 D for 50 tau, docs/workflow.md "The settle probe")
held over the window: an approximation of the engine's test (early_stop.h), whose 20 tau may
start at any row.

    settle_probe.py run --phi 0.6785 --how step [--sigma 0.01] [--t 500] [--seed 1] --dir DIR
    settle_probe.py table DIR... -o results/experiments-paper/settle-probe/settle

`run` writes DIR/<case>/{prepare,run}.json, the packing and the run file (jamsim), and each
one's CPU (jammap.cost: getrusage); `table` reads the run files and writes settle.{csv,md}.
Run files are not committed; the tables are."""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import start_state  # noqa: E402
from jammap.cost import atomic_json  # noqa: E402
from jammap.provenance import creator_version, repository_version  # noqa: E402
from jammap.tables import atomic_write  # noqa: E402

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
WINDOW = 20.0             # tau: the table's window, and the probe's arrest test's duration
ARREST_BAND = 1.0e-4      # D: the probe's arrest test's band (what response.settle asked when it ran)
PLATES = {"construction": "packing", "thickness": 1}
RAMP_TIME = 100.0         # tau: --how ramp raises sigma linearly over this time


def case_name(a):
    return f"phi~{a.phi:g}_sigma~{a.sigma:g}_{a.how}_seed~{a.seed}"


def scenes(a):
    system = {"phi": a.phi, "seed": a.seed}
    prepare = {"fidelity": "paper", "plates": PLATES, "system": system}
    protocol = ({"type": "constant", "sigma": a.sigma} if a.how == "step"
                else {"type": "ramp", "sigma": a.sigma, "rate": a.sigma / RAMP_TIME})
    run = {"fidelity": "paper", "plates": PLATES, "system": system, "contact": {"mu": 0.8}, "protocol": protocol,
           "stop": {"t_max": a.t}}
    return prepare, run


def run(a):
    d = os.path.join(a.dir, case_name(a))
    os.makedirs(d, exist_ok=True)
    prepare, scene = scenes(a)
    for name, obj in (("prepare", prepare), ("run", scene)):
        with open(os.path.join(d, name + ".json"), "w") as f:
            json.dump(obj, f, sort_keys=True)
    cost = [sys.executable, "-m", "jammap.cost", "run"]
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.abspath(__file__)))
    for cmd in ([*cost, f"{d}/packing.cost.json", "--", a.jamsim, "prepare", f"{d}/prepare.json", "-o", f"{d}/packing.h5"],
                [*cost, f"{d}/run.cost.json", "--", a.jamsim, "run", f"{d}/run.json", "--from", f"{d}/packing.h5",
                 "-o", f"{d}/run.h5"]):
        if subprocess.run(cmd, env=env).returncode != 0:
            sys.exit(f"settle_probe: {' '.join(cmd[6:])}: failed")
    return 0


def windows(path):
    """One row per 20 tau window of the run: plate displacement over it, mean sigma_zz,
    sigma_zx / sigma_zz, mean contact number, and whether x and y stayed in the band."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        t = f["/observables/plate_position/time"][()]
        x = f["/observables/plate_position/value"][()].reshape(len(t), -1)
        s = f["/observables/stress/value"][()]
        z = f["/observables/mean_contact_number/value"][()]
        applied = f["/observables/applied_stress/value"][()]
    out = []
    for k in range(int(math.floor(t[-1] / WINDOW + 1e-9))):
        m = (t >= k * WINDOW) & (t <= (k + 1) * WINDOW + 1e-9)
        if m.sum() < 2:
            continue
        xs = x[m]
        p = float(s[m, 2, 2].mean())
        out.append({"t_from": k * WINDOW, "t_to": (k + 1) * WINDOW, "sigma_applied": float(applied[m, 0][-1]),
                    "displacement": float(np.linalg.norm(xs[-1] - xs[0])),
                    "band": float(max(np.ptp(xs[:, 0]), np.ptp(xs[:, 1]))),
                    "normal_stress": p, "stress_ratio": float(-s[m, 0, 2].mean() / p) if p > 0 else float("nan"),
                    "contacts": float(z[m].mean())})
        out[-1]["arrested"] = out[-1]["band"] <= ARREST_BAND  # as early_stop.h: max - min of x and of y
    return out


def read_case(d, case):
    """The scene, CPU and windows of one probe case, or a one-line reason it cannot be read."""
    paths = {k: os.path.join(d, case, k) for k in ("run.h5", "run.json", "run.cost.json", "packing.cost.json")}
    missing = [k for k, v in paths.items() if not os.path.exists(v)]
    if missing:
        return None, f"{os.path.join(d, case)}: missing {', '.join(missing)} (expected the files of `settle_probe.py run`)"
    try:
        with open(paths["run.json"]) as f:
            scene = json.load(f)
        cpu = sum(json.load(open(paths[k]))["cpu_seconds"] for k in ("run.cost.json", "packing.cost.json"))
        protocol = scene["protocol"]
        how = "step" if protocol["type"] == "constant" else "ramp"
        ramp_end = protocol["sigma"] / protocol["rate"] if how == "ramp" else 0.0
        t_end = float(scene["stop"]["t_max"])
        w = windows(paths["run.h5"])
    except (OSError, ValueError, KeyError, ZeroDivisionError) as e:
        return None, f"{os.path.join(d, case)}: unreadable ({e.__class__.__name__}: {e})"
    if not w or w[-1]["t_to"] < t_end - 1e-9 or t_end < 100:
        return None, f"{paths['run.h5']}: expected a finished run of at least 100 tau in 20 tau windows"
    start = start_state.of_run_file(paths["run.h5"]) or {}
    first_arrest = next((r["t_from"] for r in w if r["arrested"] and r["t_from"] >= ramp_end), None)
    command = (f"settle_probe.py run --phi {scene['system']['phi']:g} --sigma {protocol['sigma']:g} --how {how} "
               f"--t {t_end:g} --seed {scene['system']['seed']}")
    return {"case": case, "phi": scene["system"]["phi"], "how": how, "sigma": protocol["sigma"],
            "seed": scene["system"]["seed"], "t": t_end, "cpu": cpu, "start": start, "windows": w,
            "first_arrest": first_arrest, "command": command, "version": creator_version(paths["run.h5"])}, None


def table(a):
    fields = ["case", "phi", "how", "sigma", "seed", "start_normal_stress", "start_contacts", "t_from", "t_to",
              "sigma_applied", "displacement", "band", "normal_stress", "stress_ratio", "contacts", "arrested"]
    cases = []
    for d in a.dirs:
        if not os.path.isdir(d):
            sys.exit(f"settle_probe: table: {d}: not a directory (expected the --dir of `settle_probe.py run`)")
        for case in sorted(os.listdir(d)):
            if not os.path.exists(os.path.join(d, case, "run.h5")):
                continue
            c, why = read_case(d, case)
            if why:
                sys.exit(f"settle_probe: table: {why}")
            cases.append(c)
    if not cases:
        sys.exit("settle_probe: table: no run.h5 under " + ", ".join(a.dirs) + " (run `settle_probe.py run` first)")
    rows = [{"case": c["case"], "phi": c["phi"], "how": c["how"], "sigma": c["sigma"], "seed": c["seed"],
             **{k: c["start"].get(k, float("nan")) for k in start_state.FIELDS}, **r} for c in cases for r in c["windows"]]
    commit = repository_version(REPO)
    head = [f"made by workflow/scripts/settle_probe.py table at repository {commit}, from the runs of "
            + "; ".join(f"`{c['command']}`" for c in cases),
            "versions: jamsim " + "; ".join(sorted({c["version"] for c in cases})),
            f"cpu time: {sum(c['cpu'] for c in cases):.1f} s in jamsim ({len(cases)} packings and runs, getrusage)"]
    csv = ["# " + h for h in head] + [",".join(fields)]
    csv += [",".join(str(r[k]) for k in fields) for r in rows]

    md = ["# Does the state stop under σ? (settle probe, paper fidelity)", "",
          "Paper preset (16×16×8 D, k_n = 2·10⁵), plates cut from a packing (1 D), μ = 0.8: a packing at φ (the "
          "scene's), then σ as a step at t = 0 or ramped over %g τ, held to t. Per 20 τ window: the plate's "
          "displacement over it, the normal stress σ_zz on the plates (P) and σ_zx/P, the mean contact number; "
          "*arrested*: x and y each stayed within a band of %g D over the window (on fixed windows). start: σ_zz and contacts at t = 0, the "
          "packing as prepared (jammap.start_state)." % (RAMP_TIME, ARREST_BAND), "", *["- " + h for h in head], "",
          "| φ | σ | how | seed | start σ_zz / contacts | first arrested window | displacement per 20 τ, last 100 τ | P and σ_zx/P at the end | CPU s |",
          "|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        last = c["windows"][-1]
        late = [r["displacement"] for r in c["windows"] if r["t_from"] >= c["t"] - 100]
        arrest = "none by %g τ" % c["t"] if c["first_arrest"] is None else "%g–%g τ" % (c["first_arrest"], c["first_arrest"] + WINDOW)
        md.append(f"| {c['phi']:g} | {c['sigma']:g} | {c['how']} | {c['seed']} | "
                  f"{c['start'].get('start_normal_stress', float('nan')):.3g} / {c['start'].get('start_contacts', float('nan')):.2f} | "
                  f"{arrest} | {min(late):.2g}–{max(late):.2g} D | {last['normal_stress']:.3g}, {last['stress_ratio']:.3f} | {c['cpu']:.0f} |")
    md += ["", "Every window (the CSV has them all):", ""]
    for c in cases:
        md += [f"**{c['case']}**: " + "; ".join(f"{r['t_from']:g}: {r['displacement']:.2g} D, P {r['normal_stress']:.3g}, "
                                                f"{r['stress_ratio']:.2f}{' (arrested)' if r['arrested'] else ''}"
                                                for r in c["windows"]), ""]
    os.makedirs(os.path.dirname(os.path.abspath(a.output)), exist_ok=True)
    atomic_write(a.output + ".csv", "\n".join(csv) + "\n")
    atomic_write(a.output + ".md", "\n".join(md))
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="prepare one packing and run sigma on it")
    r.add_argument("--phi", type=float, required=True)
    r.add_argument("--sigma", type=float, default=0.01)
    r.add_argument("--how", choices=("step", "ramp"), default="step")
    r.add_argument("--t", type=float, default=500.0)
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--dir", required=True)
    r.add_argument("--jamsim", default=os.path.join(REPO, "build", "engine", "jamsim"))
    t = sub.add_parser("table", help="the tables from the runs under DIR...")
    t.add_argument("dirs", nargs="+")
    t.add_argument("-o", "--output", required=True, help="path without extension: writes .csv and .md")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        if not (0 < a.phi < 0.74):
            ap.error("--phi: expected a volume fraction in (0, 0.74)")
        if not (a.sigma > 0 and a.t > 0):
            ap.error("--sigma and --t: expected > 0")
        return run(a)
    return table(a)


if __name__ == "__main__":
    sys.exit(main())
