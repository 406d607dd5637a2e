#!/usr/bin/env python3
"""The plate-construction study's table (results/plates/README.md, issue 20 item 0):
for each mapping in results/plates/<construction>/ (config/plates-<construction>.yaml),
the lines at sigma = 0.5, mu = 0.8, the plate's flow velocity at phi = 0.56-0.58, and
the jamsim CPU it cost; with --packings, also the phi scales of every packing (item 2).

    /usr/bin/python3 workflow/scripts/plates_table.py [--root results/plates] [--packings]

Reads only the mappings' committed tables (tables/map_lines.csv, tables/runs.csv) and,
with --packings, their packing files under work/ (h5py); writes plates.csv and plates.md
(and phi_scales.csv, phi_scales.md) under --root, each under a temporary name first."""
import argparse
import csv
import glob
import math
import os
import subprocess
import sys

CONSTRUCTIONS = [  # (directory, label)
    ("layer-r02", "layer, roughness 0.2 (today's default)"),
    ("layer-r10", "layer, roughness 1.0"),
    ("packing", "cut from a packing, thickness 1 D"),
]
FLOW_PHI = (0.56, 0.57, 0.58)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def header_lines(path):
    with open(path) as f:
        return [line.rstrip("\n")[2:] for line in f if line.startswith("# ")]


def final_lines(path):
    """The last round's estimate of each line (map_lines.csv lists every round)."""
    rows = read_csv(path)
    last = max(int(r["round"]) for r in rows)
    return {r["line"]: r for r in rows if int(r["round"]) == last}


def mean_se(xs):
    n = len(xs)
    if n == 0:
        return math.nan, math.nan
    m = sum(xs) / n
    if n == 1:
        return m, math.nan
    return m, math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1) / n)


def flow_velocity(runs, phi):
    """Mean plate velocity over the run (final displacement / duration) of the runs at
    phi, with its standard error over seeds, and how many of them flowed to the end."""
    sel = [r for r in runs if abs(float(r["phi"]) - phi) < 1e-9]
    v = [float(r["final_displacement"]) / float(r["observed_until"]) for r in sel]
    flowing = sum(r["regime"] == "Flow" for r in sel)
    return mean_se(v), len(sel), flowing


def atomic_write(path, text):
    tmp = path + ".tmp.plates"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def fmt(x, digits=4):
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else ("%.*f" % (digits, x))


def lines_table(root):
    rows = []
    for key, label in CONSTRUCTIONS:
        tables = os.path.join(root, key, "tables")
        if not os.path.exists(os.path.join(tables, "map_lines.csv")):
            print("plates_table: %s: no mapping yet, skipped" % tables, file=sys.stderr)
            continue
        lines = final_lines(os.path.join(tables, "map_lines.csv"))
        runs = read_csv(os.path.join(tables, "runs.csv"))
        cost = sum(float(r["cost_run_s"]) for r in runs)
        packings = {(r["phi"], r["seed"]): float(r["cost_packing_s"]) for r in runs}
        cost += sum(packings.values())
        head = header_lines(os.path.join(tables, "runs.csv"))
        row = {"construction": key, "label": label, "runs": len(runs), "packings": len(packings),
               "cpu_s": cost, "versions": next((h for h in head if h.startswith("versions")), "")}
        for name in ("phi_j1", "phi_j2", "phi_j3"):
            row[name] = float(lines[name]["phi"]) if name in lines else math.nan
            row[name + "_se"] = float(lines[name]["se"]) if name in lines else math.nan
        for phi in FLOW_PHI:
            (v, se), n, flowing = flow_velocity(runs, phi)
            row["v_%.2f" % phi], row["v_%.2f_se" % phi], row["n_%.2f" % phi], row["flow_%.2f" % phi] = v, se, n, flowing
        rows.append(row)
    return rows


