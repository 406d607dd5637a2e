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
        f"cpu time: {prov['cpu_seconds_total']:.1f} s of jamsim CPU ({prov['runs']} runs "
        f"{prov['cpu_seconds_runs']:.1f} s + {prov['packings']} packings {prov['cpu_seconds_packings']:.1f} s; "
        f"user + system seconds of each jamsim process, getrusage"
        + (f"; includes {prov['superseded_runs']} runs superseded by an extension" if prov.get('superseded_runs') else "")
        + ")",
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


def jamsim_timing(path):
    """jamsim's own clock of one run or packing file (/jammap/timing): wall seconds of the
    whole command (single-threaded: its CPU time on a quiet machine) and particle-steps."""
    import h5py  # only the scripts that read run files need it

    with h5py.File(path, "r") as f:
        profile = json.loads(f["/jammap/timing"].attrs["profile"])
    seconds = float(profile.get("total_wall_seconds", profile["wall_seconds"]))
    steps = float(profile.get("particle_steps_per_second", 0)) * float(profile["wall_seconds"])
    return seconds, steps


def wall_seconds(path):
    return jamsim_timing(path)[0]


def early_stop_rows(paths):
    """One row per `jamana early-stop` output: the run's parameters, both regimes, the stop
    time, the simulated time saved and what moved (tables/early_stop.csv and the accuracy study)."""
    import pandas as pd

    rows = []
    for path in paths:
        e = load_json(path)
        rows.append({**params_of(path), "regime_full": e["full"]["regime"], "regime_stopped": e["stopped"]["regime"],
                     "same_regime": e["same_regime"], "stop_time": e["stop_time"], "run_until": e["run_until"],
                     "saved_time": e["saved_time"], "t_jam_full": e["full"]["t_jam"],
                     "delta_t_jam": e["delta_t_jam"], "delta_slip_strain": e["delta_slip_strain"]})
    df = pd.DataFrame(rows).sort_values(["mu", "sigma", "phi", "seed"]).reset_index(drop=True)
    for c in ("delta_t_jam", "delta_slip_strain", "stop_time", "t_jam_full"):
        df[c] = pd.to_numeric(df[c])
    return df


def creator_versions(paths):
    """The jamsim that made these run or packing files, as they record it
    (/h5md/creator version): "0.1.0 (rev)", or "0.1.0 (a) for 40 files, 0.1.0 (b) for 6"
    when they were made by several builds. The binary at table time may be another one."""
    import collections

    import h5py  # only the scripts that read run files need it

    counts = collections.Counter()
    for path in paths:
        with h5py.File(path, "r") as f:
            v = f["/h5md/creator"].attrs["version"]
        counts[v.decode() if isinstance(v, bytes) else str(v)] += 1
    if len(counts) == 1:
        return next(iter(counts))
    return ", ".join(f"{v} for {n} files" for v, n in counts.most_common())


def tool_version(path, name):
    """`jamsim --version` -> "0.1.0 (git revision)"."""
    import subprocess

    out = subprocess.run([path, "--version"], text=True, capture_output=True, check=True).stdout
    return out.strip().removeprefix(name + " ")
