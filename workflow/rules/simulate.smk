# Stage 2: one constant-stress run per grid point, started from the shared packing.
# With batch.seeds = 1 each run is its own job; with K > 1, K seeds of one (phi, sigma,
# mu) share a jamsim process and a job, and a local rule links each run file into the
# same place, so the stages after this one do not know whether runs were batched.

rule run_scene:
    output:
        f"{WORK}/scenes/{{fid}}/{RUN_PATTERN}/run.json",
    params:
        scene=scene_param(extended_run_scene, jm_grid.NAMES),
    log:
        f"{WORK}/logs/run_scene/{{fid}}/{RUN_PATTERN}.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


if BATCH == 1:

    rule simulate:
        input:
            scene=rules.run_scene.output[0],
            packing=packing_of_run,
        output:
            run=LAYOUT.run,
            cost=RUN_COST,
        log:
            f"{WORK}/logs/simulate/{{fid}}/{RUN_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/simulate/{{fid}}/{RUN_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=lambda w: run_minutes(t_max=t_max_of(w.fid)),
        group:
            "simulate"
        # jamsim writes the run file under a temporary name and renames it when it is
        # complete, so a killed job never leaves a file that looks finished. The cost
        # file holds jamsim's CPU seconds (getrusage of the process).
        shell:
            "{COST} run {output.cost:q} -- {JAMSIM:q} run {input.scene} --from {input.packing} -o {output.run}"
            " > {log} 2>&1"

else:
    BATCH_PATTERN = LAYOUT.batch_levels

    def _batch_inputs(pattern):
        """The scene or packing of every seed of the chunk."""
        def inputs(w):
            if w.seeds not in SEED_CHUNKS:
                raise WorkflowError(f"seeds~{w.seeds}: not a chunk of this config's seeds ({', '.join(SEED_CHUNKS)})")
            return [pattern.format(**dict(w.items(), seed=s)) for s in w.seeds.split("_")]
        return inputs

    rule simulate_batch:
        input:
            scenes=_batch_inputs(rules.run_scene.output[0]),
            packings=_batch_inputs(PACKING),
        output:
            directory(f"{WORK}/batches/{{fid}}/{BATCH_PATTERN}"),
        params:
            listing=lambda w, input, output: jm_jamsim.batch_list(input.scenes, input.packings, w.seeds.split("_"), output[0]),
        log:
            f"{WORK}/logs/simulate_batch/{{fid}}/{BATCH_PATTERN}.log",
        benchmark:
            f"{WORK}/benchmarks/simulate_batch/{{fid}}/{BATCH_PATTERN}.tsv"
        threads: 1
        resources:
            mem_mb=config["resources"]["mem_mb"],
            runtime=run_minutes(BATCH),
        group:
            "simulate"
        # Each run file inside is committed atomically by jamsim, but the batch is the
        # unit of failure: if one run fails the job fails and Snakemake removes the
        # directory. With --keep-incomplete the finished run files stay, and the rerun's
        # `jamsim batch --resume` skips them (and resumes any run from its checkpoint).
        shell:
            "mkdir -p {output:q} && printf '%s' {params.listing:q} > {output:q}/batch.txt"
            " && {COST} run {output:q}/cost.json -- {JAMSIM:q} batch {output:q}/batch.txt --resume > {log:q} 2>&1"

    rule unbatch:
        # A hard link: the run file is not copied, and the batch directory stays intact.
        input:
            lambda w: rules.simulate_batch.output[0].format(**dict(w.items(), seeds=CHUNK_OF_SEED[w.seed])),
        output:
            run=LAYOUT.run,
            cost=RUN_COST,
        log:
            f"{WORK}/logs/unbatch/{{fid}}/{RUN_PATTERN}.log",
        params:
            # jamsim's wall clock beside the run file (not in it: run files are byte-identical)
            timing=lambda w, output: output.run[:-3] + ".timing.json",
        group:
            "simulate"
        # the run's cost: its share of the batch process's CPU seconds, by the runs' own clocks
        shell:
            "( ln -f {input:q}/seed~{wildcards.seed}.h5 {output.run:q} || cp {input:q}/seed~{wildcards.seed}.h5 {output.run:q} )"
            " 2> {log:q} && ( ln -f {input:q}/seed~{wildcards.seed}.timing.json {params.timing:q}"
            " || cp {input:q}/seed~{wildcards.seed}.timing.json {params.timing:q} ) 2>> {log:q}"
            " && {COST} share {input:q} {wildcards.seed} {output.cost:q} 2>> {log:q}"
