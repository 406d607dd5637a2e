# The accuracy study (docs/accuracy.md): every knob that trades accuracy for speed is
# varied alone from the reference (the config's fidelity preset, normally `paper`), and
# its error is measured at three levels against the reference, beside its cost:
#   contact: binary collisions (restitution over touch phases; energy of undamped ones)
#   static:  one jammed state under a rotating perturbation (G) and its force balance
#   phase:   the regime of every run of the config's grid (paired with the reference run
#            from the same packing) and the phi_j lines
# Run length, number of seeds and the early stop need no new simulations: they are
# judged on the reference runs (classify --until, subsets of seeds, jamana early-stop).
# Active only when the config has an `accuracy:` section (config/accuracy*.yaml).
import math

ACC_CONFIG = config["accuracy"]
ACC = f"{WORK}/accuracy"
ACC_TABLES = ACC_CONFIG["tables"]
ACC_LEVELS = ACC_CONFIG["levels"]  # level -> {knob: values}
STATIC = ACC_CONFIG["static"]
# `preset` runs a whole fidelity preset (several knobs at once): the presets' own errors.
SIMULATED_KNOBS = ("dt_over_tc", "k_n", "skin", "box", "preset")  # the others are judged on the reference runs


def _effective_reference_scene():
    """The reference run scene after jamsim applied the preset: the knobs' reference values."""
    if not os.access(JAMSIM, os.X_OK):
        raise WorkflowError(f"accuracy: {JAMSIM} is not built; build first (./jammap.sh setup)")
    row = GRID.iloc[0]
    p = subprocess.run([JAMSIM, "check", "/dev/stdin", "--print"], capture_output=True, text=True,
                       input=scene_text(run_scene(row.phi, row.sigma, row.mu, row.seed)))
    if p.returncode != 0:
        raise WorkflowError(f"accuracy: jamsim check: {p.stderr.strip()}")
    return json.loads(p.stdout)


_REF_SCENE = _effective_reference_scene()


def _preset_scene(name):
    p = subprocess.run([JAMSIM, "check", "/dev/stdin", "--print"], capture_output=True, text=True,
                       input=json.dumps({"fidelity": name}))
    if p.returncode != 0:
        raise WorkflowError(f"accuracy: jamsim check: {p.stderr.strip()}")
    return json.loads(p.stdout)


PRESET_SCENE = {name: _preset_scene(name) for name in ("draft", "standard", "paper")}
PRESET_BOX = {name: scene["system"]["box"] for name, scene in PRESET_SCENE.items()}
ACC_REFERENCE = {
    "dt_over_tc": _REF_SCENE["integration"]["dt_over_tc"],
    "k_n": _REF_SCENE["contact"]["k_n"],
    "skin": _REF_SCENE["integration"]["skin"],
    "box": _REF_SCENE["system"]["box"][0],  # the phase level's l_x = l_y
    "t_max": config["t_max"],
    "seeds": len(SEEDS),
    "preset": FID,
}
STATIC_REFERENCE = dict(ACC_REFERENCE, box=STATIC["box"][0])
REF_GAMMA_N = _REF_SCENE["contact"]["gamma_n"]
for _level, _knobs in ACC_LEVELS.items():
    for _knob, _values in _knobs.items():
        _ref = (STATIC_REFERENCE if _level == "static" else ACC_REFERENCE)[_knob]
        if _knob == "preset":
            if _ref not in _values:
                raise WorkflowError(f"invalid config: accuracy.levels.{_level}.preset: must contain the "
                                    f"reference preset {_ref}")
            if _level == "phase":
                for _v in _values:
                    if _v != _ref and PRESET_BOX[_v][:2] != _REF_SCENE["system"]["box"][:2]:
                        raise WorkflowError(
                            f"invalid config: accuracy.levels.phase.preset: {_v} has box {PRESET_BOX[_v]}, "
                            f"but the phase level's packings are {_REF_SCENE['system']['box']} (use the static level)")
            continue
        if not any(math.isclose(v, _ref) for v in _values):
            raise WorkflowError(f"invalid config: accuracy.levels.{_level}.{_knob}: must contain the reference "
                                f"value {_ref} (the setting every error is measured against)")


def _is_reference(knob, value, reference=ACC_REFERENCE):
    if knob == "preset":
        return value == reference[knob]
    return math.isclose(float(value), float(reference[knob]))


def knob_settings(level):
    """(knob, canonical value) pairs simulated at a level; the reference is one shared setting."""
    out = [("reference", "0")]
    reference = STATIC_REFERENCE if level == "static" else ACC_REFERENCE
    for knob, values in ACC_LEVELS.get(level, {}).items():
        if knob in SIMULATED_KNOBS:
            out += [(knob, v if knob == "preset" else canon(v)) for v in values if not _is_reference(knob, v, reference)]
    return out


