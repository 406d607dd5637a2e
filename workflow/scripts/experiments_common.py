"""Shared helpers of the experiment tables (workflow/rules/experiments.smk): provenance
(config, versions, CPU time) in the same form as the phase-sweep tables, path parsing,
Markdown and CSV writers. Every table is written atomically (jammap_tables.atomic_write)."""
import hashlib
import json
import math
import platform
import re
import subprocess

import h5py
import matplotlib
import numpy
import pandas as pd
import snakemake as snakemake_module
import yaml

from jammap_tables import atomic_write, creator_versions, tool_version, wall_seconds  # noqa: F401  (re-exported)

KEY_RE = re.compile(r"([a-z_]+)~([^/]+?)(?:\.h5|\.json|/|$)")


def path_params(path):
    """{'phi': '0.617', 'sigma': '0.01', ...} from a path of name~value levels."""
    return {k: v for k, v in KEY_RE.findall(path)}


def _repository(root):
    try:
        return subprocess.run(["git", "-C", root, "describe", "--always", "--dirty"], text=True,
                              capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def provenance(sm, runs, packings):
    config = sm.params.config
    text = yaml.safe_dump(config, sort_keys=True)
    run_cost = {p: wall_seconds(p) for p in runs}
    pack_cost = sum(wall_seconds(p) for p in packings)
    prov = {
        "config_name": config["name"], "config_sha256": hashlib.sha256(text.encode()).hexdigest(),
        "fidelity": sm.params.fidelity, "note": config.get("experiments", {}).get("note", ""),
        "versions": {
            # jamsim: as the run files record it; jamana: the build that made the table
            "jamsim": creator_versions(list(runs) + list(packings)),
            "jamana": tool_version(sm.params.jamana, "jamana"),
            "snakemake": snakemake_module.__version__, "python": platform.python_version(),
            "numpy": numpy.__version__, "pandas": pd.__version__, "h5py": h5py.__version__,
            "matplotlib": matplotlib.__version__, "repository": _repository(sm.params.repo)},
        "runs": len(runs), "packings": len(packings),
        "cpu_seconds_runs": float(sum(run_cost.values())), "cpu_seconds_packings": float(pack_cost),
    }
    prov["cpu_seconds_total"] = prov["cpu_seconds_runs"] + prov["cpu_seconds_packings"]
    return prov, run_cost


def header_lines(prov):
    v = prov["versions"]
    lines = [
        f"config: {prov['config_name']} (fidelity {prov['fidelity']}, sha256 {prov['config_sha256'][:12]}; "
        f"config/{prov['config_name']}.yaml with schema defaults)",
        f"versions: jamsim {v['jamsim']}; jamana {v['jamana']}; snakemake {v['snakemake']}; python {v['python']}; "
        f"numpy {v['numpy']}; pandas {v['pandas']}; h5py {v['h5py']}; matplotlib {v['matplotlib']}; "
        f"repository {v['repository']}",
        f"cpu time: {prov['cpu_seconds_total']:.1f} s in jamsim ({prov['runs']} runs {prov['cpu_seconds_runs']:.1f} s + "
        f"{prov['packings']} packings {prov['cpu_seconds_packings']:.1f} s), single-threaded",
    ]
    if prov.get("note"):
        lines.append(f"sizing: {prov['note']}")
    return lines


def write_csv(path, df, prov, what):
    head = [f"# {what}"] + ["# " + line for line in header_lines(prov)]
    atomic_write(path, "\n".join(head) + "\n" + df.to_csv(index=False, float_format="%.6g"))


def md_header(title, prov):
    return f"# {title}\n\n" + "\n".join(f"- {line}" for line in header_lines(prov)) + "\n\n"


def md_table(df, columns, formats=None):
    """A Markdown table of df[columns]; formats maps a column to a format function."""
    formats = formats or {}
    out = "| " + " | ".join(columns) + " |\n|" + "---|" * len(columns) + "\n"
    for _, r in df.iterrows():
        cells = []
        for c in columns:
            v = r[c]
            if c in formats:
                cells.append(formats[c](v))
            elif isinstance(v, float):
                cells.append("–" if math.isnan(v) else f"{v:.4g}")
            else:
                cells.append(str(v))
        out += "| " + " | ".join(cells) + " |\n"
    return out


def load_json(path):
    with open(path) as f:
        return json.load(f)


def read_table(path):
    return pd.read_csv(path, comment="#")
