"""Input table of `jamana fit --law residual_strain` for one stress-cycle sweep (sigma_m,
ramp): one row per run, phi, value = the residual strain epsilon_r of `jamana cycle`,
error = its ringing spread over the settle window (residual_strain_spread), at least the
config's cycle.strain_error floor, and seed (jamana then uses the scatter over seeds)."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.tables import atomic_write, load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
rows = []
for p in sm.input:
    c = load_json(p)
    w = params_of(p)
    rows.append({"phi": float(w["phi"]), "value": c["residual_strain"],
                 "error": max(c["residual_strain_spread"] or 0.0, sm.params.error_floor), "seed": int(w["seed"])})
table = pd.DataFrame(rows, columns=["phi", "value", "error", "seed"]).sort_values(["phi", "seed"])
atomic_write(sm.output[0], table.to_csv(index=False, float_format="%.10g"))
print(f"{len(table)} rows at phi {sorted(set(table.phi))}", file=sys.stderr)
