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


def agree(a, u_a, b, u_b):
    """Two values agree when |a - b| <= 2 sqrt(u_a^2 + u_b^2)."""
    return abs(a - b) <= 2 * math.hypot(u_a, u_b)
