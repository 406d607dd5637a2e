# The line-level accuracy study (docs/accuracy.md) for a cluster: config/accuracy-lines.yaml
# with both stresses of the main job (sigma = 0.3 and 0.5), a tighter precision, a larger
# budget, t_max = 400 tau (replays at 50, 100, 200) and the soft end of the stiffness knob.
#   /usr/bin/python3 workflow/scripts/accuracy_lines.py run --study config/accuracy-lines-cluster.yaml \
#       --profile workflow/profiles/slurm --cores 64
#   /usr/bin/python3 workflow/scripts/accuracy_lines.py tables --study config/accuracy-lines-cluster.yaml
name: accuracy-lines-cluster
build_dir: build-campaign
results: results/accuracy-lines-cluster
tables: results/accuracy-cluster
reference: paper
t_max: 400
t_max_replay: [50, 100, 200]
map:
  precision: 0.002
  budget: {runs: 200}
  batch: 8
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.585, 0.61, 0.635, 0.66], seeds: 2}
  targets:
    - {sigma: 0.3, mu: 0.8, phi: [0.55, 0.67]}
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.67]}
scene:
  stop: {early: true}
settings:
  paper: {fidelity: paper}
  standard: {fidelity: standard}
  draft: {fidelity: draft}
  paper-kn10: {fidelity: paper, k_n: 20000}
  paper-kn100: {fidelity: paper, k_n: 2000}
  paper-dt25: {fidelity: paper, dt_over_tc: 0.04}
  paper-box12: {fidelity: paper, box: [12, 12, 8]}
  paper-box8: {fidelity: paper, box: [8, 8, 8]}
  standard-dt25: {fidelity: standard, dt_over_tc: 0.04}
