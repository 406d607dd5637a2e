#!/usr/bin/env python3
"""Regenerate every published result from one clean commit (issue 17; docs/workflow.md,
"Regenerating every published result"):

    /usr/bin/python3 workflow/scripts/regenerate_results.py            # every stage, in order
    /usr/bin/python3 workflow/scripts/regenerate_results.py --list     # the stages, their outputs, their cost
    /usr/bin/python3 workflow/scripts/regenerate_results.py --only main --only plates
    /usr/bin/python3 workflow/scripts/regenerate_results.py --dry-run  # snakemake -n of each stage, nothing written

Each stage runs the committed commands that made its results, as the results' own READMEs,
headers and docs give them, into their committed places. Resumable: a stage whose outputs
all name the current code revision (`repository REV` in their versions line, not -dirty)
is skipped; inside a stage Snakemake's and the mapping driver's own incrementality resume
it. After a stage's commands, `results_prose.py --stage NAME` rewrites the generated blocks
of the hand-written pages that quote its tables (jammap/prose.py: results/README.md,
results/plates/README.md, docs/accuracy.md). The tree must be clean (the stages' own
outputs aside, so that an interrupted regeneration can be resumed): anything else
uncommitted is refused with exit 2.

Not part of it (hours to days of CPU, run as campaigns): config/experiments-paper*.yaml and
`accuracy_lines.py run` (config/accuracy-lines.yaml); the line-level accuracy study's stage
makes its tables from the committed summaries (restore + tables), pinned to the study's
own engine."""
import argparse
import glob
import json
import os
import re
import resource
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import provenance  # noqa: E402
from jammap import prose  # noqa: E402

PY = "/usr/bin/python3"
SNAKEMAKE = ["/usr/bin/snakemake", "-s", "workflow/Snakefile", "--profile", "workflow/profiles/local"]
LOG_DIR = "results/work/regenerate"  # ignored by results/.gitignore (work/)
PLATES = ("layer-r02", "layer-r10", "packing")


def snakemake(config, *targets):
    return SNAKEMAKE + ["--configfile", config, "--cores", "{cores}", *targets]


def mapping(config, cores="{cores}"):
    return [PY, "workflow/scripts/map.py", "--configfile", config, "--profile", "workflow/profiles/local",
            "--cores", cores]


def map_dry_run(config):
    """The mapping driver has no dry run; its first Snakemake call (map_runs) does."""
    return SNAKEMAKE + ["--configfile", config, "--cores", "{cores}", "map_runs", "-n"]


