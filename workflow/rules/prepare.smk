# Stage 1: one packing per (fidelity, phi, seed), shared by every sigma and mu.

rule prepare_scene:
    output:
        f"{WORK}/scenes/{{fid}}/phi~{{phi}}/seed~{{seed}}/prepare.json",
    params:
        scene=lambda w: (checked(w, "phi", "seed"), scene_text(prepare_scene(w.phi, w.seed)))[1],
    log:
        f"{WORK}/logs/prepare_scene/{{fid}}/phi~{{phi}}/seed~{{seed}}.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


rule prepare:
    input:
        scene=rules.prepare_scene.output[0],
    output:
        packing=f"{WORK}/packings/{{fid}}/phi~{{phi}}/seed~{{seed}}.h5",
        cost=f"{WORK}/cost/packings/{{fid}}/phi~{{phi}}/seed~{{seed}}.json",
    log:
        f"{WORK}/logs/prepare/{{fid}}/phi~{{phi}}/seed~{{seed}}.log",
    benchmark:
        f"{WORK}/benchmarks/prepare/{{fid}}/phi~{{phi}}/seed~{{seed}}.tsv"
    threads: 1
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=config["resources"]["prepare_runtime"],
    group:
        "simulate"
    # cost: jamsim's CPU seconds (getrusage of the process), not the job's wall time
    shell:
        "{COST} run {output.cost:q} -- {JAMSIM:q} prepare {input.scene} -o {output.packing} > {log} 2>&1"
