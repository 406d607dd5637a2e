"""Shared helpers of the workflow scripts: paths <-> parameters, provenance headers."""
import json
import os
import re
import tempfile

RUN_RE = re.compile(r"phi~(?P<phi>[^/]+)/sigma~(?P<sigma>[^/]+)/mu~(?P<mu>[^/]+)/seed~(?P<seed>[0-9]+)")
REGIMES = ["Flow", "Flow & Jam", "Slip & Jam", "Jam"]
COLOURS = {"Flow": "#1f77b4", "Flow & Jam": "#2ca02c", "Slip & Jam": "#ff7f0e", "Jam": "#d62728",
           "Undecided": "#7f7f7f"}


def params_of(path):
    m = RUN_RE.search(path)
    if not m:
        raise ValueError(f"{path}: not a run path (phi~/sigma~/mu~/seed~)")
    return m.groupdict()


def atomic_write(path, text):
    """Write to a temporary file in the same directory, then rename."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=os.path.basename(path) + ".tmp.")
    with os.fdopen(fd, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def provenance_lines(prov):
    """The header every table carries: config, versions, CPU time."""
    v = prov["versions"]
    return [
        f"config: {prov['config_name']} (fidelity {prov['fidelity']}, sha256 {prov['config_sha256'][:12]}; "
        f"full config in tables/config.yaml)",
        f"versions: jamsim {v['jamsim']}; jamana {v.get('jamana', 'same build')}; snakemake {v['snakemake']}; "
        f"python {v['python']}; numpy {v['numpy']}; pandas {v['pandas']}; h5py {v['h5py']}; "
        f"matplotlib {v['matplotlib']}; repository {v['repository']}",
        f"cpu time: {prov['cpu_seconds_total']:.1f} s in jamsim ({prov['runs']} runs "
        f"{prov['cpu_seconds_runs']:.1f} s + {prov['packings']} packings {prov['cpu_seconds_packings']:.1f} s), "
        f"single-threaded",
    ]


def csv_with_header(df, prov, what):
    head = [f"# {what}"] + ["# " + line for line in provenance_lines(prov)]
    return "\n".join(head) + "\n" + df.to_csv(index=False, float_format="%.6g")


def load_json(path):
    with open(path) as f:
        return json.load(f)


def atomic_savefig(fig, path, dpi=120):
    """Save a matplotlib figure under a temporary name in the same directory, then rename."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=os.path.basename(path) + ".tmp.", suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)