# The stages, in the order they run (later stages read earlier ones' outputs: the main job's
# convergence figure draws the uniform sweep's uniform_convergence.csv). For each:
#   commands  what makes the results (the committed commands; {cores} = --cores)
#   dry       what --dry-run runs instead (None: the commands are only printed)
#   outputs   the committed files or directories it writes (git-tracked files under them)
#   stamps    files whose versions line must name the current revision for a skip
#   retires   committed files it supersedes (deleted after the stage succeeds)
#   jamsim    False if it runs no simulation (its tables' "cpu time" is not spent again)
#   pinned_engine  its runs come from the engine its config names, not build/ (no build check)
#   source    where the command is documented
STAGES = [
    dict(name="validation", source="docs/validation.md (Measured agreement)",
         commands=[[PY, "tests/lammps/compare_lammps.py", "--jamsim", "build/engine/jamsim", "--table", "docs/validation.md"]],
         dry=None, outputs=["docs/validation.md"], stamps=["docs/validation.md"],
         note="the agreement table of docs/validation.md (its marked block); ~7 s (the ctest validation.lammps)"),
    dict(name="uniform", source="config/uniform.yaml header, results/README.md",
         commands=[snakemake("config/uniform.yaml", "all", "uniform_convergence", "early_stop_report")],
         dry=[snakemake("config/uniform.yaml", "all", "uniform_convergence", "early_stop_report") + ["-n"]],
         outputs=["results/uniform/tables"],
         stamps=["results/uniform/tables/uniform_convergence.md", "results/uniform/tables/early_stop.md"],
         retires=["results/uniform/tables/runs-7744ec4.csv"],
         note="the uniform sweep (88 runs) re-run: its own runs.csv replaces runs-7744ec4.csv, the costs "
              "are getrusage CPU (no x 0.55)"),
    dict(name="main", source="results/README.md, ./jammap.sh run",
         commands=[mapping("config/default.yaml")], dry=[map_dry_run("config/default.yaml")],
         outputs=["results/tables", "results/figures"],
         stamps=["results/tables/phase_lines.md", "results/tables/map_lines.md", "results/tables/map_rounds.md",
                 "results/tables/phase_points.md"],
         note="the main job's mapping (./jammap.sh run without the set-up)"),
    dict(name="plates", source="results/plates/README.md, config/plates-*.yaml headers",
         commands=[mapping(f"config/plates-{p}.yaml", cores="1") for p in PLATES]
         + [[PY, "workflow/scripts/plates_table.py", "--collect"]],
         dry=[map_dry_run(f"config/plates-{p}.yaml") for p in PLATES],
         outputs=[f"results/plates/{p}/{f}" for p in PLATES for f in ("tables", "summary.csv")]
         + ["results/plates/plates.md", "results/plates/plates.csv", "results/plates/phi_scales.md",
            "results/plates/phi_scales.csv", "results/plates/paper_anchors.md", "results/plates/paper_anchors.csv"],
         stamps=[f"results/plates/{p}/tables/phase_lines.md" for p in PLATES] + ["results/plates/plates.md"],
         note="three mappings, one core each as committed (a budget of 64 runs each, config/plates-*.yaml), "
              "then the tables"),
    dict(name="accuracy", source="docs/accuracy.md, config/accuracy.yaml header",
         commands=[snakemake("config/accuracy.yaml", "accuracy")],
         dry=[snakemake("config/accuracy.yaml", "accuracy") + ["-n"]],
         outputs=["results/accuracy/accuracy.csv", "results/accuracy/accuracy.md", "results/accuracy/accuracy.png",
                  "results/accuracy/early_stop.csv"],
         stamps=["results/accuracy/accuracy.md"], note="the knob-by-knob accuracy study"),
    dict(name="accuracy_lines", source="docs/accuracy.md (What accuracy costs at the level of the lines)",
         commands=[[PY, "workflow/scripts/accuracy_lines.py", "restore"],
                   [PY, "workflow/scripts/accuracy_lines.py", "tables"]],
         dry=None, jamsim=False, pinned_engine=True, needs="build-campaign/analysis/jamana",
         outputs=["results/accuracy/lines.csv", "results/accuracy/lines.md", "results/accuracy/lines.png",
                  "results/accuracy-lines/configs"],
         stamps=["results/accuracy/lines.md"],
         note="NOT re-run: pinned to its own engine (config/accuracy-lines.yaml `engine:`, build-campaign/), "
              "the tables made from the committed summaries (restore + tables); `run` is a campaign"),
    dict(name="experiments", source="results/README.md, config/experiments.yaml header",
         commands=[snakemake("config/experiments.yaml", "experiments")],
         dry=[snakemake("config/experiments.yaml", "experiments") + ["-n"]],
         outputs=["results/experiments/tables", "results/experiments/figures", "results/paper-comparison.md"],
         stamps=[f"results/experiments/tables/{t}.md" for t in
                 ("force_network", "response_runs", "response_summary", "cycle_runs", "cycle_summary", "hessian")],
         note="the paper's experiments at draft fidelity (experiments/discussion.md is hand-written)"),
    dict(name="probe", source="results/README.md, config/experiments-probe.yaml header",
         commands=[snakemake("config/experiments-probe.yaml", "fragility")],
         dry=[snakemake("config/experiments-probe.yaml", "fragility") + ["-n"]],
         outputs=["results/experiments-probe/tables", "results/experiments-probe/figures"],
         stamps=["results/experiments-probe/tables/response_runs.md", "results/experiments-probe/tables/response_summary.md"],
         note="3 rotate runs at paper fidelity"),
    dict(name="bench", source="bench/RESULTS.md (its generated block)",
         commands=[[PY, "bench/vs_lammps.py", "--jamsim", "build/engine/jamsim", "--reps", "9"]],
         dry=None, outputs=["bench/RESULTS.md", "bench/results.csv"], stamps=["bench/RESULTS.md"],
         note="timings: wants a quiet machine, run last; the last full run took 8 min 17 s wall with its "
              "states cached (bench/cache/, not committed); preparing the scaling states up to 96x96x8 on a "
              "fresh clone is not recorded (hours at load 8, bench/RESULTS.md)"),
]
BY_NAME = {s["name"]: s for s in STAGES}
# Committed results that no stage writes: campaigns of hours to days, resumed across sessions
# from what they commit, each made by the command its source names (not re-run here).
CAMPAIGNS = [
    dict(prefix="results/experiments-paper/summaries/", source="config/experiments-paper.yaml header; docs/workflow.md",
         note="the paper's experiments at paper fidelity: the compact summaries of the finished runs"),
    dict(prefix="results/experiments-paper/settle-probe/", source="docs/workflow.md (The settle probe)",
         note="does a state stop under sigma = 1e-2 (issue 20 item 4): workflow/scripts/settle_probe.py, the commands "
              "in its table's header"),
    dict(prefix="results/plates/packing-paper/", source="config/plates-packing-paper.yaml header",
         note="stage 5 of the paper campaign: the lines at sigma = 0.5 at paper fidelity with the packing-cut plates; "
              "its summary.csv by workflow/scripts/plates_table.py --collect-paper"),
]


