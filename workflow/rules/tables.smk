# Stage 6: the tables of results/tables, each stating the config, versions and CPU time.

rule runs_table:
    # The inputs are what must exist first; the params list every run and packing in
    # table order. A summarised run or packing (common.smk) is not an input: its run
    # file is gone and its cost is an output of `simulate` or `prepare`, which would make
    # it again; the table reads its summaries (params.summaries).
    input:
        classify=run_files("classify", "json"),
        contacts=run_files("contacts", "json"),
        runs=present_runs("runs", "h5"),
        packings=[p for p, k in zip(PACKING_FILES, PACKING_KEYS) if k not in SUMMARISED_PACKINGS],
        # jamsim CPU seconds (getrusage) of every run and packing; a mapping's runs
        # superseded by an extension cost too
        costs=present_runs("cost/runs", "json"),
        packing_costs=[p for p, k in zip(PACKING_COST_FILES, PACKING_KEYS) if k not in SUMMARISED_PACKINGS],
        superseded=[f"{WORK}/cost/runs/{mapping.run_pattern(r)}.json" for r in SUPERSEDED if r not in SUMMARISED_RUNS],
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
        every={"runs": run_files("runs", "h5"), "costs": run_files("cost/runs", "json"),
               "packings": PACKING_FILES, "packing_costs": PACKING_COST_FILES,
               "superseded": [f"{WORK}/cost/runs/{mapping.run_pattern(r)}.json" for r in SUPERSEDED]},
        # {run or packing file: its summary} for the summarised ones
        summaries={**{jm_summaries.run_file(WORK, r): jm_summaries.run_summaries(WORK, r)["summary/runs"]
                      for r in SUMMARISED_RUNS},
                   **{PACKING.format(fid=FID, phi=p[0], seed=p[1]):
                      jm_summaries.packing_summaries(WORK, FID, *p)["summary/packings"] for p in SUMMARISED_PACKINGS}},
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