def apply_knob(scene, knob, value, lz):
    """The scene with one knob changed. k_n keeps the restitution: gamma_n scales as sqrt(k_n)."""
    scene = json.loads(json.dumps(scene))
    if knob == "preset":  # the preset's box, k_n, gamma_n and dt; an explicit box is the level's own
        scene["fidelity"] = value
        return scene
    v = float(value)
    if knob == "dt_over_tc":
        scene.setdefault("integration", {})["dt_over_tc"] = v
    elif knob == "k_n":
        scene.setdefault("contact", {}).update(k_n=v, gamma_n=REF_GAMMA_N * math.sqrt(v / ACC_REFERENCE["k_n"]))
    elif knob == "skin":
        scene.setdefault("integration", {})["skin"] = v
    elif knob == "box":
        scene.setdefault("system", {})["box"] = [v, v, lz]
    elif knob != "reference":
        raise WorkflowError(f"accuracy: {knob} is not a simulated knob")
    return scene


wildcard_constraints:
    knob=r"reference|dt_over_tc|k_n|skin|box|preset",
    value=NUM + r"|draft|standard|paper",
    kind=r"damped|undamped",


# --- contact level ----------------------------------------------------------------
def collision_scene(kind, knob, value):
    """P pairs approaching at relative speed 1, their first touch spread over one step.
    damped: head on, the reference dashpot (restitution). undamped: frictionless, no
    dashpot, impact parameter 0.5 D (energy)."""
    P = ACC_CONFIG["contact"]["pairs"]
    scene = apply_knob({"contact": {"k_n": ACC_REFERENCE["k_n"], "gamma_n": REF_GAMMA_N},
                        "integration": {"dt_over_tc": ACC_REFERENCE["dt_over_tc"]}}, knob, value, 0)
    k_n, gamma_n = scene["contact"]["k_n"], scene["contact"]["gamma_n"]
    if kind == "undamped":
        gamma_n = 0.0
    t_c = math.pi / math.sqrt(2 * k_n - gamma_n ** 2 / 4)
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


rule acc_collision_scene:
    output:
        f"{ACC}/contact/{{kind}}/{{knob}}~{{value}}.json",
    params:
        scene=lambda w: scene_text(collision_scene(w.kind, w.knob, w.value)),
    log:
        f"{ACC}/logs/contact/{{kind}}/{{knob}}~{{value}}.scene.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


rule acc_collision:
    input:
        rules.acc_collision_scene.output[0],
    output:
        run=f"{ACC}/contact/{{kind}}/{{knob}}~{{value}}.h5",
        result=f"{ACC}/contact/{{kind}}/{{knob}}~{{value}}.collision.json",
    log:
        f"{ACC}/logs/contact/{{kind}}/{{knob}}~{{value}}.log",
    shell:
        "( {JAMSIM:q} run {input} -o {output.run} && {JAMANA:q} collision {output.run} -o {output.result} ) > {log} 2>&1"


# --- static level -----------------------------------------------------------------
def static_scene(knob, value, prepare=False):
    box = list(STATIC["box"])
    scene = _merge({"fidelity": FID, "system": {"phi": STATIC["phi"], "seed": STATIC["seed"], "box": box},
                    "contact": {"mu": config["grid"]["mu"][0]},
                    "protocol": {"type": "rotate", "sigma": STATIC["sigma"], "delta_sigma": STATIC["delta_sigma"],
                                 "t_settle": STATIC["t_settle"], "t_ramp": STATIC["t_ramp"],
                                 "t_hold": STATIC["t_hold"], "period": STATIC["period"]},
                    # one tau past the turn: the last step lands just short of t_hold + period
                    "stop": {"t_max": STATIC["t_hold"] + STATIC["period"] + 1}},
                   {k: v for k, v in config["scene"].items() if k != "system"})
    if prepare:  # the packing depends only on the box
        scene = apply_knob(scene, "box", value, box[2]) if knob == "box" else scene
        del scene["protocol"]
        scene["stop"] = {}
        scene["contact"] = {k: v for k, v in scene["contact"].items() if k != "mu"}
        return scene
    if knob == "preset":
        scene["system"]["box"] = list(PRESET_BOX[value])
    return apply_knob(scene, knob, value, box[2])


def static_box(w):
    if w.knob == "preset":
        return canon(float(PRESET_BOX[w.value][0]))
    return canon(float(w.value)) if w.knob == "box" else canon(float(STATIC["box"][0]))


