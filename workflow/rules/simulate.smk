# Stage 2: one constant-stress run per grid point, started from the shared packing.
# With batch.seeds = 1 each run is its own job; with K > 1, K seeds of one (phi, sigma,
# mu) share a jamsim process and a job, and a local rule links each run file into the
# same place, so the stages after this one do not know whether runs were batched.

rule run_scene:
    output:
        f"{WORK}/scenes/{{fid}}/{RUN_PATTERN}/run.json",
    params:
        scene=lambda w: (checked(w, "phi", "sigma", "mu", "seed"),
                         scene_text(run_scene(w.phi, w.sigma, w.mu, w.seed, t_max_of(w.fid))))[1],
    log:
        f"{WORK}/logs/run_scene/{{fid}}/{RUN_PATTERN}.log",
    shell:
        "printf '%s\\n' {params.scene:q} > {output} 2> {log}"


if BATCH == 1:

    rule simulate:
        input:
            scene=rules.run_scene.output[0],
            packing=packing_of,
        output:
            run=f"{WORK}/runs/{{fid}}/{RUN_PATTERN}.h5",
            cost=f"{WORK}/cost/runs/{{fid}}/{RUN_PATTERN}.json",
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
    BATCH_PATTERN = "phi~{phi}/sigma~{sigma}/mu~{mu}/seeds~{seeds}"

    def _batch_inputs(kind):
        def inputs(w):
            seeds = w.seeds.split("_")
            if w.seeds not in SEED_CHUNKS:
                raise WorkflowError(f"seeds~{w.seeds}: not a chunk of this config's seeds ({', '.join(SEED_CHUNKS)})")
            if kind == "scenes":
                return [f"{WORK}/scenes/{w.fid}/phi~{w.phi}/sigma~{w.sigma}/mu~{w.mu}/seed~{s}/run.json" for s in seeds]
            return [f"{WORK}/packings/{w.fid}/phi~{w.phi}/seed~{s}.h5" for s in seeds]
        return inputs

    def _batch_list(w, input, output):
        """The `jamsim batch` list: one SCENE FROM OUTPUT line per seed of the chunk."""
        return "".join(f"{scene} {packing} {output[0]}/seed~{seed}.h5\n"
                       for scene, packing, seed in zip(input.scenes, input.packings, w.seeds.split("_")))

    rule simulate_batch:
        input:
            scenes=_batch_inputs("scenes"),
            packings=_batch_inputs("packings"),
        output:
            directory(f"{WORK}/batches/{{fid}}/{BATCH_PATTERN}"),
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
        run:
            os.makedirs(output[0], exist_ok=True)
            listing = os.path.join(output[0], "batch.txt")
            with open(listing, "w") as f:
                f.write(_batch_list(wildcards, input, output))
            shell("{COST} run {output[0]:q}/cost.json -- {JAMSIM:q} batch {listing:q} --resume > {log:q} 2>&1")

    rule unbatch:
        # A hard link: the run file is not copied, and the batch directory stays intact.
        input:
            lambda w: f"{WORK}/batches/{w.fid}/phi~{w.phi}/sigma~{w.sigma}/mu~{w.mu}/seeds~{CHUNK_OF_SEED[w.seed]}",
        output:
            run=f"{WORK}/runs/{{fid}}/{RUN_PATTERN}.h5",
            cost=f"{WORK}/cost/runs/{{fid}}/{RUN_PATTERN}.json",
        log:
            f"{WORK}/logs/unbatch/{{fid}}/{RUN_PATTERN}.log",
        group:
            "simulate"
        # the run's cost: its share of the batch process's CPU seconds, by the runs' own clocks
        shell:
            "( ln -f {input:q}/seed~{wildcards.seed}.h5 {output.run:q} || cp {input:q}/seed~{wildcards.seed}.h5 {output.run:q} )"
            " 2> {log:q} && {COST} share {input:q} {wildcards.seed} {output.cost:q} 2>> {log:q}"
