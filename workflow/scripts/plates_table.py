#!/usr/bin/env python3
"""The plate-construction study's table (results/plates/README.md, issue 20 item 0):
for each mapping in results/plates/<construction>/ (config/plates-<construction>.yaml),
the lines at sigma = 0.5, mu = 0.8, the plate's flow velocity at phi = 0.56-0.58, and
the jamsim CPU it cost; the phi scales of every packing (item 2); and which container
reproduces the paper's Fig. 2 (paper_anchors.{csv,md}: the packing-cut plates at draft
and, once stage 5 of the paper campaign has run, paper fidelity).

    /usr/bin/python3 workflow/scripts/plates_table.py [--root results/plates] [--collect] [--collect-paper]

With --collect it first writes each draft mapping's per-run summary.csv from its run and
packing files under work/ (h5py; work/ is not committed); --collect-paper does the same for
the paper-fidelity mapping (packing-paper/, config/plates-packing-paper.yaml), a campaign
of its own that the regeneration does not repeat. Then, from the committed files alone
(tables/map_lines.csv, tables/runs.csv, summary.csv), it writes plates.{csv,md},
phi_scales.{csv,md} and paper_anchors.{csv,md} under --root, each under a temporary name
first."""
import argparse
import csv
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap.mapping import base_fid  # noqa: E402
from jammap.phi_scales import SCALES, fit_line, fit_line_full, line_error, packing_scales  # noqa: E402

CONSTRUCTIONS = [  # (directory, label)
    ("layer-r02", "layer, roughness 0.2 (today's default)"),
    ("layer-r10", "layer, roughness 1.0"),
    ("packing", "cut from a packing, thickness 1 D"),
]
# the same plates at paper fidelity (16 x 16 x 8 D, k_n = 2e5): stage 5 of the paper campaign
PAPER_MAPPINGS = [("packing-paper", "cut from a packing, thickness 1 D, paper fidelity")]
# the paper's Fig. 2 (sigma = 0.5, mu = 0.8): one state per regime at phi = 0.578 (Flow), 0.596
# (Flow & Jam), 0.629 (Slip & Jam), 0.655 (Jam), so each line lies between two of them
FIG2_BRACKETS = (("phi_j1", 0.578, 0.596), ("phi_j2", 0.596, 0.629), ("phi_j3", 0.629, 0.655))
L_Z = 8.0  # D: the scene's gap between the plate surfaces (every mapping here)
FLOW_PHI = (0.56, 0.57, 0.58)
BULK_PHI = (0.56, 0.57, 0.58, 0.59, 0.60)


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


def lines_table(root, mappings=CONSTRUCTIONS):
    rows = []
    for key, label in mappings:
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
    md += [""] + sorted({r["versions"].replace("versions: ", "Versions: ", 1) for r in rows})
    atomic_write(os.path.join(root, "plates.md"), "\n".join(md) + "\n")


# ---- per-run summaries from the run files (needs work/), committed as summary.csv ----

SUMMARY_FIELDS = ["phi", "seed", "regime", "velocity", "steady_velocity", "t_jam", "observed_until",
                  "phi_scene", "phi_bulk", "phi_outer_centres", "phi_mean_centres", "bottom_spheres", "top_spheres",
                  "grain_z_min", "grain_z_max", "plate_z_min", "plate_z_max", "cost_run_s", "cost_packing_s"]


def grain_z_range(path):
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        z = np.array(f["/particles/grains/position/value"][()])[-1][:, 2]
    return float(z.min()), float(z.max())


