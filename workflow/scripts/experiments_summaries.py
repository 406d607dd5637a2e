#!/usr/bin/env python3
"""The paper's experiments carried to another machine through git (docs/workflow.md, "Resuming
the experiments on another machine"):

    # where the runs ran (not while Snakemake runs there)
    /usr/bin/python3 workflow/scripts/experiments_summaries.py save --configfile config/experiments-paper.yaml --cores 2
    git add results/experiments-paper/summaries && git commit -m "experiments-paper: the summaries after stage K"
    # on a fresh clone, built
    /usr/bin/python3 workflow/scripts/experiments_summaries.py restore --configfile config/experiments-paper.yaml
    # once every run is in the set: its tables, figures and page, with no jamsim run
    /usr/bin/python3 workflow/scripts/experiments_summaries.py tables --configfile config/experiments-paper.yaml --cores 2

Every argument other than save|restore|tables, --dir and --snakefile goes to each Snakemake
invocation. The logic is in jammap/experiment_summaries.py."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jammap import experiment_summaries  # noqa: E402

if __name__ == "__main__":
    sys.exit(experiment_summaries.main(sys.argv[1:]))
