# config/experiments-paper.yaml on a cluster (same protocol, plates, phi and phi scales; its
# header says why each choice): more seeds, as the draft runs' spreads ask for if the paper
# box does not halve them (workflow/scripts/seed_power.py: 16 seeds put the 2-sigma band of b
# at 0.33-0.48 with the draft's spreads, 0.13 if they halve), 5 seeds per rotate state.
#   snakemake -s workflow/Snakefile --configfile config/experiments-paper-cluster.yaml --profile workflow/profiles/slurm experiments
# Saving and resuming across sessions as in config/experiments-paper.yaml's header (the set goes
# to results/experiments-paper-cluster/summaries); its runs include that config's, so
#   /usr/bin/python3 workflow/scripts/experiments_summaries.py restore --configfile config/experiments-paper-cluster.yaml \
#       --dir results/experiments-paper/summaries
# starts it from the runs this machine finished (docs/workflow.md, "Resuming the experiments").
# CPU (workflow/scripts/campaign_budget.py, at the 1.53 CPU-s per tau that stage 1's first 50
# cycle runs took here, config/experiments-paper.yaml): 888 runs (2 grid, 150 rotate, 736 cycle),
# 102 CPU-h, 114 if every settle runs to max (one shared settle per rotate state, at every period);
# packings not counted.
name: experiments-paper-cluster
results: results/experiments-paper-cluster
fidelity: paper
t_max: 200
grid:                                    # the force network (Fig. 3): constant sigma
  phi: [0.6782]                          # paper 0.617
  sigma: [0.01, 0.5]
  mu: [0.8]
  seeds: [1]
scene:
  plates: {construction: packing, thickness: 1}
