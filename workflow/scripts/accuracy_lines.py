#!/usr/bin/env python3
"""The line-level accuracy study (docs/accuracy.md): every setting of the study config is a
mapping; this driver writes their configs, runs them (resumable: rerun the same command),
keeps the per-run ledger and the reference's t_max replays, and makes the tables.

    /usr/bin/python3 workflow/scripts/accuracy_lines.py run [SETTING ...] [--cores N]
    /usr/bin/python3 workflow/scripts/accuracy_lines.py summarise     (ledger + replays of finished runs)
    /usr/bin/python3 workflow/scripts/accuracy_lines.py tables        (results/accuracy/lines.{csv,md,png})

--study defaults to config/accuracy-lines.yaml. The logic is in jammap/accuracy_lines.py
(the study) and jammap/accuracy_lines_tables.py (the tables)."""
import argparse
import os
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


def main(argv=None):
    ap = argparse.ArgumentParser(prog="workflow/scripts/accuracy_lines.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("command", choices=("configs", "run", "summarise", "tables"))
    ap.add_argument("settings", nargs="*", help="settings to run (default: all, in the config's order)")
    ap.add_argument("--study", default=os.path.join(ROOT, "config", "accuracy-lines.yaml"))
    ap.add_argument("--cores", type=int, default=os.cpu_count())
    ap.add_argument("--profile", default=os.path.join(ROOT, "workflow", "profiles", "local"))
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
    if args.command == "run":
        for name in args.settings or list(study["settings"]):
            print(f"accuracy_lines: setting {name}", file=sys.stderr)
            p = subprocess.run([sys.executable, os.path.join(ROOT, "workflow", "scripts", "map.py"),
                                "--configfile", paths[name], "--profile", args.profile, "--cores", str(args.cores)],
                               cwd=ROOT)
            summarise(study, args.jamana)
            if p.returncode != 0:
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