def collect(root, commit, mappings=CONSTRUCTIONS):
    for key, _ in mappings:
        tables = os.path.join(root, key, "tables")
        if not os.path.exists(os.path.join(tables, "runs.csv")):
            continue
        rows = []
        for r in read_csv(os.path.join(tables, "runs.csv")):
            run = os.path.normpath(os.path.join(tables, r["run_file"]))
            # runs/SET/phi~…/sigma~…/mu~…/seed~N.h5 -> packings/FID/phi~…/seed~N.h5 (SET: FID or FID-tT)
            head, _, tail = run.partition("/runs/")
            run_set, _, tail = tail.partition("/")
            packing = os.path.join(head, "packings", base_fid(run_set),
                                   tail.replace("/sigma~%s/mu~%s" % (r["sigma"], r["mu"]), ""))
            row = {"phi": r["phi"], "seed": r["seed"], "regime": r["regime"],
                   "velocity": float(r["final_displacement"]) / float(r["observed_until"]),
                   "steady_velocity": r["steady_velocity"], "t_jam": r["t_jam"], "observed_until": r["observed_until"],
                   "cost_run_s": r["cost_run_s"], "cost_packing_s": r["cost_packing_s"]}
            scales = packing_scales(packing)
            if scales is None:
                sys.exit(f"plates_table: {packing}: the packing has no plates (expected a bottom and a top plate "
                         "to measure the phi scales from)")
            row.update(scales)
            row["grain_z_min"], row["grain_z_max"] = grain_z_range(run)
            rows.append(row)
        rows.sort(key=lambda r: (float(r["phi"]), int(r["seed"])))
        out = ["# one row per run of the %s mapping (sigma = 0.5, mu = 0.8): its regime, the plate's mean velocity" % key,
               "# (final displacement / duration, D/tau), the packing's phi on four scales (jammap.phi_scales,",
               "# packing_scales), the grains' final z range (none leaked through a plate), the jamsim CPU seconds",
               "# made by workflow/scripts/plates_table.py --collect at commit %s from tables/runs.csv and work/" % commit,
               ",".join(SUMMARY_FIELDS)]
        out += [",".join(str(r[f]) for f in SUMMARY_FIELDS) for r in rows]
        atomic_write(os.path.join(root, key, "summary.csv"), "\n".join(out) + "\n")


# ---- the phi scales and the bulk-phi comparison (item 2), from the summaries ---------

def summaries(root, mappings=CONSTRUCTIONS):
    out = {}
    for key, _ in mappings:
        path = os.path.join(root, key, "summary.csv")
        if os.path.exists(path):
            rows = read_csv(path)
            # one row per packing for the scales (runs share packings only across sigma, mu)
            out[key] = rows
    return out


