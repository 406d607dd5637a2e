"""tables/hessian.{csv,md}: the stiffness spectrum (jamana hessian, paper Sec. 3) of the
final jammed states of the rotate runs: degrees of freedom, rattlers, and the counts of
negative, zero and positive modes for both treatments of contacts at the Coulomb limit,
with each rattler rule (fewer than 2 contacts, the frictional default; fewer than 3)."""
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.experiment_tables import md_header, provenance, write_csv  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.tables import atomic_write, load_json, md_table  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
prov, cost = provenance(sm)

rows = []
for path in sm.input.hessian:
    w = params_of(path)
    h = load_json(path)
    for t in h["treatments"]:
        lowest = t["lowest_eigenvalues"]
        rows.append({"phi": float(w["phi"]), "sigma": float(w["sigma"]), "dsigma": float(w["dsigma"]),
                     "seed": int(w["seed"]), "rattler_min_contacts": int(w["rattler"]), "coulomb": t["coulomb"],
                     "dof": h["dof"], "grains": h["grains"], "rattlers": h["rattlers"],
                     "contacts_used": h["contacts_used"], "at_coulomb_limit": h["contacts_at_coulomb_limit"],
                     "negative": t["negative"], "zero": t["zero"], "positive": t["positive"],
                     "zero_tolerance": t["zero_tolerance_absolute"], "lowest": lowest[0] if lowest else None,
                     "largest": t["largest_magnitude"]})
df = pd.DataFrame(rows).sort_values(["phi", "seed", "rattler_min_contacts", "coulomb"]).reset_index(drop=True)
what = ("Hessian of the final (jammed) state of rotate runs (jamana hessian --coulomb both): 6 dof per non-rattler "
        "grain + 2 of the top plate; counts over the whole spectrum (Sylvester inertia), zero = |lambda| <= "
        "zero_tolerance; positive = stable (the energy Hessian; the paper's text uses the opposite sign)")
write_csv(sm.output.csv, df, prov, what)
md = md_header("Hessian of jammed states (paper Sec. 3)", prov) + what + "\n\n"
md += md_table(df, ["phi", "seed", "rattler_min_contacts", "coulomb", "dof", "rattlers", "contacts_used",
                    "at_coulomb_limit", "negative", "zero", "positive", "lowest"])
atomic_write(sm.output.md, md)
