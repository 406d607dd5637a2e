"""Rows of `jamana early-stop` outputs (tables/early_stop.csv and the accuracy study)."""
import pandas as pd

from .paths import params_of
from .tables import load_json


def rows(paths):
    """One row per output: the run's parameters, both regimes, the stop time, the
    simulated time saved and what moved."""
    out = []
    for path in paths:
        e = load_json(path)
        out.append({**params_of(path), "regime_full": e["full"]["regime"], "regime_stopped": e["stopped"]["regime"],
                    "same_regime": e["same_regime"], "stop_time": e["stop_time"], "run_until": e["run_until"],
                    "saved_time": e["saved_time"], "t_jam_full": e["full"]["t_jam"],
                    "delta_t_jam": e["delta_t_jam"], "delta_slip_strain": e["delta_slip_strain"]})
    df = pd.DataFrame(out).sort_values(["mu", "sigma", "phi", "seed"]).reset_index(drop=True)
    for c in ("delta_t_jam", "delta_slip_strain", "stop_time", "t_jam_full"):
        df[c] = pd.to_numeric(df[c])
    return df