def write_phi_scales(root, commit, lines_rows):
    data = summaries(root)
    if not data:
        print("plates_table: no summary.csv yet: run --collect first", file=sys.stderr)
        return
    md = ["# φ scales of the same packings, and the lines on the bulk scale", "",
          "Per construction, over its mapping's packings (draft, 8×8×8 D): each scale minus the scene's φ",
          "(mean ± sd over packings), the fitted conversion φ_bulk = a + b φ with its residual sd, and the",
          "lines of plates.md converted to the bulk scale (± the line's se and the conversion's sd in",
          "quadrature). Scales: scene = N(π/6)/(l_x l_y l_z), l_z between the plate surfaces (docs/scene.md);",
          "outer centres = container between the planes through the plates' outermost sphere centres; mean",
          "centres = between the planes of their mean centre heights; bulk = grain centres ≥ 2 D from both",
          "surfaces (z in [2, 6]). Made by `workflow/scripts/plates_table.py` at commit %s." % commit, "",
          "| construction | packings | outer centres − φ | mean centres − φ | bulk − φ | φ_bulk = a + b φ (sd) |",
          "|---|---|---|---|---|---|"]
    conv = {}
    csv_out = ["# the phi conversion per construction: phi_bulk = a + b phi_scene (residual sd), from summary.csv",
               "# made by workflow/scripts/plates_table.py at commit %s" % commit,
               "construction,packings,a,b,sd,outer_minus_scene,mean_centres_minus_scene,bulk_minus_scene"]
    for key, label in CONSTRUCTIONS:
        if key not in data:
            continue
        packs = {}
        for r in data[key]:
            packs[(r["phi"], r["seed"])] = r
        rows = list(packs.values())
        cells = [label, str(len(rows))]
        diffs = []
        for name in ("phi_outer_centres", "phi_mean_centres", "phi_bulk"):
            d = [float(r[name]) - float(r["phi_scene"]) for r in rows]
            m, sd = sum(d) / len(d), math.sqrt(sum((x - sum(d) / len(d)) ** 2 for x in d) / max(1, len(d) - 1))
            cells.append("%+.4f ± %.4f" % (m, sd))
            diffs.append(m)
        a, b, sd = fit_line([float(r["phi_scene"]) for r in rows], [float(r["phi_bulk"]) for r in rows])
        conv[key] = (a, b, sd)
        cells.append("%.4f + %.3f φ (%.4f)" % (a, b, sd))
        md.append("| " + " | ".join(cells) + " |")
        csv_out.append(",".join([key, str(len(rows)), repr(a), repr(b), repr(sd)] + [repr(x) for x in diffs]))
    atomic_write(os.path.join(root, "phi_scales.csv"), "\n".join(csv_out) + "\n")
    for scale, title in (("phi_bulk", "bulk"), ("phi_outer_centres", "outer-centres")):
        convs = {}
        for key, _ in CONSTRUCTIONS:
            if key in data:
                packs = list({(r["phi"], r["seed"]): r for r in data[key]}.values())
                convs[key] = fit_line([float(r["phi_scene"]) for r in packs], [float(r[scale]) for r in packs])
        md += ["", "Lines on the %s scale (σ = 0.5, μ = 0.8; conversion φ_%s = a + b φ fitted over the packings):" %
               (title, title), "", "| construction | a + b φ (sd) | φ_j1 | φ_j2 | φ_j3 |", "|---|---|---|---|---|"]
        for r in lines_rows:
            if r["construction"] not in convs:
                continue
            a, b, sd = convs[r["construction"]]
            cells = [r["label"], "%.4f + %.3f φ (%.4f)" % (a, b, sd)]
            for name in ("phi_j1", "phi_j2", "phi_j3"):
                cells.append("%.4f ± %.4f" % (a + b * r[name], math.hypot(b * r[name + "_se"], sd)))
            md.append("| " + " | ".join(cells) + " |")
        # the flow velocity at equal phi on this scale: ln v = c + d phi fitted to the Flow runs
        md += ["", "Plate velocity at equal φ on the %s scale: ln v = c + d φ_%s fitted to each construction's" % (title, title),
               "Flow runs (mean velocity over the run), evaluated only inside the fitted runs' range (± 0.005):", "",
               "| construction | Flow runs | φ range | " + " | ".join("v(%.2f)" % p for p in BULK_PHI) + " |",
               "|---|---|---|" + "---|" * len(BULK_PHI)]
        for key, label in CONSTRUCTIONS:
            if key not in data:
                continue
            flow = [r for r in data[key] if r["regime"] == "Flow" and float(r["velocity"]) > 0]
            if len(flow) < 3:
                continue
            xs = [float(r[scale]) for r in flow]
            c, d, sd = fit_line(xs, [math.log(float(r["velocity"])) for r in flow])
            cells = [label, str(len(flow)), "%.3f–%.3f" % (min(xs), max(xs))]
            for p in BULK_PHI:
                cells.append("%.3f" % math.exp(c + d * p) if min(xs) - 0.005 <= p <= max(xs) + 0.005 else "—")
            md.append("| " + " | ".join(cells) + " |")
    leaks = [(key, r["phi"], r["seed"]) for key in data for r in data[key]
             if float(r["grain_z_min"]) < float(r["plate_z_min"]) or float(r["grain_z_max"]) > float(r["plate_z_max"])]
    md += ["", "Deepest grain centre at the end of a run, below z = 0 / above z = l_z: " +
           "; ".join("%s %.3f / %.3f D" % (key, -min(float(r["grain_z_min"]) for r in data[key]),
                                           max(float(r["grain_z_max"]) for r in data[key]) - 8) for key in data) +
           ". Grains beyond a plate's far side (leaked through it): %s." %
           (", ".join("%s φ=%s seed %s" % l for l in leaks) if leaks else "none, in every run")]
    atomic_write(os.path.join(root, "phi_scales.md"), "\n".join(md) + "\n")


