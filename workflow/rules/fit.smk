# Stage 5: per (sigma, mu), the divergence of <t_jam> (phi_j1) and the vanishing of the
# residual strain (phi_j3), fitted with jamana fit. A failed fit is a result, not an error.

rule fit_table:
    input:
        runs=f"{OUT}/tables/runs.csv",
        phase=rules.phase.output.json,
    output:
        f"{WORK}/fit/{LINE_LEVELS}/{{law}}.csv",
    log:
        f"{WORK}/logs/fit_table/{LINE_LEVELS}/{{law}}.log",
    script:
        "../scripts/fit_table.py"


rule fit:
    input:
        rules.fit_table.output[0],
    output:
        f"{WORK}/fit/{LINE_LEVELS}/{{law}}.json",
    params:
        jamana=JAMANA,
        bootstrap=config["fit"]["bootstrap"],
        seed=config["fit"]["seed"],
    log:
        f"{WORK}/logs/fit/{LINE_LEVELS}/{{law}}.log",
    # "The law does not fit these data" (jamana exit 1, or too few points) is a result
    # recorded as {"ok": false, "failure": ...}, not an error of the workflow.
    script:
        "../scripts/fit.py"


FITS = [f"{WORK}/fit/" + LINE_LEVELS.format(**line) + f"/{law}.json"
        for line in LINES.to_dict("records") for law in ("jam_time", "residual_strain")]