rule acc_static_prepare:
    output:
        scene=f"{ACC}/static/packings/box~{{value}}.json",
        packing=f"{ACC}/static/packings/box~{{value}}.h5",
    params:
        scene=lambda w: scene_text(static_scene("box", w.value, prepare=True)),
    log:
        f"{ACC}/logs/static/prepare_box~{{value}}.log",
    benchmark:
        f"{ACC}/benchmarks/static/prepare_box~{{value}}.tsv"
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene} && {JAMSIM:q} prepare {output.scene} -o {output.packing} ) > {log} 2>&1"


rule acc_static_run:
    input:
        packing=lambda w: f"{ACC}/static/packings/box~{static_box(w)}.h5",
    output:
        scene=f"{ACC}/static/{{knob}}~{{value}}/run.json",
        run=f"{ACC}/static/{{knob}}~{{value}}/run.h5",
    params:
        scene=lambda w: scene_text(static_scene(w.knob, w.value)),
    log:
        f"{ACC}/logs/static/{{knob}}~{{value}}.log",
    benchmark:
        f"{ACC}/benchmarks/static/{{knob}}~{{value}}.tsv"
    resources:
        runtime=60,
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene}"
        " && {JAMSIM:q} run {output.scene} --from {input.packing} -o {output.run} ) > {log} 2>&1"


rule acc_static_analyse:
    input:
        rules.acc_static_run.output.run,
    output:
        response=f"{ACC}/static/{{knob}}~{{value}}/response.json",
        contacts=f"{ACC}/static/{{knob}}~{{value}}/contacts.json",
    params:
        smooth=STATIC["smooth"],
    log:
        f"{ACC}/logs/static/{{knob}}~{{value}}.analyse.log",
    shell:
        "( {JAMANA:q} response {input} --smooth {params.smooth} -o {output.response}"
        " && {JAMANA:q} contacts {input} -o {output.contacts} ) > {log} 2>&1"


# --- phase level ------------------------------------------------------------------
def phase_packing(w):
    if w.knob == "box":
        return f"{ACC}/phase/packings/box~{w.value}/phi~{w.phi}/seed~{w.seed}.h5"
    return f"{WORK}/packings/{FID}/phi~{w.phi}/seed~{w.seed}.h5"


def phase_lz():
    return _REF_SCENE["system"]["box"][2]


rule acc_phase_prepare:
    output:
        scene=f"{ACC}/phase/packings/box~{{value}}/phi~{{phi}}/seed~{{seed}}.json",
        packing=f"{ACC}/phase/packings/box~{{value}}/phi~{{phi}}/seed~{{seed}}.h5",
    params:
        scene=lambda w: scene_text(apply_knob(prepare_scene(w.phi, w.seed), "box", w.value, phase_lz())),
    log:
        f"{ACC}/logs/phase/prepare/box~{{value}}/phi~{{phi}}/seed~{{seed}}.log",
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene} && {JAMSIM:q} prepare {output.scene} -o {output.packing} ) > {log} 2>&1"


rule acc_phase_run:
    input:
        packing=phase_packing,
    output:
        scene=f"{ACC}/phase/{{knob}}~{{value}}/{RUN_PATTERN}.json",
        run=f"{ACC}/phase/{{knob}}~{{value}}/{RUN_PATTERN}.h5",
    params:
        scene=lambda w: scene_text(apply_knob(run_scene(w.phi, w.sigma, w.mu, w.seed), w.knob, w.value, phase_lz())),
    log:
        f"{ACC}/logs/phase/{{knob}}~{{value}}/{RUN_PATTERN}.log",
    benchmark:
        f"{ACC}/benchmarks/phase/{{knob}}~{{value}}/{RUN_PATTERN}.tsv"
    resources:
        runtime=run_minutes(4),
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene}"
        " && {JAMSIM:q} run {output.scene} --from {input.packing} -o {output.run} ) > {log} 2>&1"


def phase_run_file(knob, value, pattern):
    """The reference setting is the main sweep's own run."""
    if knob == "reference":
        return f"{WORK}/runs/{FID}/{pattern}.h5"
    return f"{ACC}/phase/{knob}~{value}/{pattern}.h5"


rule acc_phase_classify:
    input:
        lambda w: phase_run_file(w.knob, w.value, RUN_PATTERN.format(**w)),
    output:
        f"{ACC}/phase/{{knob}}~{{value}}/{RUN_PATTERN}.classify.json",
    params:
        flags=flags("classify"),
    log:
        f"{ACC}/logs/phase/{{knob}}~{{value}}/{RUN_PATTERN}.classify.log",
    shell:
        "{JAMANA:q} classify {input} {params.flags} -o {output} > {log} 2>&1"


