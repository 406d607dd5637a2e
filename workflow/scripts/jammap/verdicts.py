"""Verdicts that can fail (docs/workflow.md, "The paper's experiments"): a comparison says
"agrees" only where its uncertainty was small enough for it to have disagreed; otherwise
"not resolved", with the number; a difference beyond its error "disagrees" either way.
Used by workflow/scripts/paper_comparison.py."""
import math

from .tables import missing as nan

# A check of "unchanged" (a rate check) can only agree where it could have disagreed: the
# 2σ band of the difference must be narrower than RESOLUTION of the value.
RESOLUTION = 0.2


def unchanged(a, ea, b, eb):
    """(verdict, why) for two measurements that should be equal."""
    return unchanged_by(a - b, math.hypot(ea, eb), max(abs(a), abs(b)))


def unchanged_by(diff, err, scale, what="the difference"):
    """(verdict, why) for a difference that should be zero, with its error `err`, against
    the size `scale` of the values (a paired difference of the same states measured two
    ways has its own error, smaller than that of two independent means). A difference
    beyond its 2σ band disagrees however wide the band; within it, the check agrees only
    where the band is at most RESOLUTION of the value (else it could not have failed)."""
    if nan(diff) or nan(err) or nan(scale):
        return "not measured", f"{what} or its error is not a number"
    band = 2 * err
    scale = abs(scale)
    if abs(diff) > band:
        return "disagrees", f"{what} {diff:.2g}, beyond its 2σ band ±{band:.2g}"
    if not scale or band > RESOLUTION * scale:
        return ("not resolved", f"2σ band of {what} ±{band:.2g} is "
                + (f"{band / scale:.0%}" if scale else "all") + f" of the value (a check needs ≤ {RESOLUTION:.0%})")
    return "agrees", f"{what} {diff:.2g}, 2σ band ±{band:.2g} ({band / scale:.0%} of the value)"


def worst(*verdicts):
    """The verdict of a row made of several checks: any disagreement, else any unresolved."""
    for v in ("disagrees", "not resolved"):
        if v in verdicts:
            return v
    return "agrees"


def resolved(value, err, paper, tolerance, needed):
    """Agreement with a paper number by |ours − paper| ≤ max(2 err, tolerance), said only when
    2 err ≤ needed (the measurement could tell the paper's value from one `needed` away). A
    value farther than that from the paper's disagrees whatever its error: the check has
    failed, however coarse it was."""
    if nan(value) or nan(err):
        return "not measured"
    if abs(value - paper) > max(2 * err, tolerance):
        return "disagrees"
    if 2 * err > needed:
        return f"not resolved (2σ = {2 * err:.2g} > {needed:g})"
    return "agrees"
