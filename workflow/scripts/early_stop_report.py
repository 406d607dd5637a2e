"""tables/early_stop.{csv,md}: the early-stop rule judged on every run of the sweep
(jamana early-stop): stop time, simulated time saved, regime and t_jam with and without."""
import os
import sys


sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap import early_stop, provenance  # noqa: E402
from jammap.tables import atomic_write, load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)

df = early_stop.rows(sm.input.runs)
prov = load_json(sm.input.provenance)
saved, total = df["saved_time"].sum(), df["run_until"].sum()
changed = int((~df["same_regime"]).sum())
stopped = int(df["stop_time"].notna().sum())
summary = (f"rule displacement (band 1e-2 D, 10 tau, classify's arrest test): {stopped} of {len(df)} runs would "
           f"stop early; {saved:.0f} of {total:.0f} tau simulated time saved ({100 * saved / total:.0f} %); "
           f"{changed} classifications changed; max |delta t_jam| {df['delta_t_jam'].abs().max():.3g} tau; "
           f"max |delta slip strain| {df['delta_slip_strain'].abs().max():.3g}")
if sm.params.early:
    summary += " -- NOTE: this sweep ran with stop.early, so its runs are already stopped and nothing is left to save"
header = provenance.lines(prov) + [summary]
atomic_write(sm.output.csv, "".join(f"# {h}\n" for h in header) + df.to_csv(index=False))
by_regime = df.groupby("regime_full").agg(runs=("saved_time", "size"), stopped=("stop_time", "count"),
                                          saved_tau=("saved_time", "sum"), changed=("same_regime", lambda s: int((~s).sum())))
md = ["# Early stop judged on the sweep", ""] + [f"- {h}" for h in header] + ["", "| regime (full run) | runs | "
      "would stop early | τ saved | classifications changed |", "|---|---|---|---|---|"]
md += [f"| {k} | {int(r.runs)} | {int(r.stopped)} | {r.saved_tau:.0f} | {int(r.changed)} |" for k, r in by_regime.iterrows()]
late = df[df["delta_t_jam"].abs() > 0.1]
if len(late):
    md += ["", f"Runs whose t_jam moves by more than 0.1 τ (the plate slipped again after the stop would have fired; "
           f"the early-stopped run reports the first arrest): {len(late)}", "",
           "| φ | σ | seed | regime | stop time | t_jam full | Δt_jam | Δ slip strain |", "|---|---|---|---|---|---|---|---|"]
    md += [f"| {r.phi} | {r.sigma} | {r.seed} | {r.regime_full} | {r.stop_time:.2f} | {r.t_jam_full:.2f} | "
           f"{r.delta_t_jam:+.2f} | {r.delta_slip_strain:+.2g} |" for r in late.itertuples()]
atomic_write(sm.output.md, "\n".join(md) + "\n")
