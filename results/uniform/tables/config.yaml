# the effective config of this sweep (schema defaults filled in)
classify: {}
contacts: {}
fidelity: draft
fit:
  bootstrap: 200
  seed: 1
grid:
  mu:
  - 0.8
  phi:
  - 0.56
  - 0.57
  - 0.58
  - 0.585
  - 0.59
  - 0.595
  - 0.6
  - 0.61
  - 0.62
  - 0.63
  - 0.64
  seeds:
    count: 4
    first: 1
  sigma:
  - 0.3
  - 0.5
name: uniform
scene: {}
t_max: 100
