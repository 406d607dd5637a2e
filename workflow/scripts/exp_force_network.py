"""The force network of states jammed under a constant sigma (paper Fig. 3; docs/physics.md §6.1):
tables/force_network.{csv,md} from `jamana contacts` (Z, both fabric anisotropies,
principal directions, strong-network percolation) and figures/force_network.png: the
contact bonds of the last snapshot projected on the shear plane (x, z), coloured and
thickened by |F_n|; left all contacts, right the strongest 10 %. Positions and forces are
read from the run file with h5py (plotting only; the numbers are jamana's)."""
import os
import sys

import h5py
import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.experiment_tables import md_header, per_run, provenance, write_csv  # noqa: E402
from jammap.tables import atomic_write, md_table  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
prov, cost = provenance(sm)

def angle(v):
    c = abs(v[0] - v[2]) / (np.sqrt(2) * np.linalg.norm(v))
    return float(np.degrees(np.arccos(min(1.0, c))))


rows = []
for w, c, _, run_path in per_run(sm.input.contacts, sm.params.runs):
    fa, fs = c["fabric_all"], c["fabric_strong"]
    rows.append({
        "phi": float(w["phi"]), "sigma": float(w["sigma"]), "mu": float(w["mu"]), "seed": int(w["seed"]),
        "grains": c["grains"], "contacts": c["contacts"], "z": c["z_without_rattlers"], "rattlers": c["rattlers"],
        "anisotropy_all": fa["anisotropy"], "anisotropy_strong": fs["anisotropy"],
        "principal_all": " ".join(f"{x:+.3f}" for x in fa["principal_direction"]),
        "principal_strong": " ".join(f"{x:+.3f}" for x in fs["principal_direction"]),
        # angle of the principal direction to the compressive axis of shear along +x at the top
        # plate, (1, 0, -1)/sqrt 2 (force chains of simple shear lie along it)
        "angle_all_to_compression_deg": angle(fa["principal_direction"]),
        "angle_strong_to_compression_deg": angle(fs["principal_direction"]),
        "strong_contacts": fs["contacts"], "strong_threshold": c["strong_threshold"],
        "mean_force": c["normal_force"]["mean"], "strong_percolates": c["strong_percolates"],
        "largest_strong_cluster": c["largest_strong_cluster_fraction"],
        "cost_run_s": cost[run_path], "run_file": os.path.relpath(run_path, os.path.dirname(sm.output.csv)),
        "_path": run_path,
    })
df = pd.DataFrame(rows).sort_values(["sigma", "phi", "seed"]).reset_index(drop=True)
write_csv(sm.output.csv, df.drop(columns="_path"), prov, "force network (jamana contacts, last snapshot of a constant-sigma run); "
          "anisotropy = lambda_max - lambda_min of <n n>; strong = strongest 10 % by |F_n|")
md = md_header("Force network of states jammed under a constant σ (paper Fig. 3)", prov)
md += md_table(df, ["phi", "sigma", "seed", "grains", "contacts", "z", "anisotropy_all", "anisotropy_strong",
                    "principal_all", "principal_strong", "angle_strong_to_compression_deg", "strong_percolates"])
md += ("\nanisotropy = λ_max − λ_min of the fabric ⟨n nᵀ⟩ (0 isotropic, 1 aligned); principal = its largest "
       "eigenvector (x, y, z); angle_strong_to_compression_deg = its angle to the compressive axis (1, 0, −1)/√2 of the applied shear (0° = chains along the principal stress, 54.7° = no preference on average); strong = the strongest 10 % of contacts by |F_n|. Z excludes rattlers.\n")
atomic_write(sm.output.md, md)


def bonds(path):
    """Segments (x, z) of every listed contact of the last snapshot, and |F_n|."""
    with h5py.File(path, "r") as f:
        pos = f["/particles/grains/position/value"][-1]
        box = f["/particles/grains/box/edges"][()]
        parts = [pos]
        if "/particles/bottom_plate/position" in f:
            parts.append(f["/particles/bottom_plate/position"][()])
        if "/particles/top_plate/position" in f:
            top = f["/particles/top_plate/position"][()].copy()
            off = f["/particles/top_plate/motion_image/value"][-1] * box[:2] + f["/particles/top_plate/motion_fraction/value"][-1]
            top[:, :2] += off
            parts.append(top)
        allpos = np.concatenate(parts)
        n = int(f["/observables/contacts/count/value"][-1])
        ids = f["/connectivity/contacts/value"][-1][:n]
        fn = np.linalg.norm(f["/observables/contacts/normal_force/value"][-1][:n], axis=1)
    a, b = allpos[ids[:, 0]], allpos[ids[:, 1]]
    d = b - a
    d[:, :2] -= box[:2] * np.round(d[:, :2] / box[:2])  # minimum image in x, y
    a = a.copy()
    a[:, 0] = np.mod(a[:, 0], box[0])
    seg = np.stack([a[:, [0, 2]], (a + d)[:, [0, 2]]], axis=1)
    return seg, fn, box


fig, axes = plt.subplots(len(df), 2, figsize=(11, 3.6 * len(df)), squeeze=False)
# A summarised run (restored from its compact summaries, docs/workflow.md) has no run file
# here: its row of the table is there, its bonds are not drawn.
summarised = 0
for k, r in df.iterrows():
    if not os.path.exists(r["_path"]):
        summarised += 1
        for ax in axes[k]:
            ax.text(0.5, 0.5, f"φ = {r.phi:g}, σ = {r.sigma:g}: a summarised run, no run file here",
                    ha="center", va="center", transform=ax.transAxes, fontsize=8)
            ax.set_axis_off()
        continue
    seg, fn, box = bonds(r["_path"])
    order = np.argsort(fn)
    strong = fn >= r.strong_threshold
    norm = matplotlib.colors.Normalize(vmin=0, vmax=np.quantile(fn, 0.99))
    for ax, sel, title in ((axes[k][0], np.ones_like(strong), "all contacts"),
                           (axes[k][1], strong, "strongest 10 %")):
        idx = order[sel[order]]
        lc = LineCollection(seg[idx], array=fn[idx], cmap="viridis", norm=norm,
                            linewidths=0.3 + 2.5 * fn[idx] / fn.max())
        ax.add_collection(lc)
        ax.set_xlim(-0.5, box[0] + 0.5)
        ax.set_ylim(-1, box[2] + 1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (shear direction) / D")
        ax.set_ylabel("z / D")
        an = r.anisotropy_all if title == "all contacts" else r.anisotropy_strong
        pr = r.principal_all if title == "all contacts" else r.principal_strong
        ax.set_title(f"φ = {r.phi:g}, σ = {r.sigma:g}: {title} ({int(sel.sum())}); "
                     f"fabric anisotropy {an:.3f}\nprincipal direction ({pr})", fontsize=8)
        fig.colorbar(lc, ax=ax, shrink=0.8, label="|F_n|")
fig.suptitle(f"Force network, projection on the shear plane ({prov['fidelity']} fidelity; paper Fig. 3)"
             + (f"\n({summarised} summarised runs without a run file not drawn)" if summarised else ""), fontsize=10)
if summarised:
    print(f"{summarised} summarised runs without a run file not drawn", file=sys.stderr)
fig.tight_layout()
tmp = sm.output.png + ".tmp.png"
fig.savefig(tmp, dpi=130)
os.replace(tmp, sm.output.png)
