"""tables/runs.csv: one row per run (parameters, regime, t_jam, Z, cost), plus the
provenance (config, versions, CPU time) that every table states."""
import hashlib
import json
import os
import platform
import subprocess
import sys

import h5py
import matplotlib
import numpy
import pandas as pd
import snakemake as snakemake_module
import yaml

sys.path.insert(0, os.path.dirname(__file__))
from jammap_tables import atomic_write, creator_versions, csv_with_header, load_json, params_of, tool_version, wall_seconds  # noqa: E402

sm = snakemake  # noqa: F821  (injected by Snakemake)
sys.stderr = open(sm.log[0], "w")


def repository_version():
    root = sm.params.repo
    try:
        return subprocess.run(["git", "-C", root, "describe", "--always", "--dirty"], text=True,
                              capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def cpu_seconds(path):
    return float(load_json(path)["cpu_seconds"])


packing_cost = {}
for p, c in zip(sm.input.packings, sm.input.packing_costs):
    m = params_of(p.replace(".h5", "").replace("/seed~", "/sigma~x/mu~x/seed~"))
    assert params_of(c.replace(".json", "").replace("/seed~", "/sigma~x/mu~x/seed~")) == m, (p, c)
    packing_cost[(m["phi"], m["seed"])] = cpu_seconds(c)

rows = []
for cls_path, con_path, run_path, cost_path in zip(sm.input.classify, sm.input.contacts, sm.input.runs, sm.input.costs):
    w = params_of(run_path)
    assert params_of(cls_path) == w and params_of(con_path) == w and params_of(cost_path) == w, (cls_path, run_path)
    run_set = run_path.split("/runs/")[-1].split("/phi~")[0]
    c, z = load_json(cls_path), load_json(con_path)
    rows.append({
        "fidelity": sm.params.fidelity,
        "phi": float(w["phi"]), "sigma": float(w["sigma"]), "mu": float(w["mu"]), "seed": int(w["seed"]),
        "phi_achieved": c["parameters"]["phi_achieved"],
        "regime": c["regime"],
        "jammed": c["jammed"], "censored": c["censored"],
        "t_jam": c["t_jam"], "observed_until": c["observed_until"],
        "steady_velocity": c["steady_velocity"], "steady_duration": c["steady_duration"],
        "slip_strain": c["slip_strain"], "final_displacement": c["final_displacement"],
        "z": z["z_without_rattlers"], "z_all": z["z_all"], "rattlers": z["rattlers"],
        "grains": z["grains"], "contacts": z["contacts"], "strong_percolates": z["strong_percolates"],
        "t_max": float(run_set.split("-t")[1]) if "-t" in run_set else None,
        "cost_run_s": cpu_seconds(cost_path),
        "wall_run_s": wall_seconds(run_path),
        "cost_packing_s": packing_cost[(w["phi"], w["seed"])],
        "run_file": os.path.relpath(run_path, os.path.dirname(sm.output.csv)),
    })
df = pd.DataFrame(rows).sort_values(["mu", "sigma", "phi", "seed"]).reset_index(drop=True)
df["t_max"] = df["t_max"].fillna(float(sm.params.config["t_max"]))
# a mapping's run that was extended (re-run to a longer t_max) is superseded, but its CPU was spent
superseded_cpu = sum(cpu_seconds(p) for p in sm.input.superseded)

config_text = yaml.safe_dump(sm.params.config, sort_keys=True)
# as the run files record it (the binary at table time may be another build)
jamsim_version = creator_versions(list(sm.input.runs) + list(sm.input.packings))
prov = {
    "config_name": sm.params.config["name"],
    "config_sha256": hashlib.sha256(config_text.encode()).hexdigest(),
    "fidelity": sm.params.fidelity,
    "versions": {
        "jamsim": jamsim_version,
        "jamana": tool_version(sm.params.jamana, "jamana"),
        "snakemake": snakemake_module.__version__,
        "python": platform.python_version(),
        "numpy": numpy.__version__, "pandas": pd.__version__, "h5py": h5py.__version__,
        "matplotlib": matplotlib.__version__,
        "repository": repository_version(),
    },
    "runs": len(df), "packings": len(packing_cost),
    "cpu_seconds_runs": float(df["cost_run_s"].sum()) + superseded_cpu,
    "superseded_runs": len(sm.input.superseded),
    "cpu_seconds_packings": float(sum(packing_cost.values())),
}
prov["cpu_seconds_total"] = prov["cpu_seconds_runs"] + prov["cpu_seconds_packings"]
prov["regimes"] = {k: int(v) for k, v in df["regime"].value_counts().items()}

atomic_write(sm.output.config, "# the effective config of this sweep (schema defaults filled in)\n" + config_text)
atomic_write(sm.output.provenance, json.dumps(prov, indent=1, sort_keys=True) + "\n")
atomic_write(sm.output.csv, csv_with_header(df, prov, "one row per run; cost_* = jamsim CPU seconds (user + system, getrusage "
                                                      "of the process); wall_run_s = jamsim's own wall clock; "
                                                      "cost_packing_s is shared by every sigma and mu at (phi, seed)"))
print(f"{len(df)} runs; regimes {prov['regimes']}", file=sys.stderr)
