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
  - 0.6
  - 0.64
  seeds:
  - 1
  - 2
  sigma:
  - 0.5
name: test
scene:
  system:
    box:
    - 6
    - 6
    - 6
t_max: 30