def in_campaign(path):
    return any(path.startswith(c["prefix"]) for c in CAMPAIGNS)
# The hand-written pages' generated blocks (jammap/prose.py): after a stage's commands, the
# blocks made from its tables are rewritten (results_prose.py --stage NAME), so the pages
# are among its outputs; a block made from two stages' tables is rewritten after either.
PROSE = [PY, "workflow/scripts/results_prose.py"]
for _s in STAGES:
    _s["prose"] = [b["name"] for b in prose.blocks_for([_s["name"]])]
    _s["outputs"] = _s["outputs"] + [p for p in prose.pages_of_stage(_s["name"]) if p not in _s["outputs"]]


def prose_command(stage):
    """The command that rewrites the stage's blocks, or None if it has none."""
    return PROSE + ["--stage", stage["name"]] if stage["prose"] else None

# "repository REV" in a table's versions line, "| repository | REV ..." in bench/RESULTS.md's block
REPOSITORY = re.compile(r"repository(?: \|)? ([0-9a-f]{7,}(?:-dirty)?|unknown)\b")
CPU_LINE = re.compile(r"cpu time: ([0-9.]+) s in jamsim")


def git(*args):
    return subprocess.run(["git", "-C", ROOT, *args], text=True, capture_output=True, check=True).stdout


def tracked_under(paths):
    """The git-tracked files under these files or directories."""
    out = git("ls-files", "-z", "--", *paths)
    return [p for p in out.split("\0") if p]


def stage_files(stage):
    """Every committed file the stage writes or retires."""
    return sorted(set(tracked_under(stage["outputs"])) | set(stage.get("retires", [])))


VERSIONS = re.compile(r"^(?:- |# )?[Vv]ersions: ")


def versions_lines(text):
    """A table's versions lines: in its header ("- versions: ...", "# versions: ..."), or
    for results/plates/plates.md one "Versions: ..." line per build, below its table."""
    return [line for line in text.splitlines() if VERSIONS.match(line)]


def _stamp_of(path):
    """(text, generated blocks) of a result: the blocks of a page with marked blocks
    (docs/validation.md, bench/RESULTS.md), else None; ("", None) for a missing file."""
    if not os.path.exists(path):
        return "", None
    with open(path, errors="replace") as f:
        text = f.read()
    if path.endswith(".md") and "<!-- begin " in text:
        return text, re.findall(r"<!-- begin [^\n]*-->\n(.*?)<!-- end ", text, re.S)
    return text, None


def stamped_revisions(path):
    """The revisions named by the versions lines of a result (or the generated block of a
    page: docs/validation.md, bench/RESULTS.md)."""
    text, blocks = _stamp_of(path)
    if blocks is not None:
        return [m for b in blocks for m in REPOSITORY.findall(b)]
    return [r for line in versions_lines(text) for r in REPOSITORY.findall(line)]


