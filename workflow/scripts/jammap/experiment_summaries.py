"""The paper's experiments resumed from committed compact per-run summaries (docs/workflow.md,
"Resuming the experiments on another machine"): the mapping's design (jammap.summaries)
for the runs of an `experiments:` config.

Relative to WORK, the *compact set* is, per

    rotate run R      response/FID/R.json, settle/FID/R.json, cost/rotate/FID/R.json,
                      summary/rotate/FID/R.json; hessian/FID/R/rattler~N.json when `jamana
                      hessian` reads its final state; response/FID/threshold/T.json of its
                      threshold state when it has one (jamana response over every delta_sigma)
    cycle run C       cycle_analysis/FID/C.json, cost/cycle/FID/C.json, summary/cycle/FID/C.json
    constant run G    contacts/FID/G.json, cost/runs/FID/G.json, summary/runs/FID/G.json
                      (the grid: the force network)
    packing P         cost/packings/FID/P.json, summary/packings/FID/P.json

with summary/X.json beside the cost/X.json of each file X.h5 (jammap.summaries.file_of):
its creator version, jamsim's timing, bytes, sha256, and the sha256 of the scene file that
made it; a packing's also holds its φ on every scale (jammap.phi_scales), a run's the state
it starts from (jammap.start_state: normal stress and contacts at t = 0). Not in it: run
files, packings, scenes, logs, benchmarks, cycle_fit/ (remade from
the cycle_analysis JSONs).

A run is *summarised* when its run file is missing, every file of its compact set is there
and the scene this config makes for it is the one that made it (scene_sha256); then no
rule asks for its run file. A threshold state's runs go together: when one of them is to
be made again, so are the others (jamana response needs every run file of the state). A
packing is summarised likewise unless a run still to be made needs it.
"""
import argparse
import collections
import hashlib
import os
import subprocess
import sys

from . import experiments as exp
from . import phi_scales
from . import start_state
from . import summaries
from .grid import grid_table
from .paths import canon
from .scenes import prepare_scene, run_scene, scene_text

WHAT = "the compact set of an experiments config (docs/workflow.md, Resuming the experiments on another machine)"
WRITTEN_BY = "workflow/scripts/experiments_summaries.py save"
KINDS = ("rotate", "cycle", "runs")  # the run files' directories under WORK/KIND/FID/
LABELS = {"rotate": "rotate", "cycle": "cycle", "runs": "constant-sigma"}

# one run or packing: its file, the JSONs measured from it, its summary, its scene (the file
# the rule wrote, and the text this config makes for it now)
Unit = collections.namedtuple("Unit", "kind key h5 measured summary scene_file scene_text")


def scene_sha256(text):
    """sha256 of a scene file as the rules write it (printf '%s\\n' SCENE)."""
    return hashlib.sha256((text + "\n").encode()).hexdigest()


