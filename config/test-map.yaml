# A tiny mapping for CI (tests/workflow/test_map.sh): one (sigma, mu), a 6 x 6 x 6 D slab,
# 30 tau runs; 3 coarse points, then rounds of 2 proposals until 7 runs are spent.
name: test-map
results: results/test-map
fidelity: draft
t_max: 30
map:
  precision: 0.002
  budget: {runs: 7}
  batch: 2
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.6, 0.64], seeds: 1}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.65]}
scene:
  system: {box: [6, 6, 6]}
repro:
  sample: 1
  seed: 0
resources:
  runtime: 5
