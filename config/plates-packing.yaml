# Plate construction study (issue 20 item 0; results/plates/README.md): the lines at
# sigma = 0.5, mu = 0.8 mapped at draft fidelity with the plates below, to a precision of
# 0.003 within 64 runs (a count, not CPU seconds, so that every machine maps the same
# runs); the coarse round's phi = 0.56-0.58 give the flow velocity.
#   nice /usr/bin/python3 workflow/scripts/map.py --configfile config/plates-packing.yaml --profile workflow/profiles/local --cores 1
name: plates-packing
results: results/plates/packing
fidelity: draft
t_max: 100
map:
  precision: 0.003
  budget: {runs: 64}
  batch: 6
  phi_step: 0.0005
  # the scene's phi of plates cut from a packing reads ~0.03 above the bulk phi (grains
  # sink into the plates' hollows: results/plates/README.md), so the lines sit higher
  coarse: {phi: [0.56, 0.57, 0.58, 0.6, 0.62, 0.64, 0.66, 0.68], seeds: 2}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.7]}
scene: {plates: {construction: packing, thickness: 1}}
classify: {}
repro:
  sample: 1
  seed: 0
