"""Summary of the repro target. The per-run checks already failed on any difference;
this collects them into one report."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap.tables import atomic_write, load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
checks = []
for p in sm.input:
    r = load_json(p)
    packing = load_json(p.replace("/repro/runs/", "/repro/packings/").rsplit("/sigma~", 1)[0] + "/"
                        + os.path.basename(p))
    checks.append({"run": p, "run_identical": r["identical"], "packing_identical": packing["identical"]})
ok = all(c["run_identical"] and c["packing_identical"] for c in checks)
atomic_write(sm.output[0], json.dumps({"identical": ok, "checked": checks}, indent=1) + "\n")
if not ok:
    sys.exit("repro: a re-run differs from the original (see " + sm.output[0] + ")")
