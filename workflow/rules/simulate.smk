# Stage 2: one constant-stress run per grid point, started from the shared packing.

rule run_scene:
    output:
        f"{WORK}/scenes/{{fid}}/{RUN_PATTERN}/run.json",
    params:
        scene=lambda w: (checked(w, "phi", "sigma", "mu", "seed"),
                         scene_text(run_scene(w.phi, w.sigma, w.mu, w.seed)))[1],
    log:
        f"{WORK}/logs/run_scene/{{fid}}/{RUN_PATTERN}.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


rule simulate:
    input:
        scene=rules.run_scene.output[0],
        packing=f"{WORK}/packings/{{fid}}/phi~{{phi}}/seed~{{seed}}.h5",
    output:
        f"{WORK}/runs/{{fid}}/{RUN_PATTERN}.h5",
    log:
        f"{WORK}/logs/simulate/{{fid}}/{RUN_PATTERN}.log",
    benchmark:
        f"{WORK}/benchmarks/simulate/{{fid}}/{RUN_PATTERN}.tsv"
    threads: 1
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=run_minutes(),
    group:
        "simulate"
    # jamsim writes the run file under a temporary name and renames it when it is
    # complete, so a killed job never leaves a file that looks finished.
    shell:
        "{JAMSIM:q} run {input.scene} --from {input.packing} -o {output} > {log} 2>&1"
