# Stage 1 of config/experiments-paper.yaml (its header says why and how): the Fig. 8 sweep
# (sigma_m = 5e-3, 5 seeds) and its rate check, the disagreement the draft found largest
# (b = 1.9 vs 1.2, phi_j3). Same results directory and protocol numbers as the full config,
# so its run files are the full config's; only cycle.sweeps is shorter. Run its `cycles` target:
#   nohup nice -n 5 /usr/bin/snakemake -s workflow/Snakefile --configfile config/experiments-paper-stage1.yaml \
#       --profile workflow/profiles/local --cores 2 cycles > stage1.log 2>&1 &
# Save and resume across sessions with config/experiments-paper.yaml (its header): its runs
# include these, so one saved set, results/experiments-paper/summaries, serves every stage.
name: experiments-paper-stage1
results: results/experiments-paper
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
  note: "paper fidelity (16x16x8 D, k_n = 2e5), packing-cut plates, phi converted on the bulk scale; cycles 5 seeds, rotate 3 seeds; 1 settle >= 100 tau until arrested (1e-6 D for 50 tau, at most 1000 tau), 2 turns of 200 tau, cycle ramps of 100 tau"
  comparison: results/experiments-paper/paper-comparison.md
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
    seeds: {first: 1, count: 3}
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
    # paper 0.617: three of the paper's seven delta_sigma (the cluster config has all seven) and
    # 5e-6, i.e. delta_sigma/sigma = 5e-4: the claim "never fragile below 1e-3" can fail only at
    # a delta_sigma below 1e-3 sigma (with the paths' 1e-4, five per seed)
    threshold: {phi: [0.6782], delta_sigma: [5.0e-6, 1.0e-3, 1.0e-2, 1.0e-1]}
    open: {phi: [0.6637], delta_sigma: 1.0e-4}                                    # paper 0.606
    # a quiet spell ends in a slip, and a slip during the 480 tau of a test opens its path
    # with no delta_sigma needed: the control turns the same states with a delta_sigma 1e5 x
    # below the paths' (its answer is ~1e-12 D), so its path is the motion under sigma alone,
    # against which every open path of its state is judged (docs/workflow.md, "The control")
    # at every phi below the first that stops at once (0.6954, the paper's 0.63): the paths' 0.613
    # arrest and still open their paths by ~2e-3 D a turn, 0.610 does not arrest in 1000 tau, and
    # the open case's 0.606 is restored flow only if it moves more than under sigma alone
    control: {phi: [0.6782, 0.6729, 0.669, 0.6637], delta_sigma: 1.0e-9}        # paper 0.617 0.613 0.61 0.606
    short_period: {phi: [0.6782], period: 50}    # paper 0.617 (as experiments-paper.yaml, which says why)
    # paper 0.655 only: a period x 2 check needs a closed path, which the creeping 0.617 cannot give
    rate_check: {phi: [0.7285], delta_sigma: 1.0e-4, period_factor: 2}    # paper 0.655
  cycle:
    seeds: {first: 1, count: 5}
    t_ramp: 100
    t_after: 30
    sweeps:
      # Fig. 8: paper 0.63 0.635 0.64 0.643 0.645 0.647 0.648 0.649 0.65 0.652 0.655 (from 0.694), and below
      # them 0.672-0.699, where the first 50 runs put phi_j3 (eps_r > 0 up to 0.694, zero from 0.7019):
      # the fit of b needs points below phi_j3, which the paper's values converted are not
      - {sigma_max: 5.0e-3, phi: [0.672, 0.676, 0.68, 0.684, 0.687, 0.69, 0.692, 0.694, 0.697, 0.699, 0.7019, 0.7097, 0.7145, 0.7176, 0.7208, 0.7223, 0.7239, 0.7255, 0.7286, 0.7333]}
    # paper 0.64 0.645 0.648, where the paper's eps_r > 0; here at the same distance below phi_j3 (at
    # the paper's values converted eps_r is zero, and the check could not fail)
    rate_check: {sigma_max: 5.0e-3, phi: [0.68, 0.687], factor: 2}
resources:
  mem_mb: 1000
