"""The settle of one rotate run, from its plate series (rule rotate_settle; one small JSON
per run, so the tables need no run file for it): whether the state had stopped under sigma
alone before delta_sigma came in."""
import json

import h5py
import numpy as np


def settle_creep(path, t_settle, smooth):
    """Under sigma alone, before delta_sigma: plate displacement over [t_settle - 5, t_settle]
    (creep), slip over [0, t_settle], and the peak-to-peak of the plate position low-passed
    like jamana's --smooth (two moving averages `smooth` long) over the last 40 tau of
    t_settle (the ringing and creep that the filtered path still carries)."""
    with h5py.File(path, "r") as f:
        t = f["/observables/plate_position/time"][()]
        x = f["/observables/plate_position/value"][()]
        # a settle until arrested ended later than t_settle: delta_sigma came in then
        summary = json.loads(f["/jammap"].attrs["summary"]) if "summary" in f["/jammap"].attrs else {}
    t_settle = float(summary.get("settle_end", t_settle))
    x = x.reshape(len(t), -1)
    at = lambda s: x[min(np.searchsorted(t, s), len(t) - 1)]  # noqa: E731
    slip = float(np.linalg.norm(at(t_settle) - at(0.0)))
    m = (t >= max(0.0, t_settle - 40)) & (t <= t_settle)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    n = max(1, int(round(smooth / dt)))
    creep = noise = float("nan")
    if m.sum() > 2 * n + 2:
        k = np.ones(n) / n
        lp = np.array([np.convolve(np.convolve(x[m, i], k, "valid"), k, "valid") for i in range(2)])
        # creep: the net drift of the low-passed position over the last 5 tau of the window
        # (ringing of period < smooth/2 removed); noise: its peak-to-peak over the window
        # about the straight line from start to end (what the filter leaves that is not drift)
        tl = np.linspace(0.0, 1.0, lp.shape[1])
        last = max(1, int(round(5.0 / dt)))
        creep = float(np.linalg.norm(lp[:, -1] - lp[:, -1 - min(last, lp.shape[1] - 1)]))
        resid = lp - (lp[:, :1] + np.outer(lp[:, -1] - lp[:, 0], tl))
        noise = float(np.hypot(*[np.ptp(c) for c in resid]))
    return creep, slip, noise, t_settle


def settle_summary(path, t_settle, smooth):
    """The per-run settle file: creep/slip/noise (D), the settle's end and how it ended."""
    creep, slip, noise, end = settle_creep(path, t_settle, smooth)
    with h5py.File(path, "r") as f:
        summary = json.loads(f["/jammap"].attrs["summary"]) if "summary" in f["/jammap"].attrs else {}
    # NaN (a settle too short for the filter) is written as NaN: Python's json reads it back
    return {"creep_5tau": creep, "slip": slip, "noise": noise, "settle_end": end,
            "settle_arrested": summary.get("settle_arrested"), "smooth": smooth,
            "what": "plate under sigma alone: creep = low-passed drift over the last 5 tau of the settle, "
                    "slip = displacement from t = 0, noise = low-passed peak-to-peak about a line over its last 40 tau (D)"}
