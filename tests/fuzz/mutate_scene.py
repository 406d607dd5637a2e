"""Mutations of JSON scene texts for the fuzz test (fuzz_inputs.py), and the scenes it starts from.

A mutation works on the parsed tree (delete a key, duplicate one, a wrong type, an extreme
number, deep nesting, an unknown key, an array of another length, a value moved elsewhere)
and then, sometimes, on the bytes (truncation, flipped bits, inserted or deleted bytes).
Values JSON cannot hold as Python objects (duplicate keys, 1e400, NaN, 2^64, -0, a
100 000-deep array) go in as placeholders replaced in the text after json.dumps.
"""
import copy
import json

# Runs of these scenes leave the base run files for jamana (fuzz_inputs.make_run_files):
# small, short, and each with what its jamana command reads.
_SLAB = {"system": {"box": [4, 4, 4], "phi": 0.6, "seed": 3}, "contact": {"mu": 0.5, "k_n": 2e4},
         "prepare": {"t_grow": 1, "t_relax_max": 1}, "integration": {"dt": 5e-4}}
RUN_FILE_SCENES = {
    "collision": {"system": {"box": [10, 10, 10], "particles": [
        {"position": [4.49963, 5, 5], "velocity": [0.5, 0, 0]}, {"position": [5.51, 5, 5], "velocity": [-0.5, 0, 0]}]},
        "contact": {"mu": 0}, "plates": {"enabled": False}, "protocol": {"type": "none"},
        "integration": {"dt": 1e-4}, "stop": {"t_max": 0.02}, "output": {"series_interval": 1e-4}},
    "slab": {**_SLAB, "protocol": {"type": "constant", "sigma": 0.5}, "stop": {"t_max": 1},
             "output": {"series_interval": 0.01, "snapshot_interval": 0.5}},
    "cycle": {**_SLAB, "protocol": {"type": "cycle", "sigma_max": 0.2, "rate": 0.4}, "stop": {"t_max": 1},
              "output": {"series_interval": 0.01}},
    "rotate": {**_SLAB, "protocol": {"type": "rotate", "sigma": 0.2, "delta_sigma": 0.02, "t_settle": 0.2,
                                     "t_ramp": 0.1, "t_hold": 0.35, "period": 0.5, "turns": 1},
               "stop": {"t_max": 1}, "output": {"series_interval": 0.01}},
}

# More starting points for `jamsim check`: every protocol type, presets, early stop, checkpoints.
PROTOCOL_SCENES = {
    "ramp": {"fidelity": "draft", "protocol": {"type": "ramp", "sigma": 0.5, "rate": 0.1},
             "stop": {"t_max": 100, "early": True, "rule": "velocity", "jam_velocity": 1e-5, "jam_duration": 5}},
    "cycle": {"fidelity": "standard", "protocol": {"type": "cycle", "sigma_max": 0.3, "rate": 0.01},
              "output": {"checkpoint_interval": 10, "snapshot_interval": 5}},
    "rotate": {"fidelity": "paper", "contact": {"cap": "elastic", "rotation": "project_rescale"},
               "protocol": {"type": "rotate", "sigma": 0.1, "delta_sigma": 0.01, "t_settle": 10, "t_ramp": 5,
                            "t_hold": 20, "period": 50, "turns": 2},
               "plates": {"spacing": 0.9, "roughness": 0.3, "top_mass": 10},
               "prepare": {"phi_initial": 0.2, "t_grow": 5, "drag": 2, "ke_tol": 1e-10, "t_relax_max": 20}},
    "none": {"plates": None, "protocol": {"type": "none"}, "system": {"box": [5, 5, 5], "phi": 0.3, "seed": 0},
             "integration": {"dt_over_tc": 0.02, "skin": 0.3}},
    # Grain sizes: a bidisperse packing, and explicit diameters (one on a fixed grain).
    "bidisperse": {"fidelity": "draft", "system": {"size_distribution": "bidisperse", "small_fraction": 0.3,
                                                   "size_ratio": 1.4}},
    "sized_particles": {"system": {"box": [6, 6, 6], "particles": [
        {"position": [2.5, 3, 3], "velocity": [0.5, 0, 0], "diameter": 1.4},
        {"position": [3.8, 3, 3], "diameter": 0.8, "fixed": True}]},
        "plates": {"enabled": False}, "protocol": {"type": "none"}, "integration": {"dt": 5e-5}},
}

