"""A mapping resumed from committed compact per-run summaries (docs/workflow.md, "Resuming
a mapping on another machine").

A mapping's state lives in WORK = <results>/work. Its large files (run files, packings,
checkpoints, logs) are too big to commit; what the mapping and its tables read from them
is small. The *compact set* is, relative to WORK:

    map/**                                   the rounds and propose's inputs and answers
    classify/SET/phi~…/seed~N.json           jamana classify   (regime, t_jam, ...)
    contacts/SET/phi~…/seed~N.json           jamana contacts   (Z, rattlers, ...)
    cost/runs/SET/phi~…/seed~N.json          jamsim CPU seconds of the run
    summary/runs/SET/phi~…/seed~N.json       what the tables read from the run file: its
                                             creator version, jamsim's timing, bytes, sha256
    cost/packings/FID/phi~…/seed~N.json      jamsim CPU seconds of the packing
    summary/packings/FID/phi~…/seed~N.json   the packing's creator version, bytes, sha256

`save` writes it for every finished run of the recorded rounds into a directory (to
commit), `restore` copies such a directory into a fresh WORK. In mapping mode a run whose
run file is missing but whose four summaries exist is *summarised* (`summarised_run`): the
rules do not make it again (common.smk, SUMMARISED_RUNS), and the tables read its
summaries. A packing is summarised the same way unless a run still to be made needs it;
then it is prepared again (deterministically: the same file for the same build).
"""
import filecmp
import hashlib
import json
import os
import shutil
import tempfile

from . import cost as cost_module

# the marker and manifest of a saved set: what, how many, how big
MANIFEST = "SUMMARIES.json"
RUN_KINDS = ("classify", "contacts", "cost/runs", "summary/runs")
PACKING_KINDS = ("cost/packings", "summary/packings")


def run_rel(run):
    """SET/phi~…/sigma~…/mu~…/seed~N of a run (set, phi, sigma, mu, seed)."""
    s, phi, sigma, mu, seed = run
    return f"{s}/phi~{phi}/sigma~{sigma}/mu~{mu}/seed~{seed}"


def packing_rel(fid, phi, seed):
    return f"{fid}/phi~{phi}/seed~{seed}"


def run_file(work, run):
    return os.path.join(work, "runs", run_rel(run) + ".h5")


def packing_file(work, fid, phi, seed):
    return os.path.join(work, "packings", packing_rel(fid, phi, seed) + ".h5")


def run_summaries(work, run):
    """{kind: path} of a run's compact files."""
    return {k: os.path.join(work, k, run_rel(run) + ".json") for k in RUN_KINDS}


def packing_summaries(work, fid, phi, seed):
    return {k: os.path.join(work, k, packing_rel(fid, phi, seed) + ".json") for k in PACKING_KINDS}


def file_of(path, work):
    """The summary JSON of a run or packing file under WORK: WORK/X.h5 has it at
    WORK/summary/X.json (beside its cost at WORK/cost/X.json, jammap.cost.file_of)."""
    rel = os.path.relpath(path, work)
    if rel.startswith(".."):
        raise ValueError(f"{path}: not under the work directory {work}")
    return os.path.join(work, "summary", os.path.splitext(rel)[0] + ".json")


def measured_or_saved(path, work, read, key):
    """What read(path) measures on a run or packing file under WORK, from the file when it is
    there, else the `key` its compact summary saved; None when neither has it (a summary
    saved before that measurement was recorded)."""
    if os.path.exists(path):
        return read(path)
    summary = file_of(path, work)
    return load(summary).get(key) if os.path.exists(summary) else None


def summarised_run(work, run):
    """The run file is missing and every summary of the run is there."""
    return not os.path.exists(run_file(work, run)) and all(map(os.path.exists, run_summaries(work, run).values()))


def summarised_packing(work, fid, phi, seed):
    return (not os.path.exists(packing_file(work, fid, phi, seed))
            and all(map(os.path.exists, packing_summaries(work, fid, phi, seed).values())))


