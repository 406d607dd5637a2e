"""Input table of `jamana fit` for one (sigma, mu) and law, one row per run (with seed).

jam_time:        t_jam of the runs that jammed after some flow or slip (Flow & Jam,
                 Slip & Jam), at the phi where every run jammed (the Kaplan-Meier mean is
                 then not a lower bound). error = block time of the classifier (2 tau).
residual_strain: slip strain of every jammed run (it includes the elastic strain, ~1e-4
                 to 1e-3). error = 5e-4, about the elastic strain at draft stiffness.
With a seed column a point's error in jamana is sqrt(SEM^2 + mean(error^2)/n): the scatter
over seeds and these errors both count (docs/analysis.md, `fit`)."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.tables import atomic_write, load_json, read_table  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
sigma, mu, law = float(sm.wildcards.sigma), float(sm.wildcards.mu), sm.wildcards.law

runs = read_table(sm.input.runs)
runs = runs[(runs.sigma == sigma) & (runs.mu == mu)]
if law == "jam_time":
    complete = {p["phi"] for p in load_json(sm.input.phase)["points"]
                if p["sigma"] == sigma and p["mu"] == mu and not p["t_jam_kaplan_meier"]["mean_is_lower_bound"]}
    sel = runs[runs.phi.isin(complete) & runs.regime.isin(["Flow & Jam", "Slip & Jam"])]
    table = pd.DataFrame({"phi": sel.phi, "value": sel.t_jam, "error": 2.0, "seed": sel.seed})
else:
    sel = runs[runs.jammed.astype(bool)]
    table = pd.DataFrame({"phi": sel.phi, "value": sel.slip_strain.abs(), "error": 5e-4, "seed": sel.seed})
atomic_write(sm.output[0], table.to_csv(index=False, float_format="%.10g"))
print(f"{law}: {len(table)} rows at phi {sorted(set(table.phi))}", file=sys.stderr)
