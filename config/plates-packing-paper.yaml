# Stage 5 of the paper campaign (issue 20 item 2; config/experiments-paper.yaml): the lines at
# sigma = 0.5, mu = 0.8 at PAPER fidelity (16 x 16 x 8 D, k_n = 2e5, dt = t_c/50) with the
# plates the paper campaign uses (cut from a packing, 1 D thick), mapped to a precision of
# 0.003 within 48 runs. They are the second anchor of the phi scales: the paper's Fig. 2 puts
# phi = 0.578 in Flow, 0.596 in Flow & Jam, 0.629 in Slip & Jam and 0.655 in Jam at this
# (sigma, mu), beside Fig. 8's phi_j3 = 0.6495 of the stress cycles (stages 1-2). The draft
# mapping of the same plates (config/plates-packing.yaml, results/plates/plates.md) put the
# lines at 0.6386, 0.6598, 0.6827 on the scene's scale.
#   nice /usr/bin/python3 workflow/scripts/map.py --configfile config/plates-packing-paper.yaml --profile workflow/profiles/local --cores 2
# CPU: ~1.1 CPU-h expected (48 runs of at most 100 tau at 0.64-0.9 CPU-s per tau for flowing
# states, stage 1's measured cost; jammed runs stop early). Run in session 11 (jamsim 17618a4):
# 40 runs and their packings, 3755 CPU-s, stopped at the precision; the lines and what they say
# about the phi scales: results/plates/README.md, "At paper fidelity".
name: plates-packing-paper
results: results/plates/packing-paper
fidelity: paper
t_max: 100
map:
  precision: 0.003
  budget: {runs: 48}
  batch: 6
  phi_step: 0.0005
  # the draft lines of these plates, 0.64-0.68, and the stiffer contacts of the paper preset
  coarse: {phi: [0.62, 0.64, 0.66, 0.68, 0.7, 0.72], seeds: 2}
  targets:
    - {sigma: 0.5, mu: 0.8, phi: [0.6, 0.735]}
scene: {plates: {construction: packing, thickness: 1}}
classify: {}
repro:
  sample: 1
  seed: 0