experiments:
  mu: 0.8
  note: "paper fidelity (16x16x8 D, k_n = 2e5), packing-cut plates, phi converted on the bulk scale; cycles 16 seeds, rotate 5 seeds; 1 settle >= 100 tau until arrested (1e-6 D for 50 tau, at most 1000 tau), 2 turns of 200 tau, cycle ramps of 100 tau"
  comparison: results/experiments-paper-cluster/paper-comparison.md
  # the paper's phi each phi here stands for, on the bulk scale of the stage-1 packings (the header;
  # the cycle phi were placed with the draft boxes' line, so they stand for slightly other values
  # than their lists' comments say): the comparison page names the paper's phi and recognises its
  # states (0.617, 0.606) by it
  paper_phi: [[0.7285, 0.655], [0.6954, 0.63], [0.6782, 0.617], [0.6729, 0.613], [0.669, 0.61], [0.6637, 0.606],
              [0.694, 0.629], [0.7019, 0.635], [0.7097, 0.641], [0.7145, 0.644], [0.7176, 0.647], [0.7208, 0.649],
              [0.7223, 0.65], [0.7239, 0.652], [0.7255, 0.653], [0.7286, 0.655], [0.7333, 0.659]]
  phi_scale:               # the fallback where the tables lack the packings' scales (they have them)
    source: "stage 1's 100 packings of config experiments-paper (results/experiments-paper/summaries, jammap.phi_scales)"
    bulk: [0.1038, 0.7566, 0.0034]
    outer_centres: [0.0000, 0.8883, 0.0002]
  hessian:
    phi: [0.7285, 0.6954, 0.6782]        # paper 0.655, 0.63, 0.617
    rattler_min_contacts: [2, 3]
  response:
    sigma: 0.01
    seeds: {first: 1, count: 5}
    t_settle: 100
    # item 4: delta_sigma only once the plate has stayed within 1e-6 D for 50 tau (jamsim
    # protocol.settle), at most 1000 tau under sigma. The settle probe
    # (results/experiments-paper/settle-probe/) finds the paper's 0.617 converted creeping at
    # 4-8e-5 D/tau for 500 tau, then sticking and slipping: quiet (< 1e-6 D per 20 tau) from
    # 560 tau for 220-520 tau at a time, 20 tau pauses between slips. 50 tau passes a quiet
    # spell, not a pause; 1000 tau reaches the first quiet spell with room to spare
    settle: {until: arrested, max: 1000, displacement: 1.0e-6, duration: 50}
    t_ramp: 20
    t_hold: 160         # 40 tau at sigma + delta_sigma before theta turns (>= smooth x 2 at period 400)
    period: 200
    turns: 2
    t_after: 20
    smooth: 10
    paths: {phi: [0.7285, 0.6954, 0.6782, 0.6729, 0.669], delta_sigma: 1.0e-4}   # paper 0.655 0.63 0.617 0.613 0.61
    # the paper's seven and 5e-6 (delta_sigma/sigma = 5e-4: where "never fragile below 1e-3" can fail)
    threshold: {phi: [0.6782], delta_sigma: [5.0e-6, 1.0e-3, 5.0e-3, 1.0e-2, 2.5e-2, 5.0e-2, 7.5e-2, 1.0e-1]}  # paper 0.617
    open: {phi: [0.6637], delta_sigma: 1.0e-4}                                    # paper 0.606
    # a quiet spell ends in a slip, and a slip during the 480 tau of a test opens its path
    # with no delta_sigma needed: the control turns the same states with a delta_sigma 1e5 x
    # below the paths' (its answer is ~1e-12 D), so its path is the motion under sigma alone,
    # against which every open path of its state is judged (docs/workflow.md, "The control")
    # at every phi below the first that stops at once (0.6954, the paper's 0.63): the paths' 0.613
    # arrest and still open their paths by ~2e-3 D a turn, 0.610 does not arrest in 1000 tau, and
    # the open case's 0.606 is restored flow only if it moves more than under sigma alone
    control: {phi: [0.6782, 0.6729, 0.669, 0.6637], delta_sigma: 1.0e-9}        # paper 0.617 0.613 0.61 0.606
    # the paper gives no rotation rate: at 0.6782 the states stick for 220-520 tau between slips
    # (the settle probe), and a test of period 200 (60 + 400 + 20 tau after the settle) outlasts
    # most quiet spells. The same settled states are tested again with turns of 50 tau (180 tau
    # after the settle): the threshold series, the paths' delta_sigma and the control
    short_period: {phi: [0.6782], period: 50}                                     # paper 0.617
    rate_check: {phi: [0.6782, 0.7285], delta_sigma: 1.0e-4, period_factor: 2}    # paper 0.617, 0.655
  cycle:
    seeds: {first: 1, count: 16}
    t_ramp: 100
    t_after: 30
    sweeps:
      # Fig. 8: paper 0.63 0.635 0.64 0.643 0.645 0.647 0.648 0.649 0.65 0.652 0.655 (from 0.694), and below
      # them 0.672-0.699, where phi_j3 lies at this fidelity (config/experiments-paper.yaml)
      - {sigma_max: 5.0e-3, phi: [0.672, 0.676, 0.68, 0.684, 0.687, 0.69, 0.692, 0.694, 0.697, 0.699, 0.7019, 0.7097, 0.7145, 0.7176, 0.7208, 0.7223, 0.7239, 0.7255, 0.7286, 0.7333]}
      # Fig. 7: paper 0.6475 0.6477 0.648 0.6482 0.6488, 0.0007-0.002 below its phi_j3; converted they
      # are 0.7215-0.7236, where stage 1 finds eps_r = 0 (phi_j3 at 5e-3 lies in (0.694, 0.7019]), so
      # the sweep is placed where the curves can show eps_r vanishing: the stage-1 phi up to 0.7019
      - {sigma_max: 5.0e-4, phi: [0.68, 0.684, 0.687, 0.69, 0.692, 0.694, 0.697, 0.699, 0.7019]}
      # Fig. 9: paper 0.63 0.64 0.645 0.65 0.655 (0.66 would be 0.741, beyond the engine's phi < 0.74),
      # and 0.697-0.7019, just above phi_j3 at 5e-3, where a crossover can show: stage 1's packings are
      # unjammed (no contact) up to 0.694-0.697 and jammed above, barely at 0.697-0.699 (largest overlap
      # 3e-9-5e-5 D, normal stress at t = 0 below 0.09 in 9 of 10) and deeply from 0.7019 (overlap
      # 4e-4-4e-3 D, normal stress 19-2500 >> 0.5)
      - {sigma_max: 5.0e-2, phi: [0.694, 0.697, 0.699, 0.7019, 0.7097, 0.7176, 0.7255, 0.7333]}
      # our extra sigma_m (at draft fidelity no crossover up to 5e-2: results/experiments/discussion.md)
      - {sigma_max: 0.5, phi: [0.694, 0.697, 0.699, 0.7019, 0.7097, 0.7255, 0.7333]}
    # paper 0.64 0.645 0.648; here at the same distance below phi_j3 (config/experiments-paper.yaml)
    rate_check: {sigma_max: 5.0e-3, phi: [0.68, 0.687], factor: 2}
resources:
  mem_mb: 1000
