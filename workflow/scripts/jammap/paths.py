"""Canonical numbers, the file layout under WORK, and parameters read back from paths.

A grid point has exactly one file name: every number in a path is written in its
canonical form (canon), and a path whose number is not canonical is refused."""
import re

from snakemake.exceptions import WorkflowError

# a path level name~value; the value ends at "/", at ".<letter>" (.h5, .json,
# .classify.json) or at the end, so "phi~0.6.h5" is 0.6 and "seed~1.classify.json" is 1
LEVEL_RE = re.compile(r"([a-z_]+)~([^/]+?)(?=/|\.[a-z]|$)")
NUM = r"[0-9]+(\.[0-9]+)?(e-?[0-9]+)?"
INT = r"[0-9]+"


def canon(x):
    """The one spelling of a number in paths: shortest round-trip form, no trailing zeros
    (0.60 -> 0.6, 1.0 -> 1, 1e-05 -> 1e-05)."""
    if isinstance(x, bool):
        raise ValueError(x)
    if isinstance(x, int):
        return str(x)
    s = repr(float(x))
    if s.endswith(".0"):
        s = s[:-2]
    return s


def check_canonical(wildcards, names, integers=("seed",)):
    """Refuse a path whose numbers are not in canonical form (phi~0.60 would be a second
    name for phi~0.6 and silently duplicate a run)."""
    for k in names:
        v = wildcards[k]
        if canon(int(v) if k in integers else float(v)) != v:
            raise WorkflowError(f"{k}~{v}: not the canonical spelling {canon(float(v))}")


def levels(names):
    """The path levels of some wildcards: ("phi", "seed") -> "phi~{phi}/seed~{seed}"."""
    return "/".join(f"{n}~{{{n}}}" for n in names)


def params_of(path):
    """{'phi': '0.6', 'sigma': '0.5', ...}: every name~value level of a path, in path order."""
    found = dict(LEVEL_RE.findall(path))
    if not found:
        raise ValueError(f"{path}: no name~value level in the path")
    return found


class Layout:
    """Where the sweep's files live (docs/workflow.md, "Stages and files"). Patterns keep
    {fid} and the grid wildcards; .format() them, or hand them to a rule as they are."""

    def __init__(self, out, run_names, packing_names):
        self.out = out
        self.work = f"{out}/work"
        self.run_levels = levels(run_names)          # phi~{phi}/sigma~{sigma}/mu~{mu}/seed~{seed}
        self.packing_levels = levels(packing_names)  # phi~{phi}/seed~{seed}
        self.packing = f"{self.work}/packings/{{fid}}/{self.packing_levels}.h5"
        self.run = self.per_run("runs", "h5")
        # K seeds of one point in one `jamsim batch` process: the chunk's seeds name it
        self.batch_levels = levels([n for n in run_names if n != "seed"] + ["seeds"])

    def per_run(self, kind, ext):
        """One file per run of a stage: WORK/KIND/{fid}/phi~…/seed~….EXT."""
        return f"{self.work}/{kind}/{{fid}}/{self.run_levels}.{ext}"

    def run_files(self, kind, ext, fid, patterns):
        """The files of a stage for these runs (Paramspace instance patterns)."""
        return [f"{self.work}/{kind}/{fid}/{p}.{ext}" for p in patterns]
