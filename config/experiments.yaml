# The paper's experiments (issue 7; docs/workflow.md, "The paper's experiments") sized
# for this 2-core machine: DRAFT fidelity (8 x 8 x 8 D slab, ~600 grains, k_n = 2e4,
# dt = t_c/25), 2 seeds, one turn of 50 tau per rotate run after 100 tau under sigma, cycle ramps of 20 tau. NOT paper-grade
# (docs/scene.md, fidelity presets): the numbers it makes are compared with the paper in
# results/paper-comparison.md with that caveat. About 25 min of 2 cores.
#   snakemake -s workflow/Snakefile --configfile config/experiments.yaml --profile workflow/profiles/local experiments
#
# phi: the paper's values are used unchanged (not mapped by distance to phi_J). The
# phi_J lines at sigma = 1e-2 are not measured at any fidelity here, and at sigma = 0.5
# the draft lines (phi_j1 ~ 0.582, phi_j2 ~ 0.60, phi_j3 ~ 0.63, results/tables) lie
# within ~0.01 of the regimes of the paper's Fig. 2 examples (0.578 Flow, 0.596 Flow & Jam,
# 0.629 Slip & Jam, 0.655 Jam), so a mapping would add a shift of unknown sign at least as
# large as the one it removes. Instead `open.phi` adds lower phi (0.59, 0.58) to find
# where the path opens at this fidelity, and the cycle sweeps span 0.60-0.66 so that
# phi_j3 of the residual strain is located at this fidelity rather than assumed.
name: experiments
results: results/experiments
fidelity: draft
# The grid is the force network's states (paper Fig. 3): constant sigma, jammed, then
# `jamana contacts` on the last snapshot. Same rules and paths as the phase sweep.
t_max: 60
grid:
  phi: [0.617]
  sigma: [0.01, 0.5]
  mu: [0.8]
  seeds: [1]
experiments:
  mu: 0.8
  comparison: results/paper-comparison.md
  discussion: results/experiments/discussion.md   # hand-written, appended to the comparison
  note: "machine config: draft fidelity (8x8x8 D), 2 seeds, 100 tau under sigma then 1 turn of 50 tau between 20 tau holds, cycle ramps of 20 tau; not paper-grade"
  phi_scale:               # results/plates/phi_scales.md, layer plates of roughness 0.2 (this config's)
    source: "results/plates/phi_scales.md, layer 0.2"
    bulk: [0.2529, 0.596, 0.0076]
    outer_centres: [0.0002, 0.908, 0.0001]
  hessian:             # the final states of the rotate paths at these phi (paper Sec. 3)
    phi: [0.655, 0.63]
    rattler_min_contacts: [2, 3]
  response:
    sigma: 0.01
    seeds: [1, 2]
    t_settle: 100       # jam under sigma alone: at sigma = 1e-2 a draft packing at phi = 0.617 slips
                        # ~0.28 D and stops only after ~70 tau (20 tau left it creeping: every path open)
    t_ramp: 5           # bring delta_sigma in smoothly (no ringing from a step)
    t_hold: 125         # 20 tau at sigma + delta_sigma before theta turns, 20 after (t_after): rows
                        # at constant stress on both sides of the turn for --smooth (x2 at the
                        # rate check's period). With 1 tau after it, phi = 0.655 read "open"
                        # (gap 0.24-0.34, the ringing leaking into the end points); with 20, closed
    period: 50          # the analysis engineer: G and max|xi| agree at period 50 and 100 (draft, phi = 0.66)
    turns: 1
    t_after: 20
    smooth: 10          # jamana response --smooth: removes plate ringing, T << period
    paths: {phi: [0.655, 0.63, 0.617, 0.613, 0.61], delta_sigma: 1.0e-4}
    # The threshold at the paper's 0.617 and at 0.63: at this fidelity the states at
    # phi <= 0.617 still creep intermittently under sigma = 1e-2 after 100 tau (slip events
    # of ~1e-3 D, far above the 1e-7 D response), while 0.63 is jammed within a few tau. So
    # 0.63 is the first phi whose jammed state can be probed at all: a mapping by state.
    threshold: {phi: [0.617, 0.63], delta_sigma: [1.0e-3, 5.0e-3, 1.0e-2, 2.5e-2, 5.0e-2, 7.5e-2, 1.0e-1]}
    open: {phi: [0.606, 0.59], delta_sigma: 1.0e-4}
    rate_check: {phi: [0.617, 0.63], delta_sigma: 1.0e-4, period_factor: 2}
  cycle:
    seeds: [1, 2]
    t_ramp: 20          # 0 -> sigma_m in 20 tau, back in 20 tau
    t_after: 15         # jamana cycle averages the last 10 tau
    sweeps:
      # 0.622-0.628: the residual strain vanishes between 0.62 and 0.63 at this fidelity
      # (one grain changes phi by 1e-3 in the 8x8x8 box)
      - {sigma_max: 5.0e-4, phi: [0.60, 0.61, 0.62, 0.625, 0.63, 0.635, 0.64, 0.645, 0.65, 0.655]}
      - {sigma_max: 5.0e-3, phi: [0.60, 0.61, 0.62, 0.622, 0.625, 0.628, 0.63, 0.635, 0.64, 0.645, 0.65, 0.655, 0.66]}
      - {sigma_max: 5.0e-2, phi: [0.62, 0.63, 0.64, 0.65, 0.66]}
      # larger sigma_m for the visco-elastic to plastic crossover (Fig. 9): at this fidelity
      # phi >= 0.63 is Jam even at sigma = 0.5 (results/tables/phase_lines.md)
      - {sigma_max: 0.5, phi: [0.63, 0.64, 0.65, 0.66]}
    rate_check: {sigma_max: 5.0e-3, phi: [0.62, 0.64], factor: 2}
