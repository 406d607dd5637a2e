# The uniform sweep that was the main job until the mapping replaced it (results/README.md):
# phi from 0.56 to 0.64 x sigma in {0.3, 0.5} at mu = 0.8, four seeds, draft fidelity --
# 88 runs from 44 packings. Kept as the reference the mapping is measured against
#   /usr/bin/snakemake -s workflow/Snakefile --configfile config/uniform.yaml --profile workflow/profiles/local all uniform_convergence
# (docs/workflow.md, "Placing the default grid": where the regimes fall at this fidelity).
name: uniform
results: results/uniform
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