def summary_of_file(path):
    """What the tables read from a run or packing file, without the file: the jamsim that
    made it (/h5md/creator version), jamsim's timing (the sidecar, or /jammap/timing in
    older files), its size and sha256 (to check a run made again against it)."""
    from .provenance import creator_version, read_timing

    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return {"creator_version": creator_version(path), "timing": read_timing(path),
            "bytes": os.path.getsize(path), "sha256": digest.hexdigest()}


def load(path):
    with open(path) as f:
        return json.load(f)


def wall_seconds(summary):
    """jamsim's own wall clock of a summarised run (provenance.wall_seconds of its file)."""
    from .provenance import profile_timing

    return profile_timing(summary["timing"])[0]


def packings_of(runs):
    return sorted({(r[1], r[4]) for r in runs}, key=lambda p: (float(p[0]), int(p[1])))


class SaveError(Exception):
    pass


def tree_files(root):
    for d, _, files in os.walk(root):
        for name in files:
            yield os.path.join(d, name)


def save(work, fid, runs, dest, config_name):
    """Write the compact set of the finished runs (of `runs`, every run of the recorded
    rounds) into dest, replacing a previous save there. Returns the manifest."""
    if not os.path.exists(os.path.join(work, "map", "round-0.json")):
        raise SaveError(f"{work}: no recorded round (map/round-0.json); nothing to save")
    return write_set(dest, lambda out: dict(_fill(work, fid, runs, out), config_name=config_name, fidelity=fid))


def write_set(dest, fill):
    """The saving of every compact set (a mapping's, the experiments'): fill(out) writes the
    files into a new directory beside dest and returns the manifest, which is written with
    the set's digest; the directory then replaces dest (a previous save), so a failed save
    leaves the old one. Refuses a dest that holds anything but a saved set."""
    if os.path.exists(dest) and os.listdir(dest) and not os.path.exists(os.path.join(dest, MANIFEST)):
        raise SaveError(f"{dest}: exists and is not a saved summary set (no {MANIFEST}); expected a new or a "
                        "previously saved directory")
    parent = os.path.dirname(os.path.abspath(dest))
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(dir=parent, prefix=os.path.basename(dest) + ".tmp.")
    try:
        manifest = dict(fill(tmp), digest=digest(tmp))
        cost_module.atomic_json(os.path.join(tmp, MANIFEST), manifest)
        old = None
        if os.path.exists(dest):
            old = tempfile.mkdtemp(dir=parent, prefix=os.path.basename(dest) + ".old.")
            os.rename(dest, os.path.join(old, "set"))
        os.rename(tmp, dest)
        if old:
            shutil.rmtree(old)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return manifest


def digest(root):
    """sha256 over every file of a set but the manifest (names and bytes, in name order):
    restore refuses a set whose files are not the ones saved (one missing, truncated or
    added)."""
    h = hashlib.sha256()
    for f in sorted(os.path.relpath(f, root) for f in tree_files(root)):
        if f == MANIFEST:
            continue
        h.update(f.encode() + b"\0")
        with open(os.path.join(root, f), "rb") as fh:
            h.update(hashlib.sha256(fh.read()).digest())
    return h.hexdigest()


def _copy(src, dst):
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copyfile(src, dst)


def finished(h5, measured, summary):
    """A run or packing can be saved: its measured JSONs are there, and its file or (when
    summarised already) its summary."""
    return all(map(os.path.exists, measured)) and (os.path.exists(h5) or os.path.exists(summary))


def put(work, out, h5, measured, summary, extra=None):
    """Copy a finished run's or packing's compact files from work into out: the measured
    JSONs as they are; its summary from its file when the file is there (the file is the
    truth; `extra` is added to it), else (a summarised one) the summary already there."""
    for p in measured:
        _copy(p, os.path.join(out, os.path.relpath(p, work)))
    target = os.path.join(out, os.path.relpath(summary, work))
    if os.path.exists(h5):
        cost_module.atomic_json(target, dict(summary_of_file(h5), **(extra or {})))
    else:
        _copy(summary, target)


