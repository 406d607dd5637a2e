# The paper's experiments at paper fidelity (16 x 16 x 8 D, k_n = 2e5, dt = t_c/50) with
# the paper's full lists and 5 seeds: a cluster job (docs/workflow.md, "The paper's
# experiments"; about 5 s of one core per tau, ~0.3 core-hours per rotate run).
#   snakemake -s workflow/Snakefile --configfile config/experiments-paper.yaml --profile workflow/profiles/slurm experiments
name: experiments-paper
results: results/experiments-paper
fidelity: paper
t_max: 200
grid:
  phi: [0.617]
  sigma: [0.01, 0.5]
  mu: [0.8]
  seeds: {first: 1, count: 5}
experiments:
  mu: 0.8
  note: "paper config: paper fidelity (16x16x8 D, k_n = 2e5), 5 seeds, 2 turns of 200 tau, cycle ramps of 100 tau"
  hessian:
    phi: [0.655, 0.63, 0.617]
    rattler_min_contacts: [2, 3]
  response:
    sigma: 0.01
    seeds: {first: 1, count: 5}
    t_settle: 300
    t_ramp: 20
    t_hold: 340         # 20 tau at constant stress on both sides of the turns (--smooth x 2)
    period: 200
    turns: 2
    t_after: 20
    smooth: 10
    paths: {phi: [0.655, 0.63, 0.617, 0.613, 0.61], delta_sigma: 1.0e-4}
    threshold: {phi: [0.617], delta_sigma: [1.0e-3, 5.0e-3, 1.0e-2, 2.5e-2, 5.0e-2, 7.5e-2, 1.0e-1]}
    open: {phi: [0.606], delta_sigma: 1.0e-4}
    rate_check: {phi: [0.617, 0.655], delta_sigma: 1.0e-4, period_factor: 2}
  cycle:
    seeds: {first: 1, count: 5}
    t_ramp: 100
    t_after: 30
    sweeps:
      - {sigma_max: 5.0e-4, phi: [0.6475, 0.6477, 0.648, 0.6482, 0.6488]}
      - {sigma_max: 5.0e-3, phi: [0.63, 0.635, 0.64, 0.643, 0.645, 0.647, 0.648, 0.649, 0.65, 0.652, 0.655]}
      - {sigma_max: 5.0e-2, phi: [0.63, 0.64, 0.645, 0.65, 0.655, 0.66]}
    rate_check: {sigma_max: 5.0e-3, phi: [0.64, 0.645, 0.648], factor: 2}
resources:
  mem_mb: 1000
