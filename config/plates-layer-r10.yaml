# Plate construction study (issue 20 item 0; results/plates/README.md): the lines at
# sigma = 0.5, mu = 0.8 mapped at draft fidelity with the plates below, to a precision of
# 0.003 within 64 runs (a count, not CPU seconds, so that every machine maps the same
# runs); the coarse round's phi = 0.56-0.58 give the flow velocity.
#   nice /usr/bin/python3 workflow/scripts/map.py --configfile config/plates-layer-r10.yaml --profile workflow/profiles/local --cores 1
name: plates-layer-r10
results: results/plates/layer-r10
fidelity: draft
t_max: 100
map:
  precision: 0.003
  budget: {runs: 64}
  batch: 6
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.57, 0.58, 0.6, 0.62, 0.64], seeds: 2}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.65]}
scene: {plates: {construction: layer, roughness: 1.0}}
classify: {}
repro:
  sample: 1
  seed: 0
