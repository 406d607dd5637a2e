"""The scenes the workflow generates for jamsim (docs/scene.md): the grid's values and
t_max over the fidelity preset, with the config's explicit `scene:` values merged in
(jamsim applies them over the preset, so explicit values win)."""
import json

from .grid import AXES


def merge(base, extra):
    """base with extra deep-merged into it (extra wins)."""
    out = dict(base)
    for k, v in extra.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def scene_text(scene):
    """The one text of a scene: sorted keys, no spaces, so equal scenes are equal params
    and Snakemake re-runs exactly what a config change touched."""
    return json.dumps(scene, sort_keys=True, separators=(",", ":"))


def _with_axes(config, point, axes):
    scene = {"fidelity": config["fidelity"], "protocol": {"type": "constant"},
             "stop": {"t_max": float(config["t_max"])}}
    for a in axes:
        section, key = a.scene_key.split(".")
        scene.setdefault(section, {})[key] = a.kind(point[a.name])
    return merge(scene, config["scene"])


def run_scene(config, point):
    """The constant-stress run of one grid point ({"phi": "0.6", ...}: path strings)."""
    return _with_axes(config, point, AXES)


def prepare_scene(config, point):
    """The preparation is frictionless and undriven: only system, plates, prepare,
    integration and the normal contact matter. The axes the packing does not depend on
    (sigma, mu) are left out so that one packing serves them all."""
    scene = _with_axes(config, point, [a for a in AXES if a.packing])
    scene.pop("protocol", None)
    scene["contact"] = {k: v for k, v in scene.get("contact", {}).items() if k != "mu"}
    scene["stop"] = {}
    scene.pop("output", None)
    return scene
