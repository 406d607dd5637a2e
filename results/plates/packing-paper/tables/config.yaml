# the effective config of this sweep (schema defaults filled in)
classify: {}
contacts: {}
fidelity: paper
fit:
  bootstrap: 200
  seed: 1
map:
  batch: 6
  budget:
    runs: 48
  coarse:
    phi:
    - 0.62
    - 0.64
    - 0.66
    - 0.68
    - 0.7
    - 0.72
    seeds: 2
  first_seed: 1
  max_rounds: 30
  phi_step: 0.0005
  precision: 0.003
  targets:
  - mu: 0.8
    phi:
    - 0.6
    - 0.735
    sigma: 0.5
name: plates-packing-paper
scene:
  plates:
    construction: packing
    thickness: 1
t_max: 100