rule acc_phase_until:
    # Run length: the reference run classified as if it had ended at t_max = value.
    input:
        f"{WORK}/runs/{{fid}}/{RUN_PATTERN}.h5",
    output:
        f"{ACC}/phase/t_max~{{value}}/{{fid}}/{RUN_PATTERN}.classify.json",
    params:
        flags=flags("classify"),
    log:
        f"{ACC}/logs/phase/t_max~{{value}}/{{fid}}/{RUN_PATTERN}.log",
    shell:
        "{JAMANA:q} classify {input} {params.flags} --until {wildcards.value} -o {output} > {log} 2>&1"


def _phase_classified(knob, value):
    if knob == "t_max":
        return [f"{ACC}/phase/t_max~{value}/{FID}/{p}.classify.json" for p in RUNS.instance_patterns]
    if knob == "seeds":
        keep = set(canon(s) for s in SEEDS[:int(float(value))])
        return [f"{ACC}/phase/reference~0/{p}.classify.json" for p in RUNS.instance_patterns
                if p.rsplit("seed~", 1)[1] in keep]
    return [f"{ACC}/phase/{knob}~{value}/{p}.classify.json" for p in RUNS.instance_patterns]


wildcard_constraints:
    pknob=r"reference|dt_over_tc|k_n|skin|box|preset|t_max|seeds",


rule acc_phase_lines:
    input:
        lambda w: _phase_classified(w.pknob, w.value),
    output:
        lst=f"{ACC}/phase/{{pknob}}~{{value}}/classified.txt",
        json=f"{ACC}/phase/{{pknob}}~{{value}}/phase.json",
    params:
        flags=flags("classify"),
    log:
        f"{ACC}/logs/phase/{{pknob}}~{{value}}.phase.log",
    shell:
        "( printf '%s\\n' {input} > {output.lst}"
        " && {JAMANA:q} phase --list {output.lst} {params.flags} -o {output.json} ) > {log} 2>&1"


def phase_settings():
    out = knob_settings("phase")
    for knob in ("t_max", "seeds"):
        out += [(knob, canon(v)) for v in ACC_LEVELS.get("phase", {}).get(knob, []) if not _is_reference(knob, v)]
    return out


# --- the table and the figure -----------------------------------------------------
ACC_INPUTS = {
    "contact": [f"{ACC}/contact/{kind}/{k}~{v}.collision.json"
                for kind in ("damped", "undamped") for k, v in knob_settings("contact")],
    "static": [f"{ACC}/static/{k}~{v}/{name}.json" for k, v in knob_settings("static")
               for name in ("response", "contacts")],
    "static_runs": [f"{ACC}/static/{k}~{v}/run.h5" for k, v in knob_settings("static")],
    "phase": [f"{ACC}/phase/{k}~{v}/phase.json" for k, v in phase_settings()],
    "phase_classified": sorted({f for k, v in phase_settings() for f in _phase_classified(k, v)}
                               | set(_phase_classified("reference", "0"))),
    "phase_runs": sorted({phase_run_file(k, v, p) for k, v in knob_settings("phase")
                          for p in RUNS.instance_patterns}),
    "early_stop": run_files("early_stop", "json"),
}


rule accuracy_table:
    input:
        **ACC_INPUTS,
        runs_provenance=f"{OUT}/tables/provenance.json",
    output:
        csv=f"{ACC_TABLES}/accuracy.csv",
        md=f"{ACC_TABLES}/accuracy.md",
        early_csv=f"{ACC_TABLES}/early_stop.csv",
    params:
        reference=ACC_REFERENCE,
        preset_k_n={name: scene["contact"]["k_n"] for name, scene in PRESET_SCENE.items()},
        phase_runs={f"{k}~{v}": [phase_run_file(k, v, p) for p in RUNS.instance_patterns]
                    for k, v in knob_settings("phase")},
        static_reference=STATIC_REFERENCE,
        levels=ACC_LEVELS,
        config={k: v for k, v in config.items() if k not in ("results", "build_dir", "repro", "resources", "batch")},
    log:
        f"{ACC}/logs/accuracy_table.log",
    script:
        "../scripts/accuracy_table.py"


rule accuracy_figure:
    input:
        csv=rules.accuracy_table.output.csv,
    output:
        f"{ACC_TABLES}/accuracy.png",
    log:
        f"{ACC}/logs/accuracy_figure.log",
    script:
        "../scripts/plot_accuracy.py"


localrules:
    acc_collision_scene,
    acc_phase_lines,
    accuracy_table,
    accuracy_figure,
    accuracy,


rule accuracy:
    input:
        rules.accuracy_table.output,
        rules.accuracy_figure.output,
