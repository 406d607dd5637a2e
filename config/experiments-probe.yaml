# One question from the draft experiments (results/paper-comparison.md, Fig. 4a): at
# draft fidelity the states at phi <= 0.617 still creep under sigma = 1e-2 after 100 tau,
# so their paths are open before delta_sigma does anything. Is that the draft preset
# (8 x 8 x 8 D, k_n ten times softer)? This config runs the same protocol as
# config/experiments.yaml at PAPER fidelity (16 x 16 x 8 D, k_n = 2e5, dt = t_c/50) for
# phi = 0.617 and 0.610, seed 1, plus the rate check at 0.617: 3 rotate runs, about
# 20 min of one core (~10 min on 2 cores).
#   snakemake -s workflow/Snakefile --configfile config/experiments-probe.yaml --profile workflow/profiles/local fragility
# Only the `fragility` target is meant for this config (the cycle section is required by
# the schema and kept minimal).
name: experiments-probe
results: results/experiments-probe
fidelity: paper
t_max: 60
grid:
  phi: [0.617]
  sigma: [0.01]
  mu: [0.8]
  seeds: [1]
experiments:
  mu: 0.8
  comparison: results/experiments-probe/paper-comparison.md
  note: "probe: paper fidelity (16x16x8 D, k_n = 2e5), seed 1, the machine config's protocol (100 tau under sigma, 1 turn of 50 tau between 20 tau holds)"
  response:
    sigma: 0.01
    seeds: [1]
    t_settle: 100
    t_ramp: 5
    t_hold: 125
    period: 50
    turns: 1
    t_after: 20
    smooth: 10
    paths: {phi: [0.617, 0.61], delta_sigma: 1.0e-4}
    threshold: {phi: [0.617], delta_sigma: [1.0e-4]}
    open: {phi: [0.61], delta_sigma: 1.0e-4}
    rate_check: {phi: [0.617], delta_sigma: 1.0e-4, period_factor: 2}
  cycle:
    seeds: [1]
    t_ramp: 20
    t_after: 15
    sweeps:
      - {sigma_max: 5.0e-3, phi: [0.62]}
    rate_check: {sigma_max: 5.0e-3, phi: [0.62], factor: 2}
