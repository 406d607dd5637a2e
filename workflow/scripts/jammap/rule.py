"""The start of every rule script (Snakemake's `script:` runs the file and injects the
`snakemake` object)."""
import sys


def start(snakemake):
    """The rule's snakemake object, with stderr (warnings, tracebacks) in the rule's log."""
    sys.stderr = open(snakemake.log[0], "w")
    return snakemake
