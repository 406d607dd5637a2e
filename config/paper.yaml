# The paper's grid at paper fidelity (16 x 16 x 8 D, k_n = 2e5, dt = t_c/50). Cluster
# only: about an hour of one core per run (docs/workflow.md). Run it with
#   snakemake -s workflow/Snakefile --configfile config/paper.yaml --profile workflow/profiles/slurm
name: paper
results: results/paper
fidelity: paper
t_max: 1000
grid:
  phi: [0.56, 0.565, 0.57, 0.575, 0.58, 0.585, 0.59, 0.595, 0.6, 0.605, 0.61,
        0.615, 0.62, 0.625, 0.63, 0.635, 0.64, 0.645, 0.65, 0.655, 0.66]
  sigma: [0.05, 0.1, 0.2, 0.5, 1.0]
  mu: [0, 0.8]
  seeds: {first: 1, count: 10}
scene:
  # Jammed runs end 10 tau after arrest instead of at t_max (docs/accuracy.md: judged on
  # the default sweep's 88 full runs, the rule changed no classification and saved half
  # of the simulated time; results/uniform/tables/early_stop.md).
  stop: {early: true}
repro:
  sample: 10
  seed: 0
resources:
  mem_mb: 1000
