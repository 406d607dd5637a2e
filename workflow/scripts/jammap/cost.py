"""The cost of a jamsim process is its CPU time: user + system seconds of the child from
getrusage (os.wait4), not the wall time of a job that may have shared its core.

    python3 -m jammap.cost run COST.json [--share SHARED.json] -- jamsim run SCENE --from PACKING -o RUN.h5
        runs the command, waits for it with wait4 and writes COST.json
        {"cpu_seconds", "user_seconds", "system_seconds", "wall_seconds", "max_rss_kb"}
        atomically, only if the command succeeded; exits with the command's status.
        --share: the command continues a process that several runs share (a settled state,
        jamsim settle): COST.json also records that process's CPU (shared_cpu_seconds) and
        its cost file (shared_cost); with_shares splits it over the runs that name it.
    python3 -m jammap.cost share BATCH_DIR SEED COST.json
        one run's share of a `jamsim batch` process: the batch's CPU seconds split over its
        runs in proportion to each run's own clock (RUN.timing.json total_wall_seconds;
        the runs of a batch run one after the other in one single-threaded process).
"""
import json
import os
import subprocess
import sys
import tempfile
import time


def atomic_json(path, obj):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=d, prefix=os.path.basename(path) + ".tmp.")
    with os.fdopen(fd, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def measure(command):
    """Run command; return (exit status, cost dict from the child's rusage)."""
    start = time.monotonic()
    child = subprocess.Popen(command)
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    cost = {"cpu_seconds": usage.ru_utime + usage.ru_stime, "user_seconds": usage.ru_utime,
            "system_seconds": usage.ru_stime, "wall_seconds": time.monotonic() - start,
            "max_rss_kb": usage.ru_maxrss, "measure": "getrusage of the jamsim process (os.wait4)"}
    return child.returncode, cost


def load(path):
    with open(path) as f:
        return json.load(f)


def cpu_seconds(path):
    return float(load(path)["cpu_seconds"])


def file_of(path, work):
    """The cost JSON of a run or packing file under the work directory: WORK/X.h5 has its
    cost at WORK/cost/X.json (the rules write it there: runs, packings, rotate, cycle)."""
    rel = os.path.relpath(path, work)
    if rel.startswith(".."):
        raise ValueError(f"{path}: not under the work directory {work}")
    return os.path.join(work, "cost", os.path.splitext(rel)[0] + ".json")


def _own_clock(run_path):
    from .provenance import read_timing

    profile = read_timing(run_path)
    return float(profile.get("total_wall_seconds", profile["wall_seconds"]))


def share(batch_dir, seed, out):
    batch = load(os.path.join(batch_dir, "cost.json"))
    runs = sorted(p for p in os.listdir(batch_dir) if p.startswith("seed~") and p.endswith(".h5"))
    clocks = {p: _own_clock(os.path.join(batch_dir, p)) for p in runs}
    mine = clocks[f"seed~{seed}.h5"]
    fraction = mine / sum(clocks.values()) if sum(clocks.values()) > 0 else 1 / len(runs)
    cost = {k: batch[k] * fraction for k in ("cpu_seconds", "user_seconds", "system_seconds", "wall_seconds")}
    cost.update({"max_rss_kb": batch["max_rss_kb"], "batch_fraction": fraction,
                 "measure": "share of the jamsim batch process's getrusage, by the runs' own clocks"})
    atomic_json(out, cost)


def with_shares(costs):
    """{file: jamsim CPU seconds} from {file: its cost dict}: a run's own seconds, plus, where
    it continued a shared process (shared_cost), that process's CPU split evenly over the runs
    here that name the same one. Taken where the costs are read, not when a run is made, so
    that a later run of the same state (a delta_sigma added) changes no run's recorded cost:
    the seconds of the files given add up to all the CPU they needed. A process is its cost
    file and the CPU it recorded: a state settled again (a fresh machine making some of its
    runs again, the others kept as summaries) is a second process at the same path, and its
    CPU is split over the runs that continued it, beside the first's over theirs."""
    sharing = {}
    for f, c in costs.items():
        if "shared_cost" in c:
            sharing.setdefault((c["shared_cost"], float(c["shared_cpu_seconds"])), []).append(f)
    out = {f: float(c["cpu_seconds"]) for f, c in costs.items()}
    for members in sharing.values():
        for f in members:
            out[f] += float(costs[f]["shared_cpu_seconds"]) / len(members)
    return out


def main(argv):
    shared = None
    if len(argv) >= 6 and argv[0] == "run" and argv[2] == "--share" and argv[4] == "--":
        shared, argv = argv[3], argv[:2] + argv[4:]
    if len(argv) >= 4 and argv[0] == "run" and argv[2] == "--":
        status, cost = measure(argv[3:])
        if status == 0:
            cost["command"] = argv[3:]
            if shared:
                cost.update(shared_cost=shared, shared_cpu_seconds=cpu_seconds(shared))
            atomic_json(argv[1], cost)
        return status
    if len(argv) == 4 and argv[0] == "share":
        share(*argv[1:])
        return 0
    print("usage: python3 -m jammap.cost run COST.json [--share SHARED.json] -- COMMAND... | share BATCH_DIR SEED COST.json",
          file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
