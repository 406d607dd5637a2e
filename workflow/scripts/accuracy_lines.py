#!/usr/bin/env python3
"""The line-level accuracy study (docs/accuracy.md): every setting of the study config is a
mapping; this driver writes their configs, runs them (resumable: rerun the same command),
keeps the per-run ledger and the reference's t_max replays, and makes the tables.

    /usr/bin/python3 workflow/scripts/accuracy_lines.py run [SETTING ...] [--cores N]
    /usr/bin/python3 workflow/scripts/accuracy_lines.py summarise     (ledger + replays of finished runs)
    /usr/bin/python3 workflow/scripts/accuracy_lines.py tables        (results/accuracy/lines.{csv,md,png})
    /usr/bin/python3 workflow/scripts/accuracy_lines.py save          (the compact set to commit: <results>/summaries/)
    /usr/bin/python3 workflow/scripts/accuracy_lines.py restore       (on a fresh clone, before `run`)
    /usr/bin/python3 workflow/scripts/accuracy_lines.py calibrate [SETTING ...]
        (on a quiet machine: CPU per particle-step of each setting, for the tables' cost)

--study defaults to config/accuracy-lines.yaml. The logic is in jammap/accuracy_lines.py
(the study) and jammap/accuracy_lines_tables.py (the tables)."""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import accuracy_lines as al  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def summarise(study, jamana):
    for name in study["settings"]:
        n = al.write_ledger(study, name)
        if n:
            print(f"accuracy_lines: {name}: {n} runs added to the ledger", file=sys.stderr)
    n = al.write_replays(study, jamana)
    if n:
        print(f"accuracy_lines: {n} reference runs classified at shorter t_max", file=sys.stderr)


def map_py(paths, name, *extra):
    return subprocess.run([sys.executable, os.path.join(ROOT, "workflow", "scripts", "map.py"),
                           "--configfile", paths[name], *extra], cwd=ROOT).returncode


def save(study, paths, names):
    """Per setting: the mapping's compact set (map.py --save-summaries) and the study's own
    ledger and replays, under <results>/summaries/SETTING/."""
    for name in names:
        work = al.work_of(study, name)
        if not os.path.isdir(os.path.join(work, "map")):
            continue
        dest = os.path.join(al.summaries_dir(study), name)
        if map_py(paths, name, "--save-summaries", os.path.join(dest, "mapping")) != 0:
            return 1
        for extra in ("ledger", "replay"):
            src, dst = os.path.join(work, extra), os.path.join(dest, extra)
            if os.path.isdir(src):
                shutil.rmtree(dst, ignore_errors=True)
                shutil.copytree(src, dst)
        print(f"accuracy_lines: {name}: summaries in {dest}", file=sys.stderr)
    return 0


def restore(study, paths, names):
    for name in names:
        src = os.path.join(al.summaries_dir(study), name)
        if not os.path.isdir(src):
            continue
        if map_py(paths, name, "--restore-summaries", os.path.join(src, "mapping")) != 0:
            return 1
        work = al.work_of(study, name)
        for extra in ("ledger", "replay"):
            if os.path.isdir(os.path.join(src, extra)):
                shutil.copytree(os.path.join(src, extra), os.path.join(work, extra), dirs_exist_ok=True)
        print(f"accuracy_lines: {name}: restored from {src}", file=sys.stderr)
    return 0


def calibrate(study, args, names):
    from jammap import accuracy_lines_calibrate as calibration

    jamsim = os.path.join(os.path.dirname(os.path.dirname(args.jamana)), "engine", "jamsim")
    try:
        al.check_engine(study, jamsim)
        for what, v in (("--calibrate-t", args.calibrate_t), ("--calibrate-reps", args.calibrate_reps),
                        ("--calibrate-states", args.calibrate_states)):
            if not v > 0:
                raise al.StudyError(f"{what}: expected a number > 0, got {v:g}")
    except al.StudyError as e:
        print(f"accuracy_lines: {e}", file=sys.stderr)
        return 2
    summarise(study, args.jamana)
    load = os.getloadavg()[0]
    if load > calibration.QUIET_LOAD:
        print(f"accuracy_lines: calibrate: the 1-minute load average is {load:.2f} (> {calibration.QUIET_LOAD:g}): "
              f"the machine is not quiet; the calibration records it", file=sys.stderr)
    calibration.calibrate(study, jamsim, names, args.calibrate_t, args.calibrate_reps, args.calibrate_states,
                          lambda m: print(f"accuracy_lines: calibrate: {m}", file=sys.stderr))
    print(f"accuracy_lines: wrote {calibration.path_of(study)}", file=sys.stderr)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="workflow/scripts/accuracy_lines.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("command", choices=("configs", "run", "summarise", "tables", "save", "restore", "calibrate"))
    ap.add_argument("settings", nargs="*", help="settings to run (default: all, in the config's order)")
    ap.add_argument("--study", default=os.path.join(ROOT, "config", "accuracy-lines.yaml"))
    ap.add_argument("--cores", type=int, default=os.cpu_count())
    ap.add_argument("--profile", default=os.path.join(ROOT, "workflow", "profiles", "local"))
    ap.add_argument("--calibrate-t", type=float, default=20.0, help="calibrate: tau of each short run")
    ap.add_argument("--calibrate-reps", type=int, default=2, help="calibrate: repetitions of each measurement")
    ap.add_argument("--calibrate-states", type=int, default=5, help="calibrate: phi states per setting (spread over its runs)")
    ap.add_argument("--jamana", default=None, help="default: the study's build_dir (or build/)/analysis/jamana")
    args = ap.parse_args(argv)
    try:
        study = al.load(args.study)
        unknown = [s for s in args.settings if s not in study["settings"]]
        if unknown:
            raise al.StudyError(f"setting {unknown[0]!r}: not in {args.study} "
                                f"(expected one of {', '.join(study['settings'])})")
    except al.StudyError as e:
        print(f"accuracy_lines: {e}", file=sys.stderr)
        return 2
    if args.jamana is None:
        build = study.get("build_dir", "build")
        args.jamana = os.path.join(build if os.path.isabs(build) else os.path.join(ROOT, build), "analysis", "jamana")
    paths = al.write_configs(study)
    if args.command == "configs":
        for name, path in paths.items():
            print(path)
        return 0
    names = args.settings or list(study["settings"])
    if args.command == "save":
        summarise(study, args.jamana)
        return save(study, paths, names)
    if args.command == "restore":
        return restore(study, paths, names)
    if args.command == "calibrate":
        return calibrate(study, args, names)
    if args.command == "run":
        try:
            al.check_engine(study, os.path.join(os.path.dirname(os.path.dirname(args.jamana)), "engine", "jamsim"))
        except al.StudyError as e:
            print(f"accuracy_lines: {e}", file=sys.stderr)
            return 2
        for name in names:
            print(f"accuracy_lines: setting {name}", file=sys.stderr)
            rc = map_py(paths, name, "--profile", args.profile, "--cores", str(args.cores))
            summarise(study, args.jamana)
            if rc != 0:
                print(f"accuracy_lines: setting {name}: the mapping failed; rerun the same command to resume",
                      file=sys.stderr)
                return 1
        return 0
    if args.command == "summarise":
        summarise(study, args.jamana)
        return 0
    from jammap import accuracy_lines_tables as tables
    summarise(study, args.jamana)
    return tables.write(study, args.study, args.jamana, ROOT)


if __name__ == "__main__":
    sys.exit(main())
