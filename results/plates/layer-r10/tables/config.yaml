# the effective config of this sweep (schema defaults filled in)
classify: {}
contacts: {}
fidelity: draft
fit:
  bootstrap: 200
  seed: 1
map:
  batch: 6
  budget:
    runs: 64
  coarse:
    phi:
    - 0.56
    - 0.57
    - 0.58
    - 0.6
    - 0.62
    - 0.64
    seeds: 2
  first_seed: 1
  max_rounds: 30
  phi_step: 0.0005
  precision: 0.003
  targets:
  - mu: 0.8
    phi:
    - 0.55
    - 0.65
    sigma: 0.5
name: plates-layer-r10
scene:
  plates:
    construction: layer
    roughness: 1.0
t_max: 100
