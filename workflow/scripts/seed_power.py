"""How many seeds the Fig. 8 verdict (b of eps_r = a (phi_j3 - phi)^b) needs to be able to
fail, from the draft runs' seed-to-seed spreads (issue 20, item 1):

    /usr/bin/python3 workflow/scripts/seed_power.py [results/experiments/tables/cycle_runs.csv]

Measured from the draft sweep at sigma_m = 5e-3: (1) the scatter of ln eps_r between seeds
at the phi where every seed slips (eps_r > 1e-3), (2) the scatter of each seed's phi_j3
bracket (largest phi with eps_r > 1e-3). A Monte Carlo then draws n seeds of
eps_r = a (phi_j3,s - phi)^b e^noise at phi_j3 - {0.02 ... 0.002} (the paper's spacing below
its phi_j3) with b = 1.2 and b = 1.9, fits all seeds together (one phi_j3, a, b) and reports
the 2-sigma band of b over the draws. The verdict can fail when that band is below
|1.9 - 1.2|/2 = 0.35. The paper-box column divides both spreads by 2 (4x the grains of the
draft box: 1/sqrt(4)), an assumption, not a measurement."""
import sys

import numpy as np
import pandas as pd
from scipy.optimize import curve_fit

path = sys.argv[1] if len(sys.argv) > 1 else "results/experiments/tables/cycle_runs.csv"
d = pd.read_csv(path, comment="#")
x = d[(d.sigma_m == 5e-3) & (d.ramp_time == d.ramp_time.min())]
wide = x.pivot(index="phi", columns="seed", values="residual_strain")
slipping = wide[(wide > 1e-3).all(axis=1)]
ln_sd = float(np.log(slipping).std(axis=1, ddof=1).mean())
brackets = [g[g.residual_strain > 1e-3].phi.max() for _, g in x.groupby("seed")]
pj_sd = float(np.std(brackets, ddof=1))
print(f"draft spreads ({path}): sd of ln eps_r between seeds {ln_sd:.3f} over {len(slipping)} phi; "
      f"phi_j3 brackets per seed {brackets} -> sd {pj_sd:.4f}")

rng = np.random.default_rng(20)
offsets = np.array([0.02, 0.015, 0.01, 0.007, 0.005, 0.003, 0.002])


def model(phi, la, pj, b):
    return la + b * np.log(np.clip(pj - phi, 1e-6, None))


def band(n, b_true, ln_s, pj_s, draws=200):
    bs = []
    for _ in range(draws):
        phis, ys = [], []
        for _s in range(n):
            pj = 0.65 + rng.normal(0, pj_s)
            phi = 0.65 - offsets
            keep = pj - phi > 0
            phis.append(phi[keep])
            ys.append(np.log(60) + b_true * np.log(pj - phi[keep]) + rng.normal(0, ln_s, keep.sum()))
        phi, y = np.concatenate(phis), np.concatenate(ys)
        try:
            p, _ = curve_fit(model, phi, y, p0=[np.log(60), 0.6505, b_true],
                             bounds=([-10, phi.max() + 1e-5, 0.1], [20, 0.7, 5]), maxfev=5000)
            bs.append(p[2])
        except RuntimeError:
            bs.append(np.nan)
    bs = np.array(bs)
    return 2 * np.nanstd(bs), np.isnan(bs).mean()


print("| seeds | 2σ band of b, draft spreads (b = 1.2 / 1.9) | paper box (spreads / 2) |")
print("|---|---|---|")
for n in (2, 3, 5, 8, 12, 16):
    a = [band(n, b, ln_sd, pj_sd)[0] for b in (1.2, 1.9)]
    p = [band(n, b, ln_sd / 2, pj_sd / 2)[0] for b in (1.2, 1.9)]
    print(f"| {n} | {a[0]:.2f} / {a[1]:.2f} | {p[0]:.2f} / {p[1]:.2f} |")