JAMSIM_VERSION = re.compile(r"\b(\d+\.\d+\.\d+ \([0-9a-f]+(?:-dirty)?\))")


def stamped_jamsim(path):
    """The jamsim builds a result names ("0.1.0 (rev)"): in a table's versions line the
    builds that made its run files, in a page's block the build that was measured."""
    text, blocks = _stamp_of(path)
    if blocks is not None:
        return [m for b in blocks for m in re.findall(r"jamsim " + JAMSIM_VERSION.pattern, b)]
    return [v for line in versions_lines(text) if "ersions: jamsim " in line
            for v in JAMSIM_VERSION.findall(line.split("ersions: jamsim ", 1)[1].split("; jamana", 1)[0])]


def current_jamsim():
    """build/engine/jamsim's "0.1.0 (rev)", or None without a build."""
    try:
        out = subprocess.run([os.path.join(ROOT, "build", "engine", "jamsim"), "--version"], text=True,
                             capture_output=True).stdout
    except OSError:
        return None
    m = JAMSIM_VERSION.search(out)
    return m.group(1) if m else None


def is_current(stage, revision, jamsim):
    """True if every stamp names `revision` and (unless the stage is pinned to its own
    engine) only the jamsim build `jamsim`: the stage is done. A table that names another
    build was made from stale run files (a work directory left from an older engine)."""
    for path in stage["stamps"]:
        revs = stamped_revisions(os.path.join(ROOT, path))
        if not revs or any(r != revision for r in revs):
            return False
        if not stage.get("pinned_engine"):
            builds = stamped_jamsim(os.path.join(ROOT, path))
            if jamsim is None or not builds or any(b != jamsim for b in builds):
                return False
    return True


def recorded_cpu(stage):
    """(seconds, measure) of jamsim as the stage's committed tables record it: the distinct
    "cpu time" lines of its files, summed (tables made from the same runs repeat one line).
    measure: "getrusage" if every line is CPU, else "clock" (older tables: jamsim's own wall
    clock, an upper bound of its CPU on a shared machine)."""
    lines = set()
    for path in stage_files(stage):
        full = os.path.join(ROOT, path)
        if not os.path.isfile(full) or not path.endswith((".md", ".csv")):
            continue
        with open(full, errors="replace") as f:
            for line in f.readlines()[:12]:
                if CPU_LINE.search(line):
                    lines.add(line.strip().lstrip("-# ").strip())
    if not lines:
        return None, None
    seconds = sum(float(CPU_LINE.search(line).group(1)) for line in lines)
    measure = "getrusage" if all("getrusage" in line for line in lines) else "clock"
    return seconds, measure


# getrusage CPU / jamsim's own clock, measured on 6 runs of the uniform sweep re-run under
# getrusage (results/README.md): turns the older tables' clock figures into a CPU estimate
# (an extrapolation for the experiments, whose runs are longer and were not re-measured).
CPU_PER_CLOCK = 0.55


def estimate(stage):
    """(text, upper bound s, estimate s) of the stage's jamsim CPU, from its tables' headers."""
    seconds, measure = recorded_cpu(stage)
    if not stage.get("jamsim", True):
        return "no jamsim run", 0.0, 0.0
    if seconds is None:
        return "jamsim CPU not recorded", 0.0, 0.0
    if measure == "getrusage":
        return "%.0f s jamsim CPU" % seconds, seconds, seconds
    return ("<= %.0f s clock, ~%.0f s CPU" % (seconds, CPU_PER_CLOCK * seconds), seconds,
            CPU_PER_CLOCK * seconds)


