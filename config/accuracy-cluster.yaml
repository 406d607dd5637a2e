# The accuracy study at full size, for a cluster (docs/accuracy.md):
#   snakemake -s workflow/Snakefile --configfile config/accuracy-cluster.yaml --profile workflow/profiles/slurm accuracy
# Every level at the paper's 16 x 16 x 8 D, 10 seeds, the paper's run length.
name: accuracy-cluster
results: results/accuracy-cluster-study
fidelity: paper
t_max: 500
grid:
  phi: [0.57, 0.58, 0.585, 0.59, 0.595, 0.6, 0.605, 0.61, 0.615, 0.62, 0.63, 0.64]
  sigma: [0.5]
  mu: [0.8]
  seeds: {first: 1, count: 10}
accuracy:
  tables: results/accuracy-cluster
  levels:
    contact:
      dt_over_tc: [0.1, 0.04, 0.02, 0.01, 0.005]
      k_n: [2000, 6324.6, 20000, 63246, 200000]
    static:
      dt_over_tc: [0.1, 0.04, 0.02, 0.01, 0.005]
      k_n: [2000, 6324.6, 20000, 63246, 200000]
      skin: [0.1, 0.2, 0.4]
      box: [8, 12, 16]
      preset: [draft, standard, paper]
    phase:
      dt_over_tc: [0.1, 0.04, 0.02, 0.01, 0.005]
      k_n: [2000, 6324.6, 20000, 63246, 200000]
      skin: [0.1, 0.2, 0.4]
      box: [8, 12, 16]
      preset: [standard, paper]
      t_max: [50, 100, 200, 500]
      seeds: [2, 5, 10]
  contact:
    pairs: 16
  static:
    phi: 0.64
    seed: 1
    box: [16, 16, 8]
    sigma: 0.01
    delta_sigma: 0.001
    t_settle: 20
    t_ramp: 5
    t_hold: 30
    period: 100
    smooth: 10
resources:
  mem_mb: 1000
