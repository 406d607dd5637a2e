"""Rule rotate_settle: the settle of one rotate run (jammap.settle) as a small JSON."""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from jammap.cost import atomic_json  # noqa: E402
from jammap.rule import start  # noqa: E402
from jammap.settle import settle_summary  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)
atomic_json(sm.output[0], settle_summary(sm.input[0], float(sm.params.t_settle), float(sm.params.smooth)))