# ---- which container reproduces the paper's Fig. 2 (item 2), from the same files ------

def placement(x, err, lo, hi):
    """Where x (± err) lies against the paper's open bracket (lo, hi)."""
    if math.isnan(x):
        return "not measured"
    if lo < x < hi:
        return "inside"
    side, d = ("below", lo - x) if x <= lo else ("above", x - hi)
    return "%s by %.4f (%.1f errors)" % (side, d, d / err) if err > 0 else "%s by %.4f" % (side, d)


def container_heights(phi, lo, hi):
    """The heights h (D) of a container between the plates for which the grains' volume over
    it, phi_scene l_z / h, lies in (lo, hi)."""
    return L_Z * phi / hi, L_Z * phi / lo


def mapping_fidelity(root, key):
    """The fidelity the mapping's tables name ("# config: NAME (fidelity F, ...")."""
    for h in header_lines(os.path.join(root, key, "tables", "map_lines.csv")):
        if h.startswith("config:") and "(fidelity " in h:
            return h.split("(fidelity ", 1)[1].split(",", 1)[0].split(")", 1)[0]
    return "?"


def anchor_rows(root):
    """Per packing-cut mapping, scale and line: the line on that scale (± its se and the
    conversion's own error there, line_error) against the paper's Fig. 2 bracket."""
    mappings = [m for m in CONSTRUCTIONS if m[0] == "packing"] + PAPER_MAPPINGS
    lines = {r["construction"]: r for r in lines_table(root, mappings)}
    data = summaries(root, mappings)
    out = []
    for key, label in mappings:
        if key not in lines or key not in data:
            continue
        packs = list({(r["phi"], r["seed"]): r for r in data[key]}.values())
        scene = [float(r["phi_scene"]) for r in packs]
        fidelity = mapping_fidelity(root, key)
        for scale in SCALES:
            conv = None if scale == "phi_scene" else fit_line_full(scene, [float(r[scale]) for r in packs])
            for name, lo, hi in FIG2_BRACKETS:
                phi, se = lines[key][name], lines[key][name + "_se"]
                if conv is None:
                    value, err = phi, se
                else:
                    value = conv[0] + conv[1] * phi
                    err = math.hypot(conv[1] * se, line_error(conv, phi))
                out.append({"mapping": key, "label": label, "fidelity": fidelity, "packings": len(packs),
                            "scale": scale, "conversion": conv, "line": name, "phi_scene": phi, "phi_scene_se": se,
                            "phi": value, "err": err, "lo": lo, "hi": hi,
                            "placement": placement(value, err, lo, hi)})
    return out


