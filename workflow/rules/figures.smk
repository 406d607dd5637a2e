# Stage 7: PNG figures from the tables (and, for v(t), from one run file per regime).

rule figure_phase_diagram:
    input:
        runs=f"{OUT}/tables/runs.csv",
        lines=rules.phase_tables.output.lines_csv,
    output:
        f"{OUT}/figures/phase_diagram.png",
    log:
        f"{WORK}/logs/figures/phase_diagram.log",
    script:
        "../scripts/plot_phase_diagram.py"


rule figure_velocity:
    input:
        runs=f"{OUT}/tables/runs.csv",
        # (a summarised run's file is gone: the figure draws the runs that have theirs)
        files=present_runs("runs", "h5"),
    output:
        f"{OUT}/figures/velocity_by_regime.png",
    log:
        f"{WORK}/logs/figures/velocity_by_regime.log",
    script:
        "../scripts/plot_velocity.py"


rule figure_tjam:
    input:
        runs=f"{OUT}/tables/runs.csv",
        phase=rules.phase.output.json,
    output:
        f"{OUT}/figures/t_jam.png",
    log:
        f"{WORK}/logs/figures/t_jam.log",
    script:
        "../scripts/plot_tjam.py"


rule figure_z:
    input:
        runs=f"{OUT}/tables/runs.csv",
    output:
        f"{OUT}/figures/z_vs_phi.png",
    log:
        f"{WORK}/logs/figures/z_vs_phi.log",
    script:
        "../scripts/plot_z.py"


FIGURES = [rules.figure_phase_diagram.output[0], rules.figure_velocity.output[0],
           rules.figure_tjam.output[0], rules.figure_z.output[0]]
