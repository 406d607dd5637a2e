# The line-level accuracy study (docs/accuracy.md, "What accuracy costs at the level of the
# lines"), on this 2-core machine: each setting's three phase lines at sigma = 0.5, mu = 0.8,
# mapped to a standard error by the mapping mode, against the `paper` preset's.
#   /usr/bin/python3 workflow/scripts/accuracy_lines.py run --cores 2     (resumable; hours)
#   /usr/bin/python3 workflow/scripts/accuracy_lines.py tables            (results/accuracy/lines.*)
# Each setting is an ordinary mapping config written to <results>/configs/<setting>.yaml and
# run by workflow/scripts/map.py into <results>/<setting>/. config/accuracy-lines-cluster.yaml
# is the same study for a cluster (more targets, tighter precision).
name: accuracy-lines
# A campaign takes sessions: its runs must come from one engine, so it uses its own build
# of the commit named by `engine` (`run` refuses another), made once per machine:
#   git worktree add --detach /tmp/jammap-engine e7c478e
#   cmake -S /tmp/jammap-engine -B build-campaign -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-campaign -j 2 --target jamsim jamana
# The ledger records the build of every run.
engine: e7c478e
build_dir: build-campaign
results: results/accuracy-lines
tables: results/accuracy
reference: paper
t_max: 200            # tau, every setting; shorter t_max are the reference's runs classified with --until
t_max_replay: [50, 100]
map:                  # shared by every setting (docs/workflow.md, "Mapping")
  precision: 0.002     # 0.003 reached by every setting on 2026-12-23; 0.002 so shifts of 0.005 can be resolved
  budget: {runs: 120}
  batch: 8
  phi_step: 0.0005
  coarse: {phi: [0.56, 0.585, 0.61, 0.635, 0.66], seeds: 2}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.55, 0.67]}
scene:                # every setting
  stop: {early: true} # a jammed run ends 10 tau after its arrest (exact: docs/scene.md, stop)
# Settings: a fidelity preset and knobs varied alone from it. k_n scales gamma_n with
# sqrt(k_n) so the restitution is unchanged (as the presets do); dt_over_tc and box are
# integration.dt_over_tc and system.box.
settings:
  paper: {fidelity: paper}
  standard: {fidelity: standard}
  draft: {fidelity: draft}
  paper-kn10: {fidelity: paper, k_n: 20000}
  paper-dt25: {fidelity: paper, dt_over_tc: 0.04}
  paper-box12: {fidelity: paper, box: [12, 12, 8]}
  paper-box8: {fidelity: paper, box: [8, 8, 8]}
  # a retuned candidate for the goal (every line within 0.005 at <= 1/5 of the cost):
  # the two knobs that moved no line by more than 0.004 alone, together
  standard-dt25: {fidelity: standard, dt_over_tc: 0.04}
  standard-box12: {fidelity: standard, box: [12, 12, 8]}
