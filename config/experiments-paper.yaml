# The paper's experiments at PAPER fidelity (16 x 16 x 8 D, k_n = 2e5, dt = t_c/50) on THIS
# 2-core machine, in the background and resumably (issue 20, item 1; docs/workflow.md,
# "The paper's experiments at paper fidelity"). Four stages, each settling verdicts of its
# own: 1 = config/experiments-paper-stage1.yaml `cycles` (Fig. 8, its rate check), then this
# file's 2 `cycles` (Figs. 7, 9), 3 `fragility` (Figs. 4-6, delta_sigma_c), 4 `experiments`
# (Fig. 3, the Hessian, the tables and the page). The stage-1 file shares this one's results
# directory and protocol numbers, so its run files are this one's.
#   nohup nice -n 5 /usr/bin/snakemake -s workflow/Snakefile --configfile config/experiments-paper-stage1.yaml \
#       --profile workflow/profiles/local --cores 2 cycles > stage1.log 2>&1 &
#   then this file: stage 2 `cycles`, stage 3 `fragility`, stage 4 `experiments`
# Interrupted? Run the same command again: every run is its own job with its own output
# files (run .h5, cost .json, analysis .json), written atomically, so only the runs in
# progress are lost.
# A new session on a fresh clone: run files are not committed, their compact summaries are
# (docs/workflow.md, "Resuming the experiments on another machine"). At the end of a session,
# once Snakemake has stopped (with THIS file at every stage: its runs include stage 1's):
#   /usr/bin/python3 workflow/scripts/experiments_summaries.py save --configfile config/experiments-paper.yaml --cores 2
#   git add results/experiments-paper/summaries && git commit -m "experiments-paper: summaries after stage K"
# and on the fresh clone, built, before the next stage's command:
#   /usr/bin/python3 workflow/scripts/experiments_summaries.py restore --configfile config/experiments-paper.yaml
# No finished run or packing is made again; a run whose scene this file no longer makes is.
#
# CPU (jamsim ad10d9e, single-threaded, getrusage): the first 50 cycle runs of stage 1 (230 tau
# each, two jobs at once on this 2-core machine) took 4.89 CPU-h, 1.53 CPU-s per tau on average,
# 0.64 (flowing, phi 0.68) to 1.90 (jammed, phi 0.7333); the first estimate, 0.90 s/tau from
# short rotate runs (docs/workflow.md), was low. Budget at 1.53 s/tau from
# workflow/scripts/campaign_budget.py, packings not counted (~5 CPU-s each):
#   stage 1  110 cycle runs  11.6 CPU-h (done, session 11: the compact set holds all 110; measured
#            33 410 CPU-s = 9.3 CPU-h for the runs + 1349 s for 100 packings, tables/cycle_summary.md)
#   stage 2  120 cycle runs  11.7 (100 as first planned, 9.8; then 0.697 and 0.699 at sigma_m 5e-2 and 0.5: +20)
#   stage 3   63 rotate runs, 18 shared settles (jamsim settle: one per state and every period, rule
#            rotate_settled); 27 840 tau, 44 040 if every settle runs to max; ~9.6 CPU-h (estimate,
#            session 13: the 18 runs of the short test, 180 tau each, and 9 more controls, 480 tau
#            each, at 0.73 s/tau add 1.5 to session 12's: 27 runs
#            at phi <= 0.6782 at the settle probe's 0.73 s/tau, settling ~700 tau (the probe's first
#            quiet spell) once per state and 480 tau of test each; 9 above at stage 1's 1.5-1.9
#            s/tau). Replanned twice: 45 runs before the settle probe, 30 after it (settle max 500
#            tau); now 1000 tau, 5e-6 and the control added (the settle probe, docs/workflow.md); then
#            the short test (period 50) at 0.6782 and controls at 0.6729, 0.669, 0.6637, on the same settles.
#            Measured (done, session 14; tables/response_summary.md): 30 020 CPU-s = 8.3 CPU-h for the 63
#            runs with their settles' shares, + 126 s for 18 packings
#   stage 4    2 grid runs    0.2 (measured: 295 CPU-s, tables/force_network.md)
#   stage 5   the lines at sigma = 0.5 with these plates, mapped (config/plates-packing-paper.yaml): ~1.1
#   total of stages 1-4 35.3-42.2 CPU-h at 1.53 s/tau (campaign_budget.py), less at the probe's rate below
#   phi = 0.68: 18-21 h on 2 free cores, i.e. 7-8 sessions of background work.
# Plates: cut from a packing, 1 D thick (the paper's construction; results/plates/README.md).
# phi: the scene's phi (l_z between the plates' surfaces). The cycle sweeps were placed with the
# draft boxes' bulk conversion (results/plates/phi_scales.md: phi_bulk = 0.1886 + 0.636 phi_scene)
# and reach below the paper's values, to 0.672 and 0.68, where stage 1 puts phi_j3. The rotate
# and grid phi are the paper's converted on the bulk scale of THIS config's 100 stage-1 packings
# (16 x 16 x 8 D; jammap.phi_scales in results/experiments-paper/summaries):
#   phi_bulk = 0.1038 + 0.7566 phi_scene (sd 0.0034)  ->  phi_scene = (phi_paper - 0.1038) / 0.7566
# The paper's value is in the comment of each list (paper_phi below: the pairs). The outer-centres
# scale (phi_outer = 0.0000 + 0.8883 phi_scene) would put the paper's 0.617 at 0.6946 and 0.655 at
# 0.7374: the comparison page shows every phi on both, converting with the line through this
# config's own packings (docs/workflow.md, "Side by side").
#
# Seeds (why, docs/workflow.md): cycles 5 - workflow/scripts/seed_power.py from the draft
# runs' seed-to-seed spreads gives a 2-sigma band of b of 0.25 with 5 seeds if the spreads
# halve in the paper box (4x the grains), < |1.9 - 1.2|/2 = 0.35, so the b verdict can fail;
# with the draft's own spreads 5 seeds give 0.75-0.89 and the page says "not resolved"
# (then more seeds, ~16: config/experiments-paper-cluster.yaml). Rotate 3: each seed is its own test (closed or open,
# delta_sigma_c bracket), judged per seed, so the verdict fails with one open jammed state.
name: experiments-paper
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
  discussion: results/experiments-paper/discussion.md   # hand-written, appended to the comparison
  # the paper's phi each phi here stands for, on the bulk scale of the stage-1 packings (the header;
  # the cycle phi were placed with the draft boxes' line, so they stand for slightly other values
  # than their lists' comments say): the comparison page names the paper's phi and recognises its
  # states (0.617, 0.606) by it
  paper_phi: [[0.7285, 0.655], [0.6954, 0.63], [0.6782, 0.617], [0.6729, 0.613], [0.669, 0.61], [0.6637, 0.606],
              [0.694, 0.629], [0.7019, 0.635], [0.7097, 0.641], [0.7145, 0.644], [0.7176, 0.647], [0.7208, 0.649],
              [0.7223, 0.65], [0.7239, 0.652], [0.7255, 0.653], [0.7286, 0.655], [0.7333, 0.659]]
  phi_scale:               # the fallback where the tables lack the packings' scales (they have them)
    source: "stage 1's 100 packings of this config (results/experiments-paper/summaries, jammap.phi_scales)"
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
    # the paper gives no rotation rate: at 0.6782 the states stick for 220-520 tau between slips
    # (the settle probe), and a test of period 200 (60 + 400 + 20 tau after the settle) outlasts
    # most quiet spells. The same settled states are tested again with turns of 50 tau (180 tau
    # after the settle): the threshold series, the paths' delta_sigma and the control
    short_period: {phi: [0.6782], period: 50}                                     # paper 0.617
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
    # paper 0.64 0.645 0.648, where the paper's eps_r > 0; here at the same distance below phi_j3 (at
    # the paper's values converted eps_r is zero, and the check could not fail)
    rate_check: {sigma_max: 5.0e-3, phi: [0.68, 0.687], factor: 2}
resources:
  mem_mb: 1000
