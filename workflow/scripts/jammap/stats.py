"""Values over seeds (docs/workflow.md, "Uncertainties and agreement")."""
import math

import numpy as np


def combine(values, errors):
    """Mean over seeds and its uncertainty sqrt(SEM^2 + mean(err)^2/n): the scatter over
    seeds and the mean within-run error both count (one seed has no SEM)."""
    v, e = np.asarray(values, float), np.asarray(errors, float)
    n = len(v)
    sem = v.std(ddof=1) / math.sqrt(n) if n > 1 else 0.0
    return float(v.mean()), float(math.sqrt(sem ** 2 + np.nanmean(e) ** 2 / n))


def paired_difference(a, b, value, error=None, min_seeds=1):
    """(seeds, mean, u) over seeds of b[value] - a[value] for the seeds in both: the same
    state measured two ways, so the difference has the change without the seed-to-seed
    scatter. Each difference's error is a[error] and b[error] in quadrature, or none (error
    None: u is the differences' SEM alone). (n, NaN, NaN) below min_seeds seeds."""
    both = a.merge(b, on="seed", suffixes=("", "_2"))
    if len(both) < max(min_seeds, 1):
        return len(both), float("nan"), float("nan")
    errors = ((both[error] ** 2 + both[error + "_2"] ** 2) ** 0.5) if error else [0.0] * len(both)
    return (len(both),) + combine(both[value + "_2"] - both[value], errors)


def agree(a, u_a, b, u_b):
    """Two values agree when |a - b| <= 2 sqrt(u_a^2 + u_b^2)."""
    return abs(a - b) <= 2 * math.hypot(u_a, u_b)


def robust_fit_error(err, chi2_per_dof, p16=float("nan"), p84=float("nan")):
    """A fitted parameter's error that does not trust the model blindly: the larger of the
    linearised error scaled by sqrt(chi2/dof) where that is above 1 (the points scatter more
    than their errors say) and half the bootstrap's 16-84 % range (NaN: not bootstrapped)."""
    scaled = err * max(1.0, math.sqrt(chi2_per_dof)) if chi2_per_dof == chi2_per_dof else err
    half = (p84 - p16) / 2
    return max(scaled, half) if half == half else scaled
