# The default sweep (./jammap.sh run): a real, small phase-diagram scan at mu = 0.8 that
# shows all four regimes on a 2-core machine in about 12 minutes of compute.
# Draft fidelity (8 x 8 x 8 D slab, k_n = 2e4, dt = t_c/25): NOT paper-grade
# (docs/scene.md, fidelity presets). Where the regimes fall at this fidelity and run
# length is in docs/workflow.md ("Placing the default grid").
name: default
results: results
fidelity: draft
t_max: 100            # tau; a Flow run that has not jammed by then is censored
grid:
  # Flow <= 0.58, Flow & Jam 0.585-0.60, Slip & Jam 0.60-0.62, Jam >= 0.63 (sigma = 0.5)
  phi: [0.56, 0.57, 0.58, 0.585, 0.59, 0.595, 0.6, 0.61, 0.62, 0.63, 0.64]
  sigma: [0.3, 0.5]
  mu: [0.8]
  seeds: {first: 1, count: 4}
scene: {}             # explicit scene values (docs/scene.md); they win over the preset
classify: {}          # jamana classify thresholds; jamana's defaults (docs/analysis.md)
repro:
  sample: 2           # `snakemake repro` re-runs 2 randomly chosen runs and compares bitwise
  seed: 0
