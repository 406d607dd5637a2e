"""Mutations of HDF5 run files for the fuzz test (fuzz_inputs.py), and the jamana commands fed with them.

Byte-level: flipped bits (anywhere, or in the first 2 KiB where the superblock and root
group live), truncation, zeroed blocks. Structural, through h5py: a dataset or attribute
deleted, a group deleted, a dataset replaced by one of another shape, type or with
non-finite or extreme values, the stored scene's JSON mutated (mutate_scene), an attribute
of the wrong type.
"""
import os
import tempfile

import h5py
import numpy as np

import mutate_scene

# (command, base run file, extra arguments): each command on the run file it reads.
COMMANDS = [
    ("classify", "slab", []), ("classify", "collision", ["--human"]), ("contacts", "slab", []),
    ("contacts", "slab", ["--snapshot", "1"]), ("early-stop", "slab", []), ("hessian", "slab", ["--modes", "3"]),
    ("repro", "slab", []), ("repro", "collision", []), ("cycle", "cycle", []), ("response", "rotate", []),
    ("collision", "collision", []), ("phase", "slab", []),
]

# Tables for `jamana fit` (fuzz_inputs.table_cases mutates their bytes).
FIT_TABLES = [
    ("residual_strain", "phi,value,error\n0.56,0.3,0.01\n0.58,0.2,0.01\n0.6,0.1,0.01\n0.62,0.03,0.01\n0.64,0,0.01\n"),
    ("jam_time", "phi,value,error,seed\n0.6,50,5,1\n0.6,60,5,2\n0.62,20,2,1\n0.62,25,2,2\n0.64,10,1,1\n"
                 "0.64,12,1,2\n0.66,5,1,1\n0.66,6,1,2\n"),
    ("jam_time_censored", "phi,t_jam,observed_until\n0.58,,100\n0.6,80,100\n0.6,,100\n0.62,30,100\n0.62,40,100\n"
                          "0.64,10,100\n0.64,12,100\n0.66,5,100\n"),
]

STRANGE_ARRAYS = [
    lambda d: np.array([]), lambda d: np.float64(1.0), lambda d: np.full(d.shape, np.nan),
    lambda d: np.full(d.shape, np.inf), lambda d: np.full(d.shape, -1e308), lambda d: np.zeros((1,) * (d.ndim + 1)),
    lambda d: np.zeros(d.shape[:1]), lambda d: np.array(["text"], dtype="S4"), lambda d: np.arange(7, dtype=np.int8),
    lambda d: np.zeros(tuple(max(1, s // 2) for s in d.shape)), lambda d: np.full(d.shape, 2 ** 62, dtype=np.int64),
    lambda d: np.full(d.shape, -(2 ** 62), dtype=np.int64), lambda d: np.zeros((0,) + d.shape[1:]),
]


def _structural(path, rng):
    """One h5py mutation of the file at `path`, in place; returns what it did."""
    with h5py.File(path, "r+") as f:
        datasets, groups, attributes = [], [], []

        def visit(name, obj):
            (datasets if isinstance(obj, h5py.Dataset) else groups).append(name)
            attributes.extend((name, a) for a in obj.attrs)

        f.visititems(visit)
        attributes.extend(("/", a) for a in f.attrs)
        op = rng.choice(["delete_dataset", "delete_dataset", "delete_group", "delete_attribute", "replace",
                         "replace", "replace", "scene", "scene", "attribute_type"])
        if op == "delete_dataset" and datasets:
            name = rng.choice(datasets)
            del f[name]
            return f"deleted dataset /{name}"
        if op == "delete_group" and groups:
            name = rng.choice(groups)
            del f[name]
            return f"deleted group /{name}"
        if op == "delete_attribute" and attributes:
            owner, attr = rng.choice(attributes)
            del f[owner].attrs[attr]
            return f"deleted attribute {attr} of /{owner.strip('/')}"
        if op == "scene":
            return _mutate_stored_scene(f, rng)
        if op == "attribute_type" and attributes:
            owner, attr = rng.choice(attributes)
            value = rng.choice([np.float64(np.nan), np.int64(-1), np.array([1, 2, 3]), b"", b"\xff\xfe", "x" * 1000])
            f[owner].attrs[attr] = value
            return f"attribute {attr} of /{owner.strip('/')} = {value!r:.60}"
        if datasets:
            name = rng.choice(datasets)
            old = f[name]
            make = STRANGE_ARRAYS[rng.randrange(len(STRANGE_ARRAYS))]
            value = make(old)
            del f[name]
            f[name] = value
            return f"dataset /{name} {old.shape} replaced by {value.dtype} {value.shape}"
    return "nothing"


def _mutate_stored_scene(f, rng):
    """The scene the run file stores (parameters/scene_json and the `scene` attribute)."""
    if "parameters/scene_json" in f:
        text = f["parameters/scene_json"][()].decode("utf-8", "replace")
        try:
            data, how = mutate_scene.mutate(text, rng)
        except (ValueError, RecursionError):  # already mutated past JSON (a second mutation)
            data, how = mutate_scene.mutate_bytes(text.encode(), rng)
        del f["parameters/scene_json"]
        f["parameters/scene_json"] = np.bytes_(data)
        if "scene" in f["parameters"].attrs and rng.random() < 0.5:
            f["parameters"].attrs["scene"] = np.bytes_(data)
            how += " (and the scene attribute)"
        return f"stored scene: {how}"
    return "nothing (no stored scene)"


def _bytes(data, rng):
    data = bytearray(data)
    op = rng.choice(["flip", "flip_head", "truncate", "zero"])
    if op == "truncate":
        n = rng.randrange(len(data))
        return bytes(data[:n]), f"truncated to {n} of {len(data)} bytes"
    if op == "zero":
        i = rng.randrange(len(data))
        n = rng.choice([8, 64, 512, 4096])
        data[i:i + n] = bytes(min(n, len(data) - i))
        return bytes(data), f"{n} bytes zeroed at {i}"
    span = min(len(data), 2048) if op == "flip_head" else len(data)
    flips = []
    for _ in range(rng.randint(1, 16)):
        i = rng.randrange(span)
        data[i] ^= 1 << rng.randrange(8)
        flips.append(i)
    return bytes(data), f"bits flipped at {sorted(flips)}"


def mutate(original, rng):
    """A mutated copy of a run file's bytes, and what was done to it."""
    if rng.random() < 0.4:
        return _bytes(original, rng)
    fd, path = tempfile.mkstemp(suffix=".h5")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(original)
        done = [_structural(path, rng)]
        if rng.random() < 0.3:
            done.append(_structural(path, rng))
        with open(path, "rb") as f:
            data = f.read()
    finally:
        os.unlink(path)
    if rng.random() < 0.15:
        data, how = _bytes(data, rng)
        done.append(how)
    return data, "; ".join(done)
