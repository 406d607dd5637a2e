"""What produced a table (docs/workflow.md, "Outputs"): the config's name, fidelity and
hash, the versions of everything involved, and the jamsim CPU time behind it."""
import collections
import hashlib
import json
import os
import platform
import subprocess

import yaml


def timing_path(path):
    """Where jamsim writes the wall clock of run or packing file RUN.h5: RUN.timing.json,
    beside it (not in it, so that two runs of a scene are the same bytes)."""
    return (path[:-3] if path.endswith(".h5") else path) + ".timing.json"


def read_timing(path):
    """jamsim's timing profile of a run or packing file: its sidecar RUN.timing.json, or,
    for files written before the sidecar, the /jammap/timing attribute inside."""
    if os.path.exists(timing_path(path)):
        with open(timing_path(path)) as f:
            return json.load(f)
    import h5py  # only older files need it

    with h5py.File(path, "r") as f:
        return json.loads(f["/jammap/timing"].attrs["profile"])


def jamsim_timing(path):
    """jamsim's own clock of one run or packing file (read_timing): wall seconds of the
    whole command (single-threaded: its CPU time on a quiet machine) and particle-steps."""
    return profile_timing(read_timing(path))


def profile_timing(profile):
    """(wall seconds of the whole command, particle-steps) of a timing profile."""
    seconds = float(profile.get("total_wall_seconds", profile["wall_seconds"]))
    steps = float(profile.get("particle_steps_per_second", 0)) * float(profile["wall_seconds"])
    return seconds, steps


def wall_seconds(path):
    return jamsim_timing(path)[0]


def creator_version(path):
    """/h5md/creator version of a run or packing file."""
    import h5py

    with h5py.File(path, "r") as f:
        v = f["/h5md/creator"].attrs["version"]
    return v.decode() if isinstance(v, bytes) else str(v)


def creator_versions(paths, recorded=None):
    """The jamsim that made these run or packing files, as they record it
    (/h5md/creator version): "0.1.0 (rev)", or "0.1.0 (a) for 40 files, 0.1.0 (b) for 6"
    when they were made by several builds. The binary at table time may be another one.
    recorded: {path: summary} for files that are gone (jammap.summaries)."""
    recorded = recorded or {}
    counts = collections.Counter()
    for path in paths:
        counts[recorded[path]["creator_version"] if path in recorded else creator_version(path)] += 1
    if len(counts) == 1:
        return next(iter(counts))
    return ", ".join(f"{v} for {n} files" for v, n in counts.most_common())


def tool_version(path, name):
    """`jamana --version` -> "0.1.0 (git revision)"."""
    out = subprocess.run([path, "--version"], text=True, capture_output=True, check=True).stdout
    return out.strip().removeprefix(name + " ")


# What "the code" of a result is: the sources of the binaries, the workflow and the configs.
# results/, docs/, tests/ and bench/ are not code: committing regenerated results or a
# documentation fix does not change the revision a table names, so a fresh clone's rerun
# of the main job reproduces its headers too (tests/workflow/compare_tables.py).
CODE_PATHS = ("CMakeLists.txt", "cmake", "engine", "analysis", "workflow", "config", "jammap.sh", "tools")


def _git(root, *args):
    return subprocess.run(["git", "-C", root, *args], text=True, capture_output=True, check=True).stdout.strip()


def repository_version(root):
    """The last commit that changed the code (CODE_PATHS), "-dirty" when the code has
    uncommitted changes; "unknown" outside git. A shallow clone names the commit it has."""
    try:
        rev = _git(root, "log", "-1", "--format=%h", "--abbrev=7", "--", *CODE_PATHS)
        changed = _git(root, "status", "--porcelain", "--untracked-files=no", "--", *CODE_PATHS)
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return (rev or "unknown") + ("-dirty" if changed else "")


def inside(path, directory):
    path, directory = os.path.realpath(path), os.path.realpath(directory)
    return path == directory or path.startswith(directory + os.sep)


def dirty_refusal(results, root, allow_dirty):
    """Why results may not be written to `results`, or None. Writing into the repository's
    results/ (what is committed and published) from code with uncommitted changes is
    refused: the header could not name the commit that made them. `allow_dirty: true`
    permits it for private work; the headers then say so."""
    if allow_dirty or not inside(results, os.path.join(root, "results")):
        return None
    version = repository_version(root)
    if not version.endswith("-dirty"):
        return None
    return (f"results: {results} is inside the repository's results/ and the code has uncommitted "
            f"changes ({version}); commit them first, write elsewhere (--config results=DIR), or set "
            f"allow_dirty: true for private work (the tables then say so)")