# The tiny scene `jamsim run` is fuzzed on: 200 steps of two grains.
TINY_RUN_SCENE = {"system": {"box": [6, 6, 6], "particles": [
    {"position": [2.5, 3, 3], "velocity": [0.5, 0, 0], "angular_velocity": [0, 0, 1]},
    {"position": [3.51, 3, 3], "velocity": [-0.5, 0.1, 0]}]},
    "contact": {"mu": 0.5, "k_n": 2e4}, "plates": {"enabled": False}, "protocol": {"type": "none"},
    "integration": {"dt": 1e-4}, "stop": {"t_max": 0.02},
    "output": {"series_interval": 1e-3, "snapshot_interval": 0.01, "checkpoint_interval": 0.01}}

# What sets a run's cost: `jamsim run` cases leave these alone (a path equal to one, or
# below one of the prefixes), so a case that runs long is a hang, not a long run asked for.
# system.particles itself: without particles the run would prepare a packing first.
COST_KEYS = {"prefix": ("stop", "integration", "fidelity"), "exact": ("system.particles", "system")}

WRONG_TYPES = [None, True, False, "x", "", [], {}, [1, 2], {"a": 1}, "0.5", [[]], "\u00e9\u0000"]
RAW_NUMBERS = ["1e308", "-1e308", "1.7976931348623157e308", "5e-324", "-5e-324", "-0", "-0.0", "0", "1e-308",
               "9223372036854775807", "9223372036854775808", "18446744073709551615", "18446744073709551616",
               "-9223372036854775809", "-1", "1e400", "-1e400", "1e-400", "123456789012345678901234567890",
               "0.1e99999", "NaN", "Infinity", "-Infinity", "nan", "inf", "\"NaN\"", "\"inf\"", "\"-0\"",
               "\"1e308\"", "1", "2", "3", "0.5", "1e16", "1e30", "4294967296", "-2147483649", "1E+2", "01", ".5"]
NEST_DEPTHS = [2, 64, 1000, 20000, 100000]


def _wrong(rng, extra=()):
    """A value of another type: a fresh copy, so later mutations never edit the shared list."""
    return copy.deepcopy(rng.choice(WRONG_TYPES + list(extra)))


def _paths(node, path=()):
    """Every (path, node) of the tree; a path is a tuple of keys and indices."""
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, path + (i,))


def dotted(path):
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (("." if out else "") + str(p))
    return out


def _protected(path, protect):
    if not protect:
        return False
    name = dotted(path)
    if name in protect["exact"]:
        return True
    return any(name == p or name.startswith(p + ".") or name.startswith(p + "[") for p in protect["prefix"])


def _get(tree, path):
    for p in path:
        tree = tree[p]
    return tree


def _set(tree, path, value):
    if not path:
        return value
    _get(tree, path[:-1])[path[-1]] = value
    return tree


class _Raw:
    """Placeholders for text json.dumps cannot produce."""

    def __init__(self):
        self.texts = {}

    def token(self, text):
        key = f"@@RAW{len(self.texts)}@@"
        self.texts[key] = text
        return key

    def render(self, tree):
        out = json.dumps(tree, indent=1, ensure_ascii=False)
        for key, text in self.texts.items():
            out = out.replace(json.dumps(key), text)
        return out


