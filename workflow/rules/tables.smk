# Stage 6: the tables of results/tables, each stating the config, versions and CPU time.

rule runs_table:
    input:
        classify=run_files("classify", "json"),
        contacts=run_files("contacts", "json"),
        runs=run_files("runs", "h5"),
        packings=expand(f"{WORK}/packings/{FID}/phi~{{phi}}/seed~{{seed}}.h5", zip,
                        phi=PACKINGS.phi, seed=PACKINGS.seed),
        # jamsim CPU seconds (getrusage) of every run and packing
        costs=run_files("cost/runs", "json"),
        packing_costs=expand(f"{WORK}/cost/packings/{FID}/phi~{{phi}}/seed~{{seed}}.json", zip,
                             phi=PACKINGS.phi, seed=PACKINGS.seed),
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
        # the config that shapes the results (not where they go or the repro sample)
        config={k: v for k, v in config.items() if k not in ("results", "build_dir", "repro", "resources", "batch")},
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