def config_text(config):
    return yaml.safe_dump(config, sort_keys=True)


def versions(jamsim_files, jamana, repo, recorded=None):
    import h5py
    import matplotlib
    import numpy
    import pandas
    import snakemake

    return {
        # jamsim: as the run files record it; jamana: the build that made the table
        "jamsim": creator_versions(jamsim_files, recorded),
        "jamana": tool_version(jamana, "jamana"),
        "snakemake": snakemake.__version__, "python": platform.python_version(),
        "numpy": numpy.__version__, "pandas": pandas.__version__, "h5py": h5py.__version__,
        "matplotlib": matplotlib.__version__, "repository": repository_version(repo)}


def provenance(params, runs, packings, note=None, cpu=None, extra_cpu=0.0, recorded=None):
    """(provenance, {run or packing file: jamsim seconds}) of a table made from these
    files; params: a rule's params with config, fidelity, jamana and repo. With cpu
    ({run or packing file: its cost JSON}, jammap.cost) the seconds are jamsim's CPU
    seconds (getrusage of the process); without, jamsim's own wall clock. extra_cpu: CPU
    spent on runs not in the table (a mapping's runs superseded by an extension).
    recorded: {file: summary} for summarised files (jammap.summaries), whose file is gone."""
    from . import cost as cost_module

    config = params.config
    recorded = recorded or {}
    # a run that continued a shared settle carries its share of that settle's CPU (with_shares)
    shared = cost_module.with_shares({p: cost_module.load(cpu[p]) for p in list(runs) + list(packings)}) if cpu else {}
    seconds = ((lambda p: shared[p]) if cpu else
               (lambda p: profile_timing(recorded[p]["timing"])[0] if p in recorded else wall_seconds(p)))
    run_cost = {p: seconds(p) for p in runs}
    pack_cost = {p: seconds(p) for p in packings}
    prov = {
        "config_name": config["name"], "config_sha256": hashlib.sha256(config_text(config).encode()).hexdigest(),
        "fidelity": params.fidelity,
        "versions": versions(list(runs) + list(packings), params.jamana, params.repo, recorded),
        "runs": len(runs), "packings": len(packings),
        "cpu_seconds_runs": float(sum(run_cost.values())) + float(extra_cpu),
        "cpu_seconds_packings": float(sum(pack_cost.values())),
        "cpu_measure": "getrusage" if cpu else "wall",
    }
    if note is not None:
        prov["note"] = note
    prov["cpu_seconds_total"] = prov["cpu_seconds_runs"] + prov["cpu_seconds_packings"]
    return prov, {**run_cost, **pack_cost}


# where a table says the full config is: the phase sweep writes tables/config.yaml, the
# experiments point at the config file
CONFIG_IN_TABLES = "full config in tables/config.yaml"


def config_in_repository(prov):
    return f"config/{prov['config_name']}.yaml with schema defaults"


def lines(prov, where=CONFIG_IN_TABLES):
    """The header every table carries: config, versions, CPU time (and the sizing note)."""
    v = prov["versions"]
    out = [
        f"config: {prov['config_name']} (fidelity {prov['fidelity']}, sha256 {prov['config_sha256'][:12]}; {where})",
        f"versions: jamsim {v['jamsim']}; jamana {v.get('jamana', 'same build')}; snakemake {v['snakemake']}; "
        f"python {v['python']}; numpy {v['numpy']}; pandas {v['pandas']}; h5py {v['h5py']}; "
        f"matplotlib {v['matplotlib']}; repository {v['repository']}",
        f"cpu time: {prov['cpu_seconds_total']:.1f} s in jamsim ({prov['runs']} runs "
        f"{prov['cpu_seconds_runs']:.1f} s + {prov['packings']} packings {prov['cpu_seconds_packings']:.1f} s), "
        + ("user + system seconds of each jamsim process (getrusage)"
           + (f", {prov['superseded_runs']} runs superseded by an extension included" if prov.get("superseded_runs") else "")
           if prov.get("cpu_measure") == "getrusage" else
           "jamsim's own wall clock (single-threaded: its CPU time only on a quiet machine)"),
    ]
    if prov.get("note"):
        out.append(f"sizing: {prov['note']}")
    return out
