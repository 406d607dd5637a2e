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
from jammap.accuracy import PHASE_KNOBS, SIMULATED_KNOBS, Study

ACC = f"{WORK}/accuracy"
ACC_TABLES = config["accuracy"]["tables"]
STUDY = Study(config, JAMSIM, GRID.iloc[0])


wildcard_constraints:
    knob="reference|" + "|".join(SIMULATED_KNOBS),
    value=NUM + r"|draft|standard|paper",
    kind=r"damped|undamped",


# --- contact level ----------------------------------------------------------------
rule acc_collision_scene:
    output:
        f"{ACC}/contact/{{kind}}/{{knob}}~{{value}}.json",
    params:
        scene=lambda w: scene_text(STUDY.collision_scene(w.kind, w.knob, w.value)),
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
rule acc_static_prepare:
    output:
        scene=f"{ACC}/static/packings/box~{{value}}.json",
        packing=f"{ACC}/static/packings/box~{{value}}.h5",
    params:
        scene=lambda w: scene_text(STUDY.static_scene("box", w.value, prepare=True)),
    log:
        f"{ACC}/logs/static/prepare_box~{{value}}.log",
    benchmark:
        f"{ACC}/benchmarks/static/prepare_box~{{value}}.tsv"
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene} && {JAMSIM:q} prepare {output.scene} -o {output.packing} ) > {log} 2>&1"


rule acc_static_run:
    input:
        packing=lambda w: f"{ACC}/static/packings/box~{STUDY.static_box(w.knob, w.value)}.h5",
    output:
        scene=f"{ACC}/static/{{knob}}~{{value}}/run.json",
        run=f"{ACC}/static/{{knob}}~{{value}}/run.h5",
    params:
        scene=lambda w: scene_text(STUDY.static_scene(w.knob, w.value)),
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
        smooth=STUDY.static["smooth"],
    log:
        f"{ACC}/logs/static/{{knob}}~{{value}}.analyse.log",
    shell:
        "( {JAMANA:q} response {input} --smooth {params.smooth} -o {output.response}"
        " && {JAMANA:q} contacts {input} -o {output.contacts} ) > {log} 2>&1"


# --- phase level ------------------------------------------------------------------
ACC_PACKING = f"{ACC}/phase/packings/box~{{value}}/{LAYOUT.packing_levels}"


def phase_packing(w):
    """A box setting prepares its own packings; every other knob starts from the sweep's."""
    w = dict(w.items())
    return ACC_PACKING.format(**w) + ".h5" if w["knob"] == "box" else PACKING.format(**dict(w, fid=FID))


rule acc_phase_prepare:
    output:
        scene=ACC_PACKING + ".json",
        packing=ACC_PACKING + ".h5",
    params:
        scene=lambda w: scene_text(STUDY.apply_knob(prepare_scene(config, w), "box", w.value, STUDY.lz)),
    log:
        f"{ACC}/logs/phase/prepare/box~{{value}}/{LAYOUT.packing_levels}.log",
    shell:
        "( printf '%s\\n' {params.scene:q} > {output.scene} && {JAMSIM:q} prepare {output.scene} -o {output.packing} ) > {log} 2>&1"


rule acc_phase_run:
    input:
        packing=phase_packing,
    output:
        scene=f"{ACC}/phase/{{knob}}~{{value}}/{RUN_PATTERN}.json",
        run=f"{ACC}/phase/{{knob}}~{{value}}/{RUN_PATTERN}.h5",
    params:
        scene=lambda w: scene_text(STUDY.apply_knob(run_scene(config, w), w.knob, w.value, STUDY.lz)),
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
        return LAYOUT.run_files("runs", "h5", FID, [pattern])[0]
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
        LAYOUT.run,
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
                if jm_paths.params_of(p)["seed"] in keep]
    return [f"{ACC}/phase/{knob}~{value}/{p}.classify.json" for p in RUNS.instance_patterns]


wildcard_constraints:
    pknob="reference|" + "|".join(PHASE_KNOBS),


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


# --- the table and the figure -----------------------------------------------------
ACC_INPUTS = {
    "contact": [f"{ACC}/contact/{kind}/{k}~{v}.collision.json"
                for kind in ("damped", "undamped") for k, v in STUDY.settings("contact")],
    "static": [f"{ACC}/static/{k}~{v}/{name}.json" for k, v in STUDY.settings("static")
               for name in ("response", "contacts")],
    "static_runs": [f"{ACC}/static/{k}~{v}/run.h5" for k, v in STUDY.settings("static")],
    "phase": [f"{ACC}/phase/{k}~{v}/phase.json" for k, v in STUDY.phase_settings()],
    "phase_classified": sorted({f for k, v in STUDY.phase_settings() for f in _phase_classified(k, v)}
                               | set(_phase_classified("reference", "0"))),
    "phase_runs": sorted({phase_run_file(k, v, p) for k, v in STUDY.settings("phase")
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
        reference=STUDY.reference,
        preset_k_n={name: scene["contact"]["k_n"] for name, scene in STUDY.preset_scene.items()},
        phase_runs={f"{k}~{v}": [phase_run_file(k, v, p) for p in RUNS.instance_patterns]
                    for k, v in STUDY.settings("phase")},
        static_reference=STUDY.static_reference,
        levels=STUDY.levels,
        config=SHAPING,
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
