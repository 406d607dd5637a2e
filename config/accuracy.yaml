# The accuracy study on this 2-core machine (docs/accuracy.md):
#   snakemake -s workflow/Snakefile --configfile config/accuracy.yaml --profile workflow/profiles/local accuracy
# Reference: the `paper` preset (k_n = 2e5, gamma_n = 50, dt = t_c/50, skin 0.2). Each knob
# is varied alone from it. On this machine the phase level runs at l_x = l_y = l_z = 8
# (the paper's 16 x 16 x 8 only for the static level); config/accuracy-cluster.yaml runs
# everything at 16 x 16 x 8 with 10 seeds.
name: accuracy
results: results/accuracy-study
fidelity: paper
t_max: 40
grid:                 # the phase level's reference sweep (sigma = 0.5, mu = 0.8)
  phi: [0.58, 0.6, 0.62, 0.64]
  sigma: [0.5]
  mu: [0.8]
  seeds: [1, 2]
scene:
  system: {box: [8, 8, 8]}
accuracy:
  tables: results/accuracy
  levels:             # knob -> values; each list holds the reference value
    contact:
      dt_over_tc: [0.1, 0.04, 0.02, 0.01, 0.005]
      k_n: [2000, 20000, 200000]
    static:
      dt_over_tc: [0.1, 0.04, 0.02, 0.01]
      k_n: [2000, 20000, 200000]
      skin: [0.1, 0.2]
      box: [8, 12, 16]
      preset: [draft, standard, paper]
    phase:
      dt_over_tc: [0.04, 0.02, 0.01]
      k_n: [2000, 20000, 200000]
      skin: [0.1, 0.2]
      preset: [draft, paper]
      t_max: [10, 20, 40]
      seeds: [1, 2]
  contact:
    pairs: 8
  static:
    phi: 0.64
    seed: 1
    box: [16, 16, 8]
    sigma: 0.01
    delta_sigma: 0.001
    t_settle: 10
    t_ramp: 5
    t_hold: 20
    period: 30
    smooth: 10