def _tree_mutation(tree, rng, raw, protect):
    """One mutation of the tree; returns (tree, what it did)."""
    paths = [(p, n) for p, n in _paths(tree) if not _protected(p, protect)]
    if not paths:
        return tree, "nothing to mutate"
    path, node = paths[rng.randrange(len(paths))]
    name = dotted(path) or "(top)"
    objects = [(p, n) for p, n in paths if isinstance(n, dict) and n]
    op = rng.choice(["delete", "duplicate", "wrong_type", "extreme", "extreme", "extreme", "nest", "unknown",
                     "resize", "move"])
    if op == "delete" and path:
        parent = _get(tree, path[:-1])
        del parent[path[-1]]
        return tree, f"deleted {name}"
    if op == "duplicate" and objects:
        opath, obj = objects[rng.randrange(len(objects))]
        key = rng.choice(sorted(obj))
        if _protected(opath + (key,), protect):
            return tree, "nothing (protected key)"
        value = copy.deepcopy(obj[key]) if rng.random() < 0.5 else _wrong(rng, [1e308, -1.0])
        token = f"@@DUP{len(raw.texts)}@@"  # a second member named `key`, after the first
        raw.texts[token] = json.dumps(key)
        obj[token] = value
        return tree, f"duplicated key {dotted(opath + (key,))} (value {json.dumps(value)})"
    if op == "wrong_type":
        value = _wrong(rng)
        return _set(tree, path, value), f"{name} = {json.dumps(value)}"
    if op == "extreme":
        text = rng.choice(RAW_NUMBERS)
        return _set(tree, path, raw.token(text)), f"{name} = {text}"
    if op == "nest":
        depth = rng.choice(NEST_DEPTHS)
        inner = json.dumps(node) if rng.random() < 0.5 else "1"
        opener, closer = ("[", "]") if rng.random() < 0.7 else ('{"a":', "}")
        return _set(tree, path, raw.token(opener * depth + inner + closer * depth)), f"{name} nested {depth} deep"
    if op == "unknown" and objects:
        opath, obj = objects[rng.randrange(len(objects))]
        obj[rng.choice(["k_nn", "", "phi ", "\u00fc", "__proto__", "type"])] = _wrong(rng, [1])
        return tree, f"unknown key in {dotted(opath) or '(top)'}"
    if op == "resize" and isinstance(node, list):
        how = rng.choice(["empty", "drop", "append", "many"])
        if how == "empty":
            node.clear()
        elif how == "drop" and node:
            node.pop()
        elif how == "append":
            node.append(copy.deepcopy(node[-1]) if node else 1)
        else:
            node.extend(copy.deepcopy(node[0] if node else 0.5) for _ in range(rng.choice([5, 100, 10000])))
        return tree, f"{name} resized ({how})"
    if op == "move" and len(paths) > 1:
        _, other = paths[rng.randrange(len(paths))]
        return _set(tree, path, json.loads(json.dumps(other))), f"{name} replaced by another node's value"
    value = _wrong(rng)
    return _set(tree, path, value), f"{name} = {json.dumps(value)}"


def mutate_bytes(data, rng):
    """One byte-level mutation; returns (bytes, what it did)."""
    data = bytearray(data)
    op = rng.choice(["truncate", "truncate", "flip", "insert", "delete", "repeat", "random", "empty", "nul"])
    if op == "truncate" and data:
        n = rng.randrange(len(data))
        return bytes(data[:n]), f"truncated to {n} bytes"
    if op == "flip" and data:
        flips = []
        for _ in range(rng.randint(1, 8)):
            i = rng.randrange(len(data))
            bit = 1 << rng.randrange(8)
            data[i] ^= bit
            flips.append(i)
        return bytes(data), f"bits flipped at {flips}"
    if op == "insert":
        i = rng.randrange(len(data) + 1)
        junk = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
        return bytes(data[:i] + junk + data[i:]), f"{len(junk)} random bytes inserted at {i}"
    if op == "delete" and data:
        i = rng.randrange(len(data))
        n = rng.randint(1, 32)
        return bytes(data[:i] + data[i + n:]), f"{n} bytes deleted at {i}"
    if op == "repeat" and data:
        i = rng.randrange(len(data))
        n = rng.randint(1, 64)
        return bytes(data[:i + n] + data[i:]), f"{n} bytes at {i} repeated"
    if op == "random":
        n = rng.choice([1, 10, 100, 4096])
        return bytes(rng.randrange(256) for _ in range(n)), f"{n} random bytes"
    if op == "nul" and data:
        i = rng.randrange(len(data))
        return bytes(data[:i] + b"\0" + data[i:]), f"a NUL byte at {i}"
    return b"", "empty file"


def mutate(text, rng, protect=None):
    """1-3 tree mutations of a JSON text, then sometimes a byte mutation (never under
    `protect`, whose byte-level damage could reach a protected value)."""
    tree = json.loads(text)
    raw = _Raw()
    done = []
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        tree, how = _tree_mutation(tree, rng, raw, protect)
        done.append(how)
    data = raw.render(tree).encode("utf-8", "surrogatepass")
    if protect is None and rng.random() < 0.25:
        data, how = mutate_bytes(data, rng)
        done.append(how)
    return data, "; ".join(done)
