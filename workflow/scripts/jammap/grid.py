"""The grid axes and the grid of a config.

AXES is the one list of the grid's axes: adding an axis is a row here and its key in
workflow/schemas/config.schema.yaml (docs/workflow.md, "How to add a grid axis"). Paths,
wildcard constraints, the canonical-spelling check, the scenes, the packing path and the
runs table all follow from it."""
import dataclasses
import random

import pandas as pd

from .paths import INT, NUM, canon


@dataclasses.dataclass(frozen=True)
class Axis:
    name: str        # config key grid.NAME, wildcard and path level NAME~value
    scene_key: str   # where the value goes in the scene: "system.phi"
    kind: type       # float or int (the scene receives kind(path string))
    packing: bool    # the packing depends on it: a level of the packing path too


# In path order. The seed is the last level; seeds come from grid.seeds (a list or
# {first, count}), the other axes from a list of numbers.
AXES = (
    Axis("phi", "system.phi", float, packing=True),
    Axis("sigma", "protocol.sigma", float, packing=False),
    Axis("mu", "contact.mu", float, packing=False),
    Axis("seed", "system.seed", int, packing=True),
)
# The order of the grid's rows (and so of every list of run files): the tables' order.
ROW_ORDER = ("mu", "sigma", "phi", "seed")
NAMES = [a.name for a in AXES]
PACKING_NAMES = [a.name for a in AXES if a.packing]
# one phase line per value of these (jamana phase and fit work along phi over seeds)
LINE_NAMES = [n for n in NAMES if n not in ("phi", "seed")]


def seeds(spec):
    """A list of seeds, or {first, count} (first defaults to 1)."""
    if isinstance(spec, list):
        return spec
    first = spec.get("first", 1)
    return list(range(first, first + spec["count"]))


def axis_values(grid):
    """{axis name: its values as canonical strings} of a config's `grid`."""
    return {a.name: [canon(v) for v in (seeds(grid["seeds"]) if a.name == "seed" else grid[a.name])]
            for a in AXES}


def grid_table(grid):
    """The full product of the axes as canonical strings, one row per run, ROW_ORDER."""
    values = axis_values(grid)
    rows = [{}]
    for name in ROW_ORDER:
        rows = [dict(r, **{name: v}) for r in rows for v in values[name]]
    return pd.DataFrame(rows, columns=NAMES, dtype=str)


def wildcard_constraints():
    return {a.name: INT if a.kind is int else NUM for a in AXES}


def typed(point):
    """The axis values of a path as numbers: {"phi": 0.6, "seed": 1, ...}."""
    return {a.name: a.kind(point[a.name]) for a in AXES}


def seed_chunks(seed_list, k):
    """batch.seeds = K: chunks of K seeds in config order, named by their seeds (1_2_3_4),
    so adding seeds in whole chunks leaves existing batches alone."""
    return ["_".join(canon(s) for s in seed_list[i:i + k]) for i in range(0, len(seed_list), k)]


def sample(patterns, k, seed):
    """The repro target's runs: k of the grid's run patterns drawn with `seed`, sorted."""
    rows = list(patterns)
    return sorted(random.Random(seed).sample(rows, min(k, len(rows))))
