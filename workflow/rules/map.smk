# The mapping mode (docs/workflow.md, "Mapping"): the rounds' points are ordinary runs of
# the rules above; the driver (workflow/scripts/map.py, logic in scripts/jammap/mapping.py)
# re-invokes Snakemake on `map_runs` once per round and on `all` at the end. Here: the
# target of a round and the mapping's own tables and figure.

if MAPPING:
    # (a summarised run is finished: its JSONs are there, and classify and contacts ask
    # nothing for it; its cost is not asked for: an output of `simulate` beside the
    # missing run file, it would make the run again)
    MAP_RUN_FILES = [f"{WORK}/{kind}/{mapping.run_pattern(r)}.json" for r in ALL_RUNS
                     for kind in ("classify", "contacts", "cost/runs")
                     if not (r in SUMMARISED_RUNS and kind == "cost/runs")]
    MAP_ROUND_FILES = [mapping.round_path(WORK, k) for k in range(len(mapping.read_rounds(WORK)))]
else:
    MAP_RUN_FILES = run_files("classify", "json")
    MAP_ROUND_FILES = []


rule map_runs:
    # every run of the recorded rounds (round 0 alone before it is recorded), classified,
    # with its jamsim CPU seconds
    input:
        MAP_RUN_FILES,


rule map_tables:
    input:
        rounds=MAP_ROUND_FILES,
        provenance=f"{OUT}/tables/provenance.json",
    output:
        rounds_csv=f"{OUT}/tables/map_rounds.csv",
        rounds_md=f"{OUT}/tables/map_rounds.md",
        lines_csv=f"{OUT}/tables/map_lines.csv",
        lines_md=f"{OUT}/tables/map_lines.md",
    params:
        precision=config.get("map", {}).get("precision"),
        budget=config.get("map", {}).get("budget"),
    log:
        f"{WORK}/logs/map_tables.log",
    script:
        "../scripts/map_tables.py"


rule figure_convergence:
    input:
        rounds=rules.map_tables.output.rounds_csv,
        # drawn when present (a uniform sweep's committed table; absent: the mapping alone)
        uniform=[p for p in config.get("map", {}).get("uniform_reference", []) if os.path.exists(p)],
    output:
        f"{OUT}/figures/convergence.png",
    params:
        precision=config.get("map", {}).get("precision"),
    log:
        f"{WORK}/logs/figures/convergence.log",
    script:
        "../scripts/plot_convergence.py"


MAP_OUTPUTS = ([rules.map_tables.output.rounds_csv, rules.map_tables.output.lines_csv,
                rules.figure_convergence.output[0]] if MAPPING and MAP_ROUND_FILES else [])


# A grid sweep's lines with the mapping's estimator (jamana propose's posterior over the
# grid's phi range) from its first 1, 2, ... seeds, against the jamsim CPU they cost: the
# uniform curve of the convergence figure (map.uniform_reference) and the "before" of the
# before/after table (results/README.md).
if not MAPPING:

    localrules:
        uniform_convergence,

    rule uniform_convergence:
        input:
            runs=f"{OUT}/tables/runs.csv",
            provenance=f"{OUT}/tables/provenance.json",
        output:
            csv=f"{OUT}/tables/uniform_convergence.csv",
            md=f"{OUT}/tables/uniform_convergence.md",
        params:
            jamana=JAMANA,
            seeds=SEEDS,
            phi=[min(config["grid"]["phi"]), max(config["grid"]["phi"])],
            precision=0.002,
            t_max=config["t_max"],
            scratch=f"{WORK}/uniform_convergence",
        log:
            f"{WORK}/logs/uniform_convergence.log",
        script:
            "../scripts/uniform_convergence.py"
