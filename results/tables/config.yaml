# the effective config of this sweep (schema defaults filled in)
classify: {}
contacts: {}
fidelity: draft
fit:
  bootstrap: 200
  seed: 1
map:
  batch: 8
  budget:
    runs: 88
  coarse:
    phi:
    - 0.56
    - 0.58
    - 0.6
    - 0.62
    - 0.64
    seeds: 2
  first_seed: 1
  max_rounds: 30
  phi_step: 0.0005
  precision: 0.002
  targets:
  - mu: 0.8
    phi:
    - 0.56
    - 0.64
    sigma: 0.3
  - mu: 0.8
    phi:
    - 0.56
    - 0.64
    sigma: 0.5
  uniform_reference:
  - results/uniform/tables/uniform_convergence.csv
name: default
scene: {}
t_max: 100
