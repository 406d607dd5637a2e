#!/usr/bin/env python3
"""The mapping driver (docs/workflow.md, "Mapping"): rounds of `jamana propose` and Snakemake.

    /usr/bin/python3 workflow/scripts/map.py --configfile config/default.yaml --profile workflow/profiles/local
    /usr/bin/python3 workflow/scripts/map.py --configfile config/paper-map.yaml --profile workflow/profiles/slurm

Every argument other than --stop-after goes to each Snakemake invocation. The logic is in
jammap/mapping.py."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import mapping  # noqa: E402

if __name__ == "__main__":
    sys.exit(mapping.main(sys.argv[1:]))
