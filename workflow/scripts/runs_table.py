"""tables/runs.csv: one row per run (parameters, regime, t_jam, Z, cost), plus the
provenance (config, versions, CPU time) that every table states."""
import json
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap import cost as cost_module, grid, provenance, summaries, tables  # noqa: E402
from jammap.paths import params_of  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
# every run and packing, in table order (params.every); a summarised one (its file gone,
# docs/workflow.md "Resuming a mapping on another machine") is read from its summary
every = sm.params.every
recorded = {f: summaries.load(s) for f, s in sm.params.summaries.items()}
# cost = jamsim's CPU seconds (getrusage of the process, jammap.cost), not the wall time of
# a job that may have shared its core
cpu = dict(zip(every["runs"], every["costs"]), **dict(zip(every["packings"], every["packing_costs"])))
for f, c in cpu.items():
    assert params_of(f) == params_of(c), (f, c)
superseded = sum(cost_module.cpu_seconds(p) for p in every["superseded"])
prov, cost = provenance.provenance(sm.params, list(every["runs"]), list(every["packings"]), cpu=cpu,
                                   extra_cpu=superseded, recorded=recorded)
prov["superseded_runs"] = len(every["superseded"])
wall = {p: summaries.wall_seconds(recorded[p]) if p in recorded else provenance.wall_seconds(p) for p in every["runs"]}


def packing_key(path):
    w = params_of(path)
    return tuple(w[n] for n in grid.PACKING_NAMES)


packing_cost = {packing_key(p): cost[p] for p in every["packings"]}
rows = []
for cls_path, con_path, run_path in zip(sm.input.classify, sm.input.contacts, every["runs"]):
    w = params_of(run_path)
    assert params_of(cls_path) == w and params_of(con_path) == w, (cls_path, con_path, run_path)
    run_set = run_path.split("/runs/")[-1].split("/")[0]  # FID, or FID-tT: a mapping's extended run
    c, z = tables.load_json(cls_path), tables.load_json(con_path)
    rows.append({
        "fidelity": sm.params.fidelity,
        **grid.typed(w),
        "phi_achieved": c["parameters"]["phi_achieved"],
        "regime": c["regime"],
        "jammed": c["jammed"], "censored": c["censored"],
        "t_jam": c["t_jam"], "observed_until": c["observed_until"],
        "steady_velocity": c["steady_velocity"], "steady_duration": c["steady_duration"],
        "slip_strain": c["slip_strain"], "final_displacement": c["final_displacement"],
        "z": z["z_without_rattlers"], "z_all": z["z_all"], "rattlers": z["rattlers"],
        "grains": z["grains"], "contacts": z["contacts"], "strong_percolates": z["strong_percolates"],
        "t_max": float(run_set.split("-t")[1]) if "-t" in run_set else float(sm.params.config["t_max"]),
        "cost_run_s": cost[run_path],
        "wall_run_s": wall[run_path],
        "cost_packing_s": packing_cost[packing_key(run_path)],
        "run_file": os.path.relpath(run_path, os.path.dirname(sm.output.csv)),
    })
df = pd.DataFrame(rows).sort_values(list(grid.ROW_ORDER)).reset_index(drop=True)
prov["regimes"] = {k: int(v) for k, v in df["regime"].value_counts().items()}

tables.atomic_write(sm.output.config, "# the effective config of this sweep (schema defaults filled in)\n"
                    + provenance.config_text(sm.params.config))
tables.atomic_write(sm.output.provenance, json.dumps(prov, indent=1, sort_keys=True) + "\n")
tables.atomic_write(sm.output.csv, tables.csv_text(df, provenance.lines(prov), "one row per run; cost_* = jamsim CPU "
                                                   "seconds (user + system, getrusage of the process); wall_run_s = "
                                                   "jamsim's own wall clock; cost_packing_s is shared by every sigma and "
                                                   "mu at (phi, seed)"))
print(f"{len(df)} runs; regimes {prov['regimes']}", file=sys.stderr)
