# config/paper.yaml's (sigma, mu) set at paper fidelity (16 x 16 x 8 D, k_n = 2e5,
# dt = t_c/50), mapped to +-0.002 instead of swept on a uniform grid. Cluster only:
#   /usr/bin/python3 workflow/scripts/map.py --configfile config/paper-map.yaml --profile workflow/profiles/slurm
# The projected cost against the uniform grid is in docs/workflow.md ("At scale").
name: paper-map
results: results/paper-map
fidelity: paper
t_max: 1000
map:
  precision: 0.002
  budget: {runs: 2100}          # the uniform grid's run count: the mapping must do better
  batch: 8
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.585, 0.61, 0.635, 0.66], seeds: 2}
  targets:
    - {sigma: 0.05, mu: 0, phi: [0.56, 0.66]}
    - {sigma: 0.1, mu: 0, phi: [0.56, 0.66]}
    - {sigma: 0.2, mu: 0, phi: [0.56, 0.66]}
    - {sigma: 0.5, mu: 0, phi: [0.56, 0.66]}
    - {sigma: 1.0, mu: 0, phi: [0.56, 0.66]}
    - {sigma: 0.05, mu: 0.8, phi: [0.56, 0.66]}
    - {sigma: 0.1, mu: 0.8, phi: [0.56, 0.66]}
    - {sigma: 0.2, mu: 0.8, phi: [0.56, 0.66]}
    - {sigma: 0.5, mu: 0.8, phi: [0.56, 0.66]}
    - {sigma: 1.0, mu: 0.8, phi: [0.56, 0.66]}
scene:
  stop: {early: true}           # as config/paper.yaml
repro:
  sample: 10
  seed: 0
resources:
  mem_mb: 1000