def write_lines(root, rows, commit):
    fields = ["construction", "runs", "packings", "cpu_s", "phi_j1", "phi_j1_se", "phi_j2", "phi_j2_se", "phi_j3",
              "phi_j3_se"] + [k % p for p in FLOW_PHI for k in ("v_%.2f", "v_%.2f_se", "n_%.2f", "flow_%.2f")]
    out = ["# plate construction study, draft fidelity, sigma = 0.5, mu = 0.8 (results/plates/README.md)",
           "# made by workflow/scripts/plates_table.py at commit %s" % commit,
           ",".join(fields)]
    for r in rows:
        out.append(",".join(str(r[f]) if not isinstance(r[f], float) else repr(r[f]) for f in fields))
    atomic_write(os.path.join(root, "plates.csv"), "\n".join(out) + "\n")

    base = next((r for r in rows if r["construction"] == "layer-r02"), None)
    md = ["# Lines and flow velocity by plate construction", "",
          "Draft fidelity (8×8×8 D, k_n = 2·10⁴, dt = t_c/25), σ = 0.5, μ = 0.8, t_max = 100 τ; each row one",
          "mapping (`config/plates-<construction>.yaml`, `workflow/scripts/map.py`). φ is the scene's",
          "(grains' volume over l_x l_y l_z, l_z between the plate surfaces of docs/scene.md). Lines: the",
          "last round's posterior mean ± standard error (`jamana propose`). v: the plate's mean velocity",
          "over the run (final displacement / duration, D/τ) at that φ, mean ± se over seeds (Flow runs /",
          "runs). Made by `workflow/scripts/plates_table.py` at commit %s." % commit, "",
          "| construction | runs | jamsim CPU s | φ_j1 | φ_j2 | φ_j3 | " +
          " | ".join("v(φ=%.2f)" % p for p in FLOW_PHI) + " |",
          "|---|---|---|---|---|---|" + "---|" * len(FLOW_PHI)]
    for r in rows:
        cells = [r["label"], str(r["runs"]), "%.0f" % r["cpu_s"]]
        for name in ("phi_j1", "phi_j2", "phi_j3"):
            cells.append("%s ± %s" % (fmt(r[name]), fmt(r[name + "_se"])))
        for p in FLOW_PHI:
            k = "%.2f" % p
            cells.append("%s ± %s (%d/%d)" % (fmt(r["v_" + k], 3), fmt(r["v_%s_se" % k], 3), r["flow_" + k], r["n_" + k]))
        md.append("| " + " | ".join(cells) + " |")
    if base:
        md += ["", "Relative to today's layer (roughness 0.2):", "",
               "| construction | Δφ_j1 | Δφ_j2 | Δφ_j3 | " + " | ".join("v/v_layer0.2 (φ=%.2f)" % p for p in FLOW_PHI) + " |",
               "|---|---|---|---|" + "---|" * len(FLOW_PHI)]
        for r in rows:
            if r is base:
                continue
            cells = [r["label"]]
            for name in ("phi_j1", "phi_j2", "phi_j3"):
                d = r[name] - base[name]
                se = math.hypot(r[name + "_se"], base[name + "_se"])
                cells.append("%+.4f ± %.4f" % (d, se))
            for p in FLOW_PHI:
                k = "v_%.2f" % p
                cells.append("%.2f" % (r[k] / base[k]) if base[k] else "")
            md.append("| " + " | ".join(cells) + " |")
    md += ["", "Versions: " + "; ".join(sorted({r["versions"] for r in rows}))]
    atomic_write(os.path.join(root, "plates.md"), "\n".join(md) + "\n")


# ---- item 2: the phi scales of the same packings ---------------------------------------