def list_stages():
    upper = total = 0.0
    revision, jamsim = provenance.repository_version(ROOT), current_jamsim()
    print(f"code revision: {revision}; build/engine/jamsim: {jamsim or 'not built'}")
    for s in STAGES:
        text, bound, seconds = estimate(s)
        upper, total = upper + bound, total + seconds
        done = "current" if is_current(s, revision, jamsim) else "to run"
        print(f"{s['name']:15s} {text:32s} [{done}]  {s['note']}")
        print(f"{'':15s} made as: {s['source']}")
        for c in s["commands"]:
            print(f"{'':15s}   {' '.join(c)}")
        if s["prose"]:
            print(f"{'':15s}   then: {' '.join(prose_command(s))}  (blocks: {', '.join(s['prose'])})")
        print(f"{'':15s} writes: {', '.join(s['outputs'])}"
              + (f"; retires: {', '.join(s['retires'])}" if s.get("retires") else ""))
    for c in CAMPAIGNS:
        print(f"{'campaign':15s} {c['prefix']}  (not re-run here)  {c['note']}")
        print(f"{'':15s} made as: {c['source']}")
    print(f"total estimate: ~{total:.0f} s of jamsim CPU ({total / 3600:.2f} CPU-h), at most {upper:.0f} s "
          f"({upper / 3600:.2f} h), from the committed tables' cpu time lines (clock = jamsim's own wall clock "
          f"on a shared machine, an upper bound; ~ = x {CPU_PER_CLOCK} CPU per clock, results/README.md); "
          "bench and validation not counted")


def dirty_files(stages):
    """Uncommitted changes outside the stages' own outputs (those are allowed, so an
    interrupted regeneration can be resumed)."""
    allowed = [p.rstrip("/") for s in stages for p in s["outputs"] + s.get("retires", [])] + [LOG_DIR]
    out = []
    for line in git("status", "--porcelain", "-z").split("\0"):
        if not line:
            continue
        path = line[3:]
        if not any(path == a or path.startswith(a + "/") for a in allowed):
            out.append(path)
    return out


def run(cmd, cores, dry):
    """Run one command; a dry run prints only Snakemake's job counts (or its error)."""
    argv = [c.replace("{cores}", str(cores)) for c in cmd]
    print("regenerate: " + ("(dry run) " if dry else "") + " ".join(argv), file=sys.stderr, flush=True)
    if not dry:
        return subprocess.run(argv, cwd=ROOT).returncode
    p = subprocess.run(argv, cwd=ROOT, text=True, capture_output=True)
    text = p.stdout + p.stderr
    stats = re.search(r"Job stats:\n(.*?)\n\n", text, re.S)
    print(stats.group(1) if p.returncode == 0 and stats else
          "nothing to be done" if p.returncode == 0 else "\n".join(text.strip().splitlines()[-15:]), file=sys.stderr)
    return p.returncode


