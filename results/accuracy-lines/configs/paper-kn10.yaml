# written by workflow/scripts/accuracy_lines.py from the study config (accuracy-lines),
# setting paper-kn10; run with workflow/scripts/map.py --configfile results/accuracy-lines/configs/paper-kn10.yaml
name: accuracy-lines-paper-kn10
results: results/accuracy-lines/paper-kn10
fidelity: paper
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
  contact:
    k_n: 20000.0
    gamma_n: 15.811388300841896
repro:
  sample: 1
  seed: 0
build_dir: build-campaign