def write_anchors(root, commit):
    rows = anchor_rows(root)
    if not rows:
        print("plates_table: no packing-cut mapping with summary.csv yet: paper_anchors not written", file=sys.stderr)
        return
    fields = ["mapping", "fidelity", "packings", "scale", "line", "phi_scene", "phi_scene_se", "phi", "err",
              "bracket_lo", "bracket_hi", "placement"]
    csv_out = ["# the packing-cut plates' lines (sigma = 0.5, mu = 0.8) on each phi scale against the paper's Fig. 2",
               "# brackets (results/plates/paper_anchors.md); made by workflow/scripts/plates_table.py at commit %s" % commit,
               ",".join(fields)]
    for r in rows:
        csv_out.append(",".join([r["mapping"], r["fidelity"], str(r["packings"]), r["scale"], r["line"],
                                 repr(r["phi_scene"]), repr(r["phi_scene_se"]), repr(r["phi"]), repr(r["err"]),
                                 repr(r["lo"]), repr(r["hi"]), '"%s"' % r["placement"]]))
    atomic_write(os.path.join(root, "paper_anchors.csv"), "\n".join(csv_out) + "\n")

    md = ["# Which container reproduces the paper's φ (Fig. 2)", "",
          "The paper's Fig. 2 (σ = 0.5, μ = 0.8) shows one state per regime: φ = 0.578 Flow, 0.596 Flow & Jam,",
          "0.629 Slip & Jam, 0.655 Jam, so on its φ φ_j1 ∈ (0.578, 0.596), φ_j2 ∈ (0.596, 0.629),",
          "φ_j3 ∈ (0.629, 0.655). Below, the lines of the packing-cut plates (the paper's construction, 1 D",
          "thick) at the same σ and μ, mapped at each fidelity, on each φ scale (phi_scales.md says what each",
          "scale is), ± the line's se and the conversion's own error there in quadrature (the conversion",
          "φ_scale = a + b φ_scene fitted over the mapping's packings). Made by `workflow/scripts/plates_table.py`",
          "at commit %s from each mapping's tables/map_lines.csv and summary.csv." % commit]
    keys = list(dict.fromkeys(r["mapping"] for r in rows))
    for key in keys:
        mine = [r for r in rows if r["mapping"] == key]
        md += ["", "**`%s/`** (%s fidelity, %d packings):" % (key, mine[0]["fidelity"], mine[0]["packings"]), "",
               "| scale | conversion | φ_j1 | φ_j2 | φ_j3 | lines inside the paper's brackets |", "|---|---|---|---|---|---|"]
        for scale in SCALES:
            cells = [r for r in mine if r["scale"] == scale]
            conv = cells[0]["conversion"]
            row = [scale.replace("phi_", "").replace("_", " "),
                   "–" if conv is None else "%.4f + %.3f φ (sd %.4f)" % (conv[0], conv[1], conv[2])]
            row += ["%.4f ± %.4f: %s" % (c["phi"], c["err"], c["placement"]) for c in cells]
            row.append("%d of %d" % (sum(c["placement"] == "inside" for c in cells), len(cells)))
            md.append("| " + " | ".join(row) + " |")
    md += ["", "A container of height h instead of l_z = %g D (reaching (h − l_z)/2 into each plate) reads" % L_Z,
           "φ_h = φ_scene l_z / h. The heights that put each line (scene scale, above) inside its bracket,",
           "at its central value and anywhere within ± 1 se:", "",
           "| mapping | fidelity | h for φ_j1 (D) | h for φ_j2 | h for φ_j3 | all three, central | all three, within 1 se |",
           "|---|---|---|---|---|---|---|"]
    for key in keys:
        mine = [r for r in rows if r["mapping"] == key and r["scale"] == "phi_scene"]
        central = [container_heights(r["phi_scene"], r["lo"], r["hi"]) for r in mine]
        wide = [(container_heights(r["phi_scene"] - r["phi_scene_se"], r["lo"], r["hi"])[0],
                 container_heights(r["phi_scene"] + r["phi_scene_se"], r["lo"], r["hi"])[1]) for r in mine]

        def meet(spans):
            spans = [s for s in spans if not any(map(math.isnan, s))]
            if len(spans) < len(FIG2_BRACKETS):
                return "not measured (a line is missing)"
            lo, hi = max(s[0] for s in spans), min(s[1] for s in spans)
            return "%.2f–%.2f" % (lo, hi) if lo < hi else "none (%.2f > %.2f)" % (lo, hi)

        def span(c):
            return "–" if any(map(math.isnan, c)) else "%.2f–%.2f" % c
        md.append("| `%s/` | %s | " % (key, mine[0]["fidelity"]) + " | ".join(span(c) for c in central) +
                  " | %s | %s |" % (meet(central), meet(wide)))
    atomic_write(os.path.join(root, "paper_anchors.md"), "\n".join(md) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default="results/plates")
    ap.add_argument("--collect", action="store_true",
                    help="first write each draft mapping's summary.csv from its run and packing files (needs work/)")
    ap.add_argument("--collect-paper", action="store_true",
                    help="first write the paper-fidelity mapping's summary.csv the same way (needs its work/)")
    a = ap.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], capture_output=True, text=True).stdout.strip()
    if a.collect:
        collect(a.root, commit)
    if a.collect_paper:
        collect(a.root, commit, PAPER_MAPPINGS)
    rows = lines_table(a.root)
    if rows:
        write_lines(a.root, rows, commit)
    write_phi_scales(a.root, commit, rows)
    write_anchors(a.root, commit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
