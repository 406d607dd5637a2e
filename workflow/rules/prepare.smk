# Stage 1: one packing per (fidelity, phi, seed), shared by every sigma and mu.

rule prepare_scene:
    output:
        f"{WORK}/scenes/{{fid}}/{LAYOUT.packing_levels}/prepare.json",
    params:
        scene=scene_param(prepare_scene, jm_grid.PACKING_NAMES),
    log:
        f"{WORK}/logs/prepare_scene/{{fid}}/{LAYOUT.packing_levels}.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


rule prepare:
    input:
        scene=rules.prepare_scene.output[0],
    output:
        packing=PACKING,
        cost=PACKING_COST,
    log:
        f"{WORK}/logs/prepare/{{fid}}/{LAYOUT.packing_levels}.log",
    benchmark:
        f"{WORK}/benchmarks/prepare/{{fid}}/{LAYOUT.packing_levels}.tsv"
    threads: 1
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=config["resources"]["prepare_runtime"],
    group:
        "simulate"
    # cost: jamsim's CPU seconds (getrusage of the process), not the job's wall time
    shell:
        "{COST} run {output.cost:q} -- {JAMSIM:q} prepare {input.scene} -o {output.packing} > {log} 2>&1"
