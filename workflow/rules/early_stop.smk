# The early-stop report (target `early_stop_report`, docs/accuracy.md): where the engine's
# early stop (stop.rule "displacement") would have ended each full run of the sweep, how
# much simulated time that saves, and whether any classification changes. Judged offline
# by `jamana early-stop`, which is exact because an early-stopped run is the prefix of
# the full one. Meaningful for sweeps run without stop.early.

rule early_stop:
    input:
        LAYOUT.run,
    output:
        f"{WORK}/early_stop/{{fid}}/{RUN_PATTERN}.json",
    params:
        flags=flags("classify"),
    log:
        f"{WORK}/logs/early_stop/{{fid}}/{RUN_PATTERN}.log",
    group:
        "simulate"
    shell:
        "{JAMANA:q} early-stop {input} {params.flags} -o {output} > {log} 2>&1"


rule early_stop_report:
    input:
        runs=run_files("early_stop", "json"),
        provenance=f"{OUT}/tables/provenance.json",
    output:
        csv=f"{OUT}/tables/early_stop.csv",
        md=f"{OUT}/tables/early_stop.md",
    params:
        early=config["scene"].get("stop", {}).get("early", False),
    log:
        f"{WORK}/logs/early_stop_report.log",
    script:
        "../scripts/early_stop_report.py"