def _fill(work, fid, runs, out):
    for f in tree_files(os.path.join(work, "map")):
        if ".tmp." not in os.path.basename(f):
            _copy(f, os.path.join(out, os.path.relpath(f, work)))
    saved, unfinished = [], []
    for run in runs:
        paths = run_summaries(work, run)
        h5 = run_file(work, run)
        measured = [paths[k] for k in ("classify", "contacts", "cost/runs")]
        if not finished(h5, measured, paths["summary/runs"]):
            unfinished.append(run_rel(run))
            continue
        put(work, out, h5, measured, paths["summary/runs"])
        saved.append(run)
    packings = 0
    for phi, seed in packings_of(saved):
        paths = packing_summaries(work, fid, phi, seed)
        h5 = packing_file(work, fid, phi, seed)
        if not finished(h5, [paths["cost/packings"]], paths["summary/packings"]):
            raise SaveError(f"{paths['cost/packings']}: the packing of a finished run has no cost or no file; "
                            "expected both (run the mapping once more to remake it)")
        put(work, out, h5, [paths["cost/packings"]], paths["summary/packings"])
        packings += 1
    files = [f for f in tree_files(out)]
    size = sum(os.path.getsize(f) for f in files)
    per_run = sum(os.path.getsize(os.path.join(out, k, run_rel(r) + ".json")) for r in saved for k in RUN_KINDS)
    return {"what": "the compact set of a mapping (docs/workflow.md, Resuming a mapping on another machine)",
            "runs": len(saved), "packings": packings, "unfinished_runs": unfinished,
            "files": len(files) + 1, "bytes": size,
            "bytes_per_run": round(per_run / len(saved)) if saved else 0,
            "run_file_bytes": sum(load(os.path.join(out, "summary/runs", run_rel(r) + ".json"))["bytes"] for r in saved)}


def restore(src, work, config_name):
    """Copy a saved set into WORK. A file already there is left alone when it has the same
    bytes; a different one is refused (RestoreError, nothing copied). Returns the count."""
    def same_config(manifest):
        saved_by = manifest.get("config_name")
        if saved_by != config_name:
            return f"saved from config {saved_by!r}, expected this config's name {config_name!r}"
        return None
    return restore_set(src, work, same_config, "map.py --save-summaries")


def read_manifest(src, written_by):
    """The manifest of a saved set, after checking that the files are the ones saved (its
    digest; sets saved before the digest have none)."""
    path = os.path.join(src, MANIFEST)
    if not os.path.exists(path):
        raise RestoreError(f"{src}: not a saved summary set (no {MANIFEST}); expected the directory written by "
                           f"{written_by}")
    try:
        manifest = load(path)
    except (OSError, ValueError) as e:
        raise RestoreError(f"{path}: not a readable manifest ({e}); expected the JSON written by {written_by}")
    if not isinstance(manifest, dict):
        raise RestoreError(f"{path}: not a manifest (a JSON object); expected the JSON written by {written_by}")
    if "digest" in manifest and manifest["digest"] != digest(src):
        raise RestoreError(f"{src}: its files are not the ones saved (the digest in {MANIFEST} differs: a file "
                           "missing, changed or added); expected the set as saved (git checkout it)")
    return manifest


def restore_set(src, work, check, written_by):
    """restore() for any compact set: check(manifest) names why the set is not this
    config's, or None. Every file is checked first, then copied: a refusal copies nothing."""
    why = check(read_manifest(src, written_by))
    if why:
        raise RestoreError(f"{src}: {why}")
    to_copy = []
    for f in sorted(tree_files(src)):
        rel = os.path.relpath(f, src)
        if rel == MANIFEST:
            continue
        dst = os.path.join(work, rel)
        if os.path.exists(dst):
            if not filecmp.cmp(f, dst, shallow=False):
                raise RestoreError(f"{dst}: exists and differs from {f}; expected a fresh work directory "
                                   "or the same files (nothing was copied)")
            continue
        to_copy.append((f, dst))
    for f, dst in to_copy:
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(dst), prefix=os.path.basename(dst) + ".tmp.")
        os.close(fd)
        shutil.copyfile(f, tmp)
        os.replace(tmp, dst)
    return len(to_copy)


class RestoreError(Exception):
    pass