def run_stage(stage, cores, revision, jamsim):
    """Run a stage; its record (wall, CPU of every process it waited for, jamsim CPU as its
    tables record it) goes to results/work/regenerate/STAGE.json."""
    need = stage.get("needs")
    if need and not os.path.exists(os.path.join(ROOT, need)):
        print(f"regenerate: {stage['name']}: {need} is missing (build it as the header of "
              f"config/accuracy-lines.yaml says)", file=sys.stderr)
        return 2
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    for cmd in stage["commands"] + ([prose_command(stage)] if stage["prose"] else []):
        rc = run(cmd, cores, False)
        if rc != 0:
            print(f"regenerate: {stage['name']}: failed (exit {rc}); rerun the same command to resume",
                  file=sys.stderr)
            return rc
    for path in stage.get("retires", []):
        if os.path.exists(os.path.join(ROOT, path)):
            os.remove(os.path.join(ROOT, path))
            print(f"regenerate: {stage['name']}: removed {path} (superseded; `git rm` it)", file=sys.stderr)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    seconds, measure = recorded_cpu(stage)
    record = {"stage": stage["name"], "revision": revision, "wall_seconds": time.monotonic() - t0,
              "cpu_seconds_processes": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
              "jamsim_cpu_seconds_recorded": seconds if stage.get("jamsim", True) else 0.0,
              "jamsim_cpu_measure": measure, "finished": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    os.makedirs(os.path.join(ROOT, LOG_DIR), exist_ok=True)
    with open(os.path.join(ROOT, LOG_DIR, stage["name"] + ".json"), "w") as f:
        json.dump(record, f, indent=1)
    if not is_current(stage, revision, jamsim):
        print(f"regenerate: {stage['name']}: ran, but its outputs do not all name repository {revision} and "
              f"jamsim {jamsim} (run files left from another build? regenerate in a fresh clone)", file=sys.stderr)
        return 1
    return 0


def summary(names):
    lines = ["| stage | wall s | CPU s (all its processes, getrusage) | jamsim CPU s (its tables) | finished |",
             "|---|---|---|---|---|"]
    for name in names:
        path = os.path.join(ROOT, LOG_DIR, name + ".json")
        if not os.path.exists(path):
            lines.append(f"| {name} | | | | not run |")
            continue
        with open(path) as f:
            r = json.load(f)
        jam = r["jamsim_cpu_seconds_recorded"]
        lines.append(f"| {name} | {r['wall_seconds']:.0f} | {r['cpu_seconds_processes']:.0f} | "
                     f"{'' if jam is None else '%.1f' % jam} | {r['finished']} ({r['revision']}) |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(ROOT, LOG_DIR, "summary.md"), "w") as f:
        f.write(text)
    print(text, end="")


def build():
    for cmd in (["cmake", "-S", ".", "-B", "build", "-DCMAKE_BUILD_TYPE=Release"],
                ["cmake", "--build", "build", "-j", str(os.cpu_count())]):
        if subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL).returncode != 0:
            print("regenerate: the build failed: " + " ".join(cmd), file=sys.stderr)
            return 1
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="workflow/scripts/regenerate_results.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="list the stages, what they write and their recorded cost")
    ap.add_argument("--only", action="append", metavar="NAME", help="run only this stage (repeatable)")
    ap.add_argument("--dry-run", action="store_true", help="snakemake -n of each stage (nothing written)")
    ap.add_argument("--force", action="store_true", help="run a stage even if its outputs name this revision")
    ap.add_argument("--cores", type=int, default=os.cpu_count())
    ap.add_argument("--no-build", action="store_true", help="use build/ as it is (default: cmake --build it first)")
    args = ap.parse_args(argv)
    for name in args.only or []:
        if name not in BY_NAME:
            print(f"regenerate: --only {name}: not a stage (expected one of {', '.join(BY_NAME)})", file=sys.stderr)
            return 2
    if args.list:
        list_stages()
        return 0
    stages = [s for s in STAGES if not args.only or s["name"] in args.only]
    dirty = dirty_files(STAGES)
    if dirty:
        print(f"regenerate: the tree has uncommitted changes ({dirty[0]}"
              f"{' and %d more' % (len(dirty) - 1) if len(dirty) > 1 else ''}); commit them first: "
              "published results come from one clean commit", file=sys.stderr)
        return 2
    revision = provenance.repository_version(ROOT)
    if args.dry_run:
        for s in stages:
            print(f"regenerate: stage {s['name']}", file=sys.stderr)
            for cmd in s["dry"] or s["commands"]:
                if s["dry"] is None:
                    print("regenerate: (not run in a dry run) " + " ".join(cmd), file=sys.stderr)
                elif run(cmd, args.cores, True) != 0:
                    return 1
            if s["prose"]:
                # nothing written: the blocks checked against the tables as they are now
                c = subprocess.run(prose_command(s) + ["--check"], cwd=ROOT, text=True, capture_output=True)
                print("regenerate: (dry run) then " + " ".join(prose_command(s)) + ": "
                      + {0: "its blocks agree with the committed tables",
                         1: "its blocks would be rewritten"}.get(c.returncode, c.stderr.strip()), file=sys.stderr)
        return 0
    if not args.no_build and build() != 0:
        return 1
    for s in stages:
        if not args.force and is_current(s, revision, current_jamsim()):
            print(f"regenerate: {s['name']}: its outputs name {revision}; skipped", file=sys.stderr)
            continue
        print(f"regenerate: stage {s['name']} ({s['note']})", file=sys.stderr, flush=True)
        rc = run_stage(s, args.cores, revision, current_jamsim())
        if rc != 0:
            summary([t["name"] for t in stages])
            return rc
    summary([t["name"] for t in stages])
    return 0


if __name__ == "__main__":
    sys.exit(main())
