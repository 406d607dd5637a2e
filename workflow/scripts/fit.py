"""Run `jamana fit`; "the law does not fit" (exit 1, or too few points to try) is recorded
as {"ok": false, "failure": ...} so that the phase-line table can say so."""
import json
import os
import subprocess
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.tables import atomic_write  # noqa: E402

sm = snakemake  # noqa: F821
log = open(sm.log[0], "w")
table = pd.read_csv(sm.input[0])
if table.phi.nunique() <= 3:
    atomic_write(sm.output[0], json.dumps({"ok": False, "law": sm.wildcards.law, "failure":
                 f"only {table.phi.nunique()} phi values with data (jamana fit needs more than 3)"}) + "\n")
    print("too few points; not fitted", file=log)
    sys.exit(0)
cmd = [sm.params.jamana, "fit", sm.input[0], "--law", sm.wildcards.law,
       "--bootstrap", str(sm.params.bootstrap), "--seed", str(sm.params.seed), "-o", sm.output[0]]
print(" ".join(cmd), file=log, flush=True)
rc = subprocess.run(cmd, stdout=log, stderr=log).returncode
if rc not in (0, 1) or not os.path.exists(sm.output[0]):
    sys.exit(f"jamana fit failed with exit code {rc} (see {sm.log[0]})")
