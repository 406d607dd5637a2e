# Stage 6: the tables of results/tables, each stating the config, versions and CPU time.

rule runs_table:
    input:
        classify=run_files("classify", "json"),
        contacts=run_files("contacts", "json"),
        runs=run_files("runs", "h5"),
        packings=PACKING_FILES,
        # jamsim CPU seconds (getrusage) of every run and packing; a mapping's runs
        # superseded by an extension cost too
        costs=run_files("cost/runs", "json"),
        packing_costs=expand(PACKING_COST, zip, fid=[FID] * len(PACKINGS), **{k: list(PACKINGS[k]) for k in PACKINGS}),
        superseded=[f"{WORK}/cost/runs/{mapping.run_pattern(r)}.json" for r in (ALL_RUNS if MAPPING else [])
                    if r not in EFFECTIVE],
    output:
        csv=f"{OUT}/tables/runs.csv",
        provenance=f"{OUT}/tables/provenance.json",
        config=f"{OUT}/tables/config.yaml",
    params:
        jamsim=JAMSIM,
        jamana=JAMANA,
        repo=REPO,
        config=SHAPING,
        fidelity=FID,
    log:
        f"{WORK}/logs/runs_table.log",
    script:
        "../scripts/runs_table.py"


rule phase_tables:
    input:
        phase=rules.phase.output.json,
        fits=FITS,
        provenance=rules.runs_table.output.provenance,
        runs=rules.runs_table.output.csv,
    output:
        lines_csv=f"{OUT}/tables/phase_lines.csv",
        lines_md=f"{OUT}/tables/phase_lines.md",
        points_csv=f"{OUT}/tables/phase_points.csv",
        points_md=f"{OUT}/tables/phase_points.md",
    log:
        f"{WORK}/logs/phase_tables.log",
    script:
        "../scripts/phase_tables.py"
