# The main job (./jammap.sh run): the phase diagram at mu = 0.8, sigma = 0.3 and 0.5, mapped
# to a precision by rounds of runs placed where they shrink the lines' uncertainty most
# (docs/workflow.md, "Mapping"), within the runs of the uniform sweep it replaces
# (config/uniform.yaml: 88 runs). The budget counts runs, not CPU seconds: a CPU budget
# would make where the mapping stops depend on the machine's speed, and the published
# tables must be reproducible (docs/workflow.md, "Reproducing the published tables").
# Draft fidelity (8 x 8 x 8 D slab, k_n = 2e4, dt = t_c/25): NOT paper-grade (docs/scene.md).
# The before/after table is in results/README.md.
name: default
results: results
fidelity: draft
t_max: 100            # tau; a Flow run that has not jammed by then is censored
map:
  precision: 0.002    # target standard error of every line
  budget: {runs: 88}  # runs, coarse start included
  batch: 8            # points per (sigma, mu) and round
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.58, 0.6, 0.62, 0.64], seeds: 2}
  targets:
    - {sigma: 0.3, mu: 0.8, phi: [0.56, 0.64]}
    - {sigma: 0.5, mu: 0.8, phi: [0.56, 0.64]}
  # the uniform sweep's se vs CPU, drawn in figures/convergence.png
  uniform_reference: [results/uniform/tables/uniform_convergence.csv]
scene: {}             # explicit scene values (docs/scene.md); they win over the preset
classify: {}          # jamana classify thresholds; jamana's defaults (docs/analysis.md)
repro:
  sample: 2           # `snakemake repro` re-runs 2 randomly chosen runs and compares bitwise
  seed: 0
