"""The accuracy study (workflow/rules/accuracy.smk, docs/accuracy.md): every knob that
trades accuracy for speed varied alone from the reference (the config's fidelity
preset), at the contact, static and phase levels."""
import json
import math

from snakemake.exceptions import WorkflowError

from . import jamsim as jamsim_check
from .grid import seeds
from .paths import canon
from .scenes import merge, run_scene

PRESETS = ("draft", "standard", "paper")
# `preset` runs a whole fidelity preset (several knobs at once): the presets' own errors.
SIMULATED_KNOBS = ("dt_over_tc", "k_n", "skin", "box", "preset")  # the others are judged on the reference runs
PHASE_KNOBS = SIMULATED_KNOBS + ("t_max", "seeds")


class Study:
    """The reference values of the knobs (the reference run scene after jamsim applied
    the preset) and the scenes of every level."""

    def __init__(self, config, jamsim, first_point):
        if not jamsim_check.built(jamsim):
            raise WorkflowError(f"accuracy: {jamsim} is not built; build first (./jammap.sh setup)")
        self.config = config
        self.acc = config["accuracy"]
        self.levels = self.acc["levels"]  # level -> {knob: values}
        self.static = self.acc["static"]
        self.fid = config["fidelity"]
        try:
            ref = jamsim_check.check(jamsim, run_scene(config, first_point), effective=True)
            self.preset_scene = {name: jamsim_check.check(jamsim, {"fidelity": name}, effective=True)
                                 for name in PRESETS}
        except jamsim_check.SceneError as e:
            raise WorkflowError(f"accuracy: jamsim check: {e}")
        self.ref_scene = ref
        self.preset_box = {name: s["system"]["box"] for name, s in self.preset_scene.items()}
        self.reference = {
            "dt_over_tc": ref["integration"]["dt_over_tc"],
            "k_n": ref["contact"]["k_n"],
            "skin": ref["integration"]["skin"],
            "box": ref["system"]["box"][0],  # the phase level's l_x = l_y
            "t_max": config["t_max"],
            "seeds": len(seeds(config["grid"]["seeds"])),
            "preset": self.fid,
        }
        self.static_reference = dict(self.reference, box=self.static["box"][0])
        self.gamma_n = ref["contact"]["gamma_n"]
        self.lz = ref["system"]["box"][2]
        self._check_levels()

    def _check_levels(self):
        """Every knob list holds the reference setting (what every error is measured
        against); a phase-level preset must keep the phase level's box."""
        for level, knobs in self.levels.items():
            for knob, values in knobs.items():
                ref = (self.static_reference if level == "static" else self.reference)[knob]
                if knob == "preset":
                    if ref not in values:
                        raise WorkflowError(f"invalid config: accuracy.levels.{level}.preset: must contain the "
                                            f"reference preset {ref}")
                    if level == "phase":
                        for v in values:
                            if v != ref and self.preset_box[v][:2] != self.ref_scene["system"]["box"][:2]:
                                raise WorkflowError(
                                    f"invalid config: accuracy.levels.phase.preset: {v} has box {self.preset_box[v]}, "
                                    f"but the phase level's packings are {self.ref_scene['system']['box']} "
                                    "(use the static level)")
                    continue
                if not any(math.isclose(v, ref) for v in values):
                    raise WorkflowError(f"invalid config: accuracy.levels.{level}.{knob}: must contain the reference "
                                        f"value {ref} (the setting every error is measured against)")

    def is_reference(self, knob, value, reference=None):
        reference = reference or self.reference
        if knob == "preset":
            return value == reference[knob]
        return math.isclose(float(value), float(reference[knob]))

    def settings(self, level):
        """(knob, canonical value) pairs simulated at a level; the reference is one shared setting."""
        out = [("reference", "0")]
        reference = self.static_reference if level == "static" else self.reference
        for knob, values in self.levels.get(level, {}).items():
            if knob in SIMULATED_KNOBS:
                out += [(knob, v if knob == "preset" else canon(v)) for v in values
                        if not self.is_reference(knob, v, reference)]
        return out

    def phase_settings(self):
        """The simulated phase-level settings, and the run length and seed counts judged
        on the reference runs."""
        out = self.settings("phase")
        for knob in ("t_max", "seeds"):
            out += [(knob, canon(v)) for v in self.levels.get("phase", {}).get(knob, [])
                    if not self.is_reference(knob, v)]
        return out

    def apply_knob(self, scene, knob, value, lz):
        """The scene with one knob changed. k_n keeps the restitution: gamma_n scales as sqrt(k_n)."""
        scene = json.loads(json.dumps(scene))
        if knob == "preset":  # the preset's box, k_n, gamma_n and dt; an explicit box is the level's own
            scene["fidelity"] = value
            return scene
        v = float(value)
        if knob == "dt_over_tc":
            scene.setdefault("integration", {})["dt_over_tc"] = v
        elif knob == "k_n":
            scene.setdefault("contact", {}).update(k_n=v, gamma_n=self.gamma_n * math.sqrt(v / self.reference["k_n"]))
        elif knob == "skin":
            scene.setdefault("integration", {})["skin"] = v
        elif knob == "box":
            scene.setdefault("system", {})["box"] = [v, v, lz]
        elif knob != "reference":
            raise WorkflowError(f"accuracy: {knob} is not a simulated knob")
        return scene

    def collision_scene(self, kind, knob, value):
        """P pairs approaching at relative speed 1, their first touch spread over one step.
        damped: head on, the reference dashpot (restitution). undamped: frictionless, no
        dashpot, impact parameter 0.5 D (energy)."""
        P = self.acc["contact"]["pairs"]
        scene = self.apply_knob({"contact": {"k_n": self.reference["k_n"], "gamma_n": self.gamma_n},
                                 "integration": {"dt_over_tc": self.reference["dt_over_tc"]}}, knob, value, 0)
        k_n, gamma_n = scene["contact"]["k_n"], scene["contact"]["gamma_n"]
        if kind == "undamped":
            gamma_n = 0.0
        t_c = jamsim_check.collision_time(k_n, gamma_n)
        dt = scene["integration"]["dt_over_tc"] * t_c
        particles = []
        for p in range(P):
            gap = 0.01 + (p / P) * dt
            offset = 0.5 if kind == "undamped" else 0.0
            y = 1.5 + 3 * p
            particles.append({"position": [4.0, y, 5.0], "velocity": [0.5, 0, 0]})
            particles.append({"position": [4.0 + math.sqrt((1 + gap) ** 2 - offset ** 2), y, 5.0 + offset],
                              "velocity": [-0.5, 0, 0]})
        return {"system": {"box": [12, 3 * P, 10], "particles": particles},
                "contact": {"mu": 0, "k_n": k_n, "gamma_n": gamma_n},
                "plates": {"enabled": False}, "protocol": {"type": "none"},
                "integration": {"dt_over_tc": scene["integration"]["dt_over_tc"]},
                "stop": {"t_max": 0.02 + 3 * t_c}}

    def static_scene(self, knob, value, prepare=False):
        """The static level's jammed state under a rotating perturbation (or, with
        prepare, its packing, which depends only on the box)."""
        st = self.static
        box = list(st["box"])
        scene = merge({"fidelity": self.fid, "system": {"phi": st["phi"], "seed": st["seed"], "box": box},
                       "contact": {"mu": self.config["grid"]["mu"][0]},
                       "protocol": {"type": "rotate", "sigma": st["sigma"], "delta_sigma": st["delta_sigma"],
                                    "t_settle": st["t_settle"], "t_ramp": st["t_ramp"],
                                    "t_hold": st["t_hold"], "period": st["period"]},
                       # one tau past the turn: the last step lands just short of t_hold + period
                       "stop": {"t_max": st["t_hold"] + st["period"] + 1}},
                      {k: v for k, v in self.config["scene"].items() if k != "system"})
        if prepare:
            scene = self.apply_knob(scene, "box", value, box[2]) if knob == "box" else scene
            del scene["protocol"]
            scene["stop"] = {}
            scene["contact"] = {k: v for k, v in scene["contact"].items() if k != "mu"}
            return scene
        if knob == "preset":
            scene["system"]["box"] = list(self.preset_box[value])
        return self.apply_knob(scene, knob, value, box[2])

    def static_box(self, knob, value):
        """The l_x of the packing a static-level setting starts from."""
        if knob == "preset":
            return canon(float(self.preset_box[value][0]))
        return canon(float(value)) if knob == "box" else canon(float(self.static["box"][0]))