def phi_scales(path):
    """phi of one packing file on four scales: the scene's (l_z between the plate
    surfaces), the paper's container as the plates' centre planes and as their outermost
    faces, and the bulk phi of the grains' centres 2 D away from both surfaces."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        g = f["/particles/grains"]
        box = np.array(g["box/edges"][()], dtype=float)
        pos = np.array(g["position/value"][()])[-1]
        bottom = np.array(f["/particles/bottom_plate/position"][()])
        top = np.array(f["/particles/top_plate/position"][()])
    lx, ly, lz = box
    n = len(pos)
    v = n * math.pi / 6
    # container heights: between the plates' surfaces (the scene's), between the mean
    # planes of the plate spheres' centres (each surface moved out by 1/2 + the mean
    # depth of the spheres), between the planes through the outermost centres.
    mean_centre_gap = float(top[:, 2].mean() - bottom[:, 2].mean())
    outer_centre_gap = float(top[:, 2].min() - bottom[:, 2].max())
    z = pos[:, 2]
    inside = (z >= 2) & (z < lz - 2)
    bulk = inside.sum() * math.pi / 6 / (lx * ly * (lz - 4))
    return {"phi_scene": v / (lx * ly * lz), "phi_centre_planes": v / (lx * ly * mean_centre_gap),
            "phi_outer_centres": v / (lx * ly * outer_centre_gap), "phi_bulk": bulk, "grains": n,
            "plate_spheres": len(bottom) + len(top)}


def write_phi_scales(root, commit):
    rows = []
    for key, label in CONSTRUCTIONS:
        for path in sorted(glob.glob(os.path.join(root, key, "work", "packings", "*", "phi~*", "seed~*.h5"))):
            phi = float(path.split("phi~")[1].split("/")[0])
            seed = int(path.split("seed~")[1].split(".h5")[0])
            s = phi_scales(path)
            s.update({"construction": key, "phi": phi, "seed": seed})
            rows.append(s)
    if not rows:
        print("plates_table: no packing files under %s/*/work: run the mappings first" % root, file=sys.stderr)
        return
    fields = ["construction", "phi", "seed", "grains", "plate_spheres", "phi_scene", "phi_centre_planes",
              "phi_outer_centres", "phi_bulk"]
    out = ["# phi of each packing on four scales (results/plates/README.md, issue 20 item 2)",
           "# made by workflow/scripts/plates_table.py --packings at commit %s" % commit, ",".join(fields)]
    out += [",".join(str(r[f]) for f in fields) for r in rows]
    atomic_write(os.path.join(root, "phi_scales.csv"), "\n".join(out) + "\n")
    # The conversion scene -> bulk: a straight line through every packing of a
    # construction, with the residual scatter as its uncertainty.
    md = ["# φ scales of the same packings", "",
          "Per construction: bulk φ (grain centres ≥ 2 D from both surfaces) against the scene's φ,",
          "fitted as φ_bulk = φ + c (c = mean difference, ± its standard deviation over packings), and",
          "the paper-style container φ with the container between the plates' mean centre planes.",
          "Made by `workflow/scripts/plates_table.py --packings` at commit %s." % commit, "",
          "| construction | packings | φ_bulk − φ (mean ± sd) | φ_centre-planes − φ (mean ± sd) | φ_outer-centres − φ (mean ± sd) |",
          "|---|---|---|---|---|"]
    for key, label in CONSTRUCTIONS:
        sel = [r for r in rows if r["construction"] == key]
        if not sel:
            continue
        cells = [label, str(len(sel))]
        for name in ("phi_bulk", "phi_centre_planes", "phi_outer_centres"):
            d = [r[name] - r["phi_scene"] for r in sel]
            m = sum(d) / len(d)
            sd = math.sqrt(sum((x - m) ** 2 for x in d) / max(1, len(d) - 1))
            cells.append("%+.4f ± %.4f" % (m, sd))
        md.append("| " + " | ".join(cells) + " |")
    atomic_write(os.path.join(root, "phi_scales.md"), "\n".join(md) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default="results/plates")
    ap.add_argument("--packings", action="store_true", help="also the phi scales of the packings (needs work/)")
    a = ap.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True).stdout.strip()
    rows = lines_table(a.root)
    if rows:
        write_lines(a.root, rows, commit)
    if a.packings:
        write_phi_scales(a.root, commit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
