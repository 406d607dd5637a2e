# The `repro` target: re-run a random sample of finished runs (config repro.sample, drawn
# with repro.seed) from scratch -- packing and run -- and compare them bitwise with
# `jamana repro`. Any difference fails the target.

rule repro_prepare:
    input:
        scene=rules.prepare_scene.output[0],
        original=PACKING,
    output:
        packing=temp(f"{WORK}/repro/packings/{{fid}}/{LAYOUT.packing_levels}.h5"),
        report=f"{WORK}/repro/packings/{{fid}}/{LAYOUT.packing_levels}.json",
    log:
        f"{WORK}/logs/repro_prepare/{{fid}}/{LAYOUT.packing_levels}.log",
    benchmark:
        f"{WORK}/benchmarks/repro_prepare/{{fid}}/{LAYOUT.packing_levels}.tsv"
    threads: 1
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=config["resources"]["prepare_runtime"],
    shell:
        "( {JAMSIM:q} prepare {input.scene} -o {output.packing}"
        " && {JAMANA:q} repro {input.original} {output.packing} | tee {output.report} ) > {log} 2>&1"


rule repro_run:
    # The run starts from the original packing path: the run file records where it
    # started from, so a different path would be a (meaningless) difference.
    input:
        scene=rules.run_scene.output[0],
        packing=packing_of_run,
        original=LAYOUT.run,
        packing_check=f"{WORK}/repro/packings/{{fid}}/{LAYOUT.packing_levels}.json",
    output:
        run=temp(f"{WORK}/repro/runs/{{fid}}/{RUN_PATTERN}.h5"),
        report=f"{WORK}/repro/runs/{{fid}}/{RUN_PATTERN}.json",
    log:
        f"{WORK}/logs/repro_run/{{fid}}/{RUN_PATTERN}.log",
    benchmark:
        f"{WORK}/benchmarks/repro_run/{{fid}}/{RUN_PATTERN}.tsv"
    threads: 1
    resources:
        mem_mb=config["resources"]["mem_mb"],
        runtime=run_minutes(),
    shell:
        "( {JAMSIM:q} run {input.scene} --from {input.packing} -o {output.run}"
        " && {JAMANA:q} repro {input.original} {output.run} | tee {output.report} ) > {log} 2>&1"


rule repro:
    input:
        LAYOUT.run_files("repro/runs", "json", FID,
                         jm_grid.sample(RUNS.instance_patterns, config["repro"]["sample"], config["repro"]["seed"])),
    output:
        f"{OUT}/repro/report.json",
    log:
        f"{WORK}/logs/repro.log",
    script:
        "../scripts/repro_report.py"
