# written by workflow/scripts/accuracy_lines.py from the study config (accuracy-lines),
# setting standard-dt25; run with workflow/scripts/map.py --configfile results/accuracy-lines/configs/standard-dt25.yaml
name: accuracy-lines-standard-dt25
results: results/accuracy-lines/standard-dt25
fidelity: standard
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
  integration:
    dt_over_tc: 0.04
repro:
  sample: 1
  seed: 0
build_dir: build-campaign