class Plan:
    """The units of an experiments config (the effective config, schema defaults filled in)
    under WORK, and which of them belong together."""

    def __init__(self, config, work):
        self.work, fid, E = work, config["fidelity"], config["experiments"]
        fixed = exp.fixed_values(config["grid"])
        rotate, cycle = exp.rotate_runs(E, fixed), exp.cycle_runs(E, fixed)
        hess = exp.hessian_runs(E, rotate)
        rattlers = [canon(n) for n in E.get("hessian", {}).get("rattler_min_contacts", [2, 3])]
        w = work

        def key(pattern, r):
            return f"{fid}/" + pattern.format(**r)

        # the threshold states: one jamana response over every rotate run of the state
        self.thresholds = {}  # threshold JSON -> keys of its rotate runs
        self.threshold_of = {}
        for t in exp.threshold_states(E, fixed):
            tfile = f"{w}/response/{fid}/threshold/" + exp.THRESHOLD_LEVELS.format(**t) + ".json"
            members = [key(exp.ROTATE_LEVELS, r) for r in exp.threshold_members(E, rotate, t)]
            self.thresholds[tfile] = members
            for m in members:
                self.threshold_of[m] = tfile
        self.hessian = {}  # rotate key -> its hessian JSONs
        for r in hess:
            k = key(exp.ROTATE_LEVELS, r)
            self.hessian[k] = [f"{w}/hessian/{k}/rattler~{n}.json" for n in rattlers]

        self.runs, self.packing_of = [], {}
        for r in rotate:
            k = key(exp.ROTATE_LEVELS, r)
            measured = [f"{w}/response/{k}.json", f"{w}/settle/{k}.json", f"{w}/cost/rotate/{k}.json"]
            measured += self.hessian.get(k, []) + ([self.threshold_of[k]] if k in self.threshold_of else [])
            self._add("rotate", k, measured, f"{w}/scenes/{fid}/rotate/" + exp.ROTATE_LEVELS.format(**r) + "/run.json",
                      scene_text(exp.rotate_scene(config, r)), r)
        for r in cycle:
            k = key(exp.CYCLE_LEVELS, r)
            self._add("cycle", k, [f"{w}/cycle_analysis/{k}.json", f"{w}/cost/cycle/{k}.json"],
                      f"{w}/scenes/{fid}/cycle/" + exp.CYCLE_LEVELS.format(**r) + "/run.json",
                      scene_text(exp.cycle_scene(config, r)), r)
        for r in grid_table(config["grid"]).to_dict("records"):
            rel = summaries.run_rel((fid, r["phi"], r["sigma"], r["mu"], r["seed"]))
            self._add("runs", rel, [f"{w}/contacts/{rel}.json", f"{w}/cost/runs/{rel}.json"],
                      f"{w}/scenes/{rel}/run.json", scene_text(run_scene(config, r)), r)
        self.packings = {}
        for phi, seed in sorted(set(self.packing_of.values()), key=lambda p: (float(p[0]), int(p[1]))):
            rel = summaries.packing_rel(fid, phi, seed)
            h5 = summaries.packing_file(w, fid, phi, seed)
            self.packings[(phi, seed)] = Unit(
                "packings", rel, h5, [summaries.packing_summaries(w, fid, phi, seed)["cost/packings"]],
                summaries.file_of(h5, w), f"{w}/scenes/{rel}/prepare.json",
                scene_text(prepare_scene(config, {"phi": phi, "seed": seed})))

    def _add(self, kind, key, measured, scene_file, text, run):
        h5 = f"{self.work}/{kind}/{key}.h5"
        self.runs.append(Unit(kind, key, h5, measured, summaries.file_of(h5, self.work), scene_file, text))
        self.packing_of[(kind, key)] = (run["phi"], run["seed"])

    def status(self):
        """(summarised runs {(kind, key)}, summarised packings {(phi, seed)}, summarised
        threshold JSONs): what no rule makes again (the module's docstring)."""
        done = {(u.kind, u.key) for u in self.runs if _summarised(u)}
        for members in self.thresholds.values():
            # a threshold state's runs go together: one to be made again means all of them
            if any(("rotate", m) not in done and not os.path.exists(f"{self.work}/rotate/{m}.h5") for m in members):
                done -= {("rotate", m) for m in members}
        thresholds = {t for t, members in self.thresholds.items() if any(("rotate", m) in done for m in members)}
        to_make = {self.packing_of[(u.kind, u.key)] for u in self.runs
                   if (u.kind, u.key) not in done and not os.path.exists(u.h5)}
        packings = {p for p, u in self.packings.items() if p not in to_make and _summarised(u)}
        return done, packings, thresholds


def _summarised(u):
    if os.path.exists(u.h5) or not all(map(os.path.exists, u.measured + [u.summary])):
        return False
    try:
        return summaries.load(u.summary).get("scene_sha256") == scene_sha256(u.scene_text)
    except (OSError, ValueError, AttributeError):  # an unreadable summary: the run is made again
        return False


