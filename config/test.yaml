# A tiny grid for CI (tests/workflow): 6 short runs on a 6 x 6 x 6 D slab, about a minute.
# The repro target re-runs a batched run with a plain `jamsim run` and compares bitwise.
name: test
results: results/test
fidelity: draft
t_max: 30
grid:
  phi: [0.56, 0.6, 0.64]
  sigma: [0.5]
  mu: [0.8]
  seeds: [1, 2]
scene:
  system: {box: [6, 6, 6]}
batch:
  seeds: 2            # two seeds per jamsim process, so CI runs the batched path
repro:
  sample: 1
  seed: 0
resources:
  runtime: 5
