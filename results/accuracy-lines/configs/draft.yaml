# written by workflow/scripts/accuracy_lines.py from the study config (accuracy-lines),
# setting draft; run with workflow/scripts/map.py --configfile results/accuracy-lines/configs/draft.yaml
name: accuracy-lines-draft
results: results/accuracy-lines/draft
fidelity: draft
t_max: 200
map:
  precision: 0.002
  budget:
    runs: 120
  batch: 8
  phi_step: 0.0005
  coarse:
    phi:
    - 0.56
    - 0.585
    - 0.61
    - 0.635
    - 0.66
    seeds: 2
  targets:
  - sigma: 0.5
    mu: 0.8
    phi:
    - 0.55
    - 0.67
scene:
  stop:
    early: true
repro:
  sample: 1
  seed: 0
build_dir: build-campaign