def _scene_of(u):
    """sha256 of the scene file that made a unit's file, or None when it is gone."""
    if not os.path.exists(u.scene_file):
        return None
    with open(u.scene_file, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def save(config, work, dest):
    """Write the compact set of every finished run of the config (and of their packings)
    into dest, replacing an earlier save there. A run whose set is not complete (an
    analysis not made yet, its threshold state waiting for other runs) is left out and
    listed. Returns the manifest."""
    plan = Plan(config, work)

    def fill(out):
        saved, unfinished = [], []
        for u in plan.runs:
            why = _unfinished(u, plan)
            if why:
                unfinished.append(f"{u.kind}/{u.key}: {why}")
                continue
            saved.append(u)
        # a threshold state is saved with all its runs or not at all
        for tfile, members in plan.thresholds.items():
            keys = {("rotate", m) for m in members}
            if not keys <= {(u.kind, u.key) for u in saved}:
                for u in [u for u in saved if (u.kind, u.key) in keys]:
                    saved.remove(u)
                    unfinished.append(f"rotate/{u.key}: another run of its threshold state is not finished")
        if not saved:
            raise summaries.SaveError(f"{work}: no finished experiment run to save (expected run files or summaries "
                                      "with their analyses; run the experiments first)")
        for u in saved:
            extra = {"scene_sha256": _scene_of(u)}
            # the state the run starts from (jammed or not before the stress), for the tables
            if os.path.exists(u.h5) and (state := start_state.of_run_file(u.h5)):
                extra["start_state"] = state
            summaries.put(work, out, u.h5, u.measured, u.summary, extra)
        packings = sorted({plan.packing_of[(u.kind, u.key)] for u in saved}, key=lambda p: (float(p[0]), int(p[1])))
        for p in packings:
            u = plan.packings[p]
            if _unfinished(u, plan):
                raise summaries.SaveError(f"{u.measured[0]}: the packing of a finished run has no cost, file or scene; "
                                          "expected all three (run the experiments once more to remake it)")
            # the packing's phi on every scale, so that the tables have them without its file
            extra = {"scene_sha256": _scene_of(u)}
            if os.path.exists(u.h5) and (scales := phi_scales.packing_scales(u.h5)):
                extra["phi_scales"] = scales
            summaries.put(work, out, u.h5, u.measured, u.summary, extra)
        files = list(summaries.tree_files(out))
        per_run = sum(os.path.getsize(os.path.join(out, os.path.relpath(p, work))) for u in saved
                      for p in u.measured + [u.summary] if p not in plan.thresholds)
        return {"what": WHAT, "config_name": config["name"], "fidelity": config["fidelity"],
                "runs": dict(collections.Counter(u.kind for u in saved)), "packings": len(packings),
                "thresholds": sum(1 for t in plan.thresholds if os.path.exists(os.path.join(out, os.path.relpath(t, work)))),
                "unfinished_runs": unfinished, "files": len(files) + 1, "bytes": sum(map(os.path.getsize, files)),
                "bytes_per_run": round(per_run / len(saved)),
                "run_file_bytes": sum(summaries.load(os.path.join(out, os.path.relpath(u.summary, work)))["bytes"]
                                      for u in saved)}

    return summaries.write_set(dest, fill)


def _unfinished(u, plan):
    """Why a unit cannot be saved yet, or None."""
    missing = [p for p in u.measured if not os.path.exists(p)]
    if missing:
        return f"{os.path.relpath(missing[0], plan.work)} not made yet"
    if os.path.exists(u.h5):
        return None if os.path.exists(u.scene_file) else f"{os.path.relpath(u.scene_file, plan.work)} is missing"
    return None if os.path.exists(u.summary) else "no run file and no summary"


def restore(config, work, src):
    """Copy a set saved by save() into WORK (jammap.summaries.restore_set: a file already
    there is left alone when it has the same bytes, a different one is refused and nothing
    is copied). Refused too: a set that is not an experiments set, of another fidelity, or
    with no run of this config made from the scene this config makes for it (another
    config's set). A run of the set whose scene differs (a protocol number or scene value
    changed since) is restored but not summarised: it is made again, as a run whose file is
    here would be. Runs of the set that this config does not have (the full config's,
    restored under its stage-1 file) are restored and left alone.
    Returns (files copied, [runs of this config whose scene differs])."""
    plan = Plan(config, work)
    units = {os.path.relpath(u.summary, work): u for u in plan.runs}
    other_scene = []

    def check(manifest):
        if manifest.get("what") != WHAT:
            return (f"not a set of the experiments (saved as {manifest.get('what', 'something else')!r}); expected one "
                    f"written by {WRITTEN_BY}")
        if manifest.get("fidelity") != config["fidelity"]:
            return f"saved at fidelity {manifest.get('fidelity')!r}, expected this config's {config['fidelity']!r}"
        ours = 0
        for rel, u in units.items():
            path = os.path.join(src, rel)
            if not os.path.exists(path):
                continue
            try:
                saved = summaries.load(path).get("scene_sha256")
            except (OSError, ValueError, AttributeError) as e:
                return f"{rel}: not a readable summary ({e})"
            if saved == scene_sha256(u.scene_text):
                ours += 1
            else:
                other_scene.append(f"{u.kind}/{u.key}")
        if not ours:
            return (f"none of its runs is a run of config {config['name']!r} made from the scene it makes (saved from "
                    f"config {manifest.get('config_name')!r}{': every shared run has another scene' if other_scene else ''}); "
                    "expected a set saved from this config or one with the same runs")
        return None

    return summaries.restore_set(src, work, check, WRITTEN_BY), other_scene


def restored_outputs(config, work):
    """The outputs of the analyses of the summarised runs, whose rules now have no input:
    Snakemake must forget what it recorded for them (their input was the run file)."""
    plan = Plan(config, work)
    done, _, thresholds = plan.status()
    out = [p for u in plan.runs if (u.kind, u.key) in done for p in _analyses(u, plan)]
    return sorted(set(out)) + sorted(thresholds)


def present(config, work):
    """The analyses of every run whose run file is here (the target experiment_analyses:
    made before a save, so that the set holds every finished run). A threshold state needs
    every run file of the state."""
    plan = Plan(config, work)
    out = [p for u in plan.runs if os.path.exists(u.h5) for p in _analyses(u, plan)]
    out += [t for t, members in plan.thresholds.items() if all(os.path.exists(f"{work}/rotate/{m}.h5") for m in members)]
    return sorted(set(out))


def _analyses(u, plan):
    """A run's own analyses: its measured JSONs but the cost (an output of the run's rule)
    and the threshold state's (shared)."""
    return [p for p in u.measured if not p.startswith(f"{plan.work}/cost/") and p not in plan.thresholds]


# the rules that make a finished run's analyses: all a save may run (jamana, never jamsim)
ANALYSIS_RULES = ("experiment_analyses", "response", "rotate_settle", "response_threshold", "hessian", "cycle_analysis",
                  "contacts")
# and what `tables` may run besides: the tables, fits, figures and the page (never jamsim)
TABLE_RULES = ANALYSIS_RULES + ("force_network_tables", "response_tables", "response_figures", "cycle_tables",
                                "cycle_figures", "cycle_fit", "cycle_fit_table", "hessian_tables", "hessian_modes",
                                "paper_comparison", "force_network", "fragility", "cycles", "experiments")


def missing_runs(config, work):
    """The runs of the config that are neither summarised nor here as a run file: what
    `tables` cannot make without jamsim (["KIND/KEY", ...])."""
    plan = Plan(config, work)
    done = plan.status()[0]
    return [f"{u.kind}/{u.key}" for u in plan.runs if (u.kind, u.key) not in done and not os.path.exists(u.h5)]


def _make_only(snakefile, target, rules, extra):
    """Snakemake's target with only these rules allowed (never jamsim's): why it failed, or None."""
    from .mapping import _first_error

    made = subprocess.run(["/usr/bin/snakemake", "-s", snakefile, target, "--allowed-rules", *rules] + extra,
                          text=True, capture_output=True)
    return _first_error(made) if made.returncode != 0 else None


def main(argv=None):
    """workflow/scripts/experiments_summaries.py save|restore (docs/workflow.md, Resuming the
    experiments on another machine)."""
    from . import mapping  # the effective config, as map.py reads it

    ap = argparse.ArgumentParser(prog="workflow/scripts/experiments_summaries.py", description=(
        "save: make the analyses of the finished runs that lack theirs (jamana only), then write the compact set "
        "of every finished run of the experiments config into DIR; restore: copy such a set into the work "
        "directory, so that Snakemake makes none of those runs again; tables: restore, then make the tables, "
        "figures and the comparison page (target experiments) without running jamsim, refused while a run "
        "of the config is in neither the set nor the work directory. Every other argument (--configfile, "
        "--config, --cores, --profile ...) goes to Snakemake."))
    ap.add_argument("command", choices=("save", "restore", "tables"))
    ap.add_argument("--dir", default=None, help="the saved set (default: RESULTS/summaries, beside RESULTS/work)")
    ap.add_argument("--snakefile", default=os.path.join(os.path.dirname(__file__), "..", "..", "Snakefile"))
    args, extra = ap.parse_known_args(argv)
    args.snakefile = os.path.abspath(args.snakefile)
    me = f"experiments_summaries: {args.command}"

    if args.command in ("restore", "tables") and args.dir:
        # a set that is missing or not as saved is refused before Snakemake loads the config
        try:
            summaries.read_manifest(args.dir, WRITTEN_BY)
        except summaries.RestoreError as e:
            print(f"{me}: {e}", file=sys.stderr)
            return 2
    config, p = mapping._load_config(args, extra, "experiments")
    if config is None:
        print(f"{me}: {mapping._first_error(p)}", file=sys.stderr)
        return 2
    if not config.get("experiments"):
        print(f"{me}: config {config['name']!r} has no experiments: section; expected an experiments config "
              "(config/experiments*.yaml)", file=sys.stderr)
        return 2
    work = os.path.join(config["results"], "work")
    where = args.dir or os.path.join(config["results"], "summaries")
    if args.command == "save":
        failed = _make_only(args.snakefile, "experiment_analyses", ANALYSIS_RULES, extra)
        if failed:
            print(f"{me}: making the finished runs' analyses failed: {failed}", file=sys.stderr)
            return 1
        try:
            m = save(config, work, where)
        except summaries.SaveError as e:
            print(f"{me}: {e}", file=sys.stderr)
            return 2
        runs = ", ".join(f"{n} {LABELS[k]}" for k, n in sorted(m["runs"].items()))
        print(f"{me}: saved {runs} runs, {m['thresholds']} threshold states and {m['packings']} packings to {where}: "
              f"{m['files']} files, {m['bytes']} bytes ({m['bytes_per_run']} bytes of JSON per run; their run files "
              f"were {m['run_file_bytes']} bytes)"
              + (f"; {len(m['unfinished_runs'])} runs not finished, made on resume" if m["unfinished_runs"] else ""),
              file=sys.stderr)
        return 0
    try:
        n, other_scene = restore(config, work, where)
    except summaries.RestoreError as e:
        print(f"{me}: {e}", file=sys.stderr)
        return 2
    if other_scene:
        print(f"{me}: {len(other_scene)} runs of the set were made from another scene than this config makes "
              f"(first {other_scene[0]}); they are made again", file=sys.stderr)
    failed = mapping.forget_inputs(args, extra, restored_outputs(config, work))
    if failed:
        print(f"{me}: {failed}", file=sys.stderr)
        return 1
    if args.command == "restore":
        print(f"{me}: restored {n} files from {where} into {work}; run the experiments' targets as before",
              file=sys.stderr)
        return 0
    missing = missing_runs(config, work)
    if missing:
        print(f"{me}: {len(missing)} of the config's runs are in neither {where} nor {work} (first {missing[0]}): "
              "the campaign is not finished; run its stages first (the config's header)", file=sys.stderr)
        return 2
    failed = _make_only(args.snakefile, "experiments", TABLE_RULES, extra)
    if failed:
        print(f"{me}: making the tables failed: {failed}", file=sys.stderr)
        return 1
    print(f"{me}: restored {n} files from {where}; the tables, figures and page made from them "
          f"({config['results']}, no jamsim run)", file=sys.stderr)
    return 0
