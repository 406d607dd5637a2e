"""φ of one packing on four scales (docs/scene.md, "Where the gap is measured from"; issue 20,
item 2), and the straight line that converts one scale into another:

  scene          N (π/6) / (l_x l_y l_z), l_z between the plates' surfaces (the scene's φ)
  bulk           grain centres ≥ 2 D from both surfaces, per volume of that slab
  outer_centres  container between the planes through the plates' outermost sphere centres
  mean_centres   container between the planes of the plates' mean centre heights

A packing's scales are read from its file when it is there, else from its compact summary
(jammap.experiment_summaries writes them there, so a fresh clone has them without the file)."""
import math

from . import summaries

SCALES = ("phi_scene", "phi_bulk", "phi_outer_centres", "phi_mean_centres")
BULK_MARGIN = 2.0  # D from each plate surface: the bulk slab


def packing_scales(path):
    """{scale: φ} of one packing file (plus the plates' sphere counts and z extent); None
    for a packing without both plates (no container to measure from)."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        if "/particles/bottom_plate/position" not in f or "/particles/top_plate/position" not in f:
            return None
        g = f["/particles/grains"]
        box = np.array(g["box/edges"][()], dtype=float)
        pos = np.array(g["position/value"][()])[-1]
        bottom = np.array(f["/particles/bottom_plate/position"][()])
        top = np.array(f["/particles/top_plate/position"][()])
    lx, ly, lz = (float(x) for x in box)
    v = len(pos) * math.pi / 6
    z = pos[:, 2]
    inside = (z >= BULK_MARGIN) & (z < lz - BULK_MARGIN)
    bulk = float(inside.sum()) * math.pi / 6 / (lx * ly * (lz - 2 * BULK_MARGIN))
    return {"phi_scene": v / (lx * ly * lz), "phi_bulk": bulk,
            "phi_outer_centres": v / (lx * ly * float(top[:, 2].min() - bottom[:, 2].max())),
            "phi_mean_centres": v / (lx * ly * float(top[:, 2].mean() - bottom[:, 2].mean())),
            "bottom_spheres": int(len(bottom)), "top_spheres": int(len(top)),
            "plate_z_min": float(bottom[:, 2].min()), "plate_z_max": float(top[:, 2].max())}


def of_packing(path, work):
    """The scales of a packing under WORK: from its file, else from its summary's
    "phi_scales"; None when neither has them (a summary saved before they were recorded)."""
    return summaries.measured_or_saved(path, work, packing_scales, "phi_scales")


def fit_line_full(xs, ys):
    """Least squares y = a + b x: (a, b, residual sd with n - 2 degrees of freedom, n, mean x,
    Sxx), the last three for the line's own error at an x (line_error)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else 0.0
    a = my - b * mx
    res = [y - a - b * x for x, y in zip(xs, ys)]
    sd = math.sqrt(sum(e * e for e in res) / max(1, n - 2))
    return a, b, sd, n, mx, sxx


def fit_line(xs, ys):
    """Least squares y = a + b x, with the residual standard deviation (n - 2 degrees of
    freedom)."""
    return fit_line_full(xs, ys)[:3]


def line_error(line, x):
    """The error of a conversion a + b x at x: the fitted line's own standard error where the
    line says how it was fitted ([a, b, sd, n, mean x, Sxx] of fit_line_full:
    sd √(1/n + (x − mean)²/Sxx)), else its residual sd ([a, b, sd]), else 0."""
    if len(line) >= 6 and line[3] > 0 and line[5] > 0:
        sd, n, mean, sxx = line[2], line[3], line[4], line[5]
        return sd * math.sqrt(1.0 / n + (x - mean) ** 2 / sxx)
    return line[2] if len(line) > 2 else 0.0
