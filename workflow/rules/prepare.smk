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
        PACKING,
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
    shell:
        "{JAMSIM:q} prepare {input.scene} -o {output} > {log} 2>&1"
