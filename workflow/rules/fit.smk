# Stage 5: per (sigma, mu), the divergence of <t_jam> (phi_j1) and the vanishing of the
# residual strain (phi_j3), fitted with jamana fit. A failed fit is a result, not an error.

rule fit_table:
    input:
        runs=f"{OUT}/tables/runs.csv",
        phase=rules.phase.output.json,
    output:
        f"{WORK}/fit/sigma~{{sigma}}/mu~{{mu}}/{{law}}.csv",
    log:
        f"{WORK}/logs/fit_table/sigma~{{sigma}}/mu~{{mu}}/{{law}}.log",
    script:
        "../scripts/fit_table.py"


rule fit:
    input:
        rules.fit_table.output[0],
    output:
        f"{WORK}/fit/sigma~{{sigma}}/mu~{{mu}}/{{law}}.json",
    params:
        jamana=JAMANA,
        bootstrap=config["fit"]["bootstrap"],
        seed=config["fit"]["seed"],
    log:
        f"{WORK}/logs/fit/sigma~{{sigma}}/mu~{{mu}}/{{law}}.log",
    # "The law does not fit these data" (jamana exit 1, or too few points) is a result
    # recorded as {"ok": false, "failure": ...}, not an error of the workflow.
    script:
        "../scripts/fit.py"


FITS = expand(f"{WORK}/fit/sigma~{{sigma}}/mu~{{mu}}/{{law}}.json", zip,
              sigma=[s for s in LINES.sigma for _ in (0, 1)],
              mu=[m for m in LINES.mu for _ in (0, 1)],
              law=["jam_time", "residual_strain"] * len(LINES))
