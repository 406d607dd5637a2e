"""results/accuracy/lines.{csv,md,png}: each setting's lines against the reference's, with
the CPU they cost (docs/accuracy.md, "What accuracy costs at the level of the lines")."""
import hashlib
import math
import os

import pandas as pd

from jammap import accuracy_lines as al
from jammap import provenance
from jammap.tables import atomic_savefig, atomic_write, csv_text, md_header

GOAL_SHIFT, GOAL_COST = 0.005, 0.2  # issue "What accuracy costs": every line within 0.005, <= 1/5 of the cost


def all_rows(study, jamana):
    """Every setting's rows; cpu_core_seconds is the quiet-machine estimate when every
    setting is calibrated (jammap/accuracy_lines_calibrate.py), else the loaded getrusage
    CPU (never a mix: a ratio of the two would mean nothing). Returns (rows, which)."""
    rows = []
    for name in study["settings"]:
        rows += al.setting_rows(study, jamana, name)
    for t in study.get("t_max_replay", []):
        rows += al.setting_rows(study, jamana, study["reference"], t_max=t)
    df = pd.DataFrame(rows)
    quiet = not df.empty and df.cpu_quiet_seconds.notna().all()
    df["cpu_core_seconds"] = df.cpu_quiet_seconds if quiet else df.cpu_loaded_seconds
    return df, ("quiet" if quiet else "loaded")


def with_shifts(df, reference):
    ref = df[df.setting == reference].set_index(["sigma", "mu", "line"])
    out = []
    for _, r in df.iterrows():
        key = (r.sigma, r.mu, r.line)
        if key not in ref.index:
            continue
        R = ref.loc[key]
        out.append(dict(r, shift=r.phi - R.phi, shift_se=math.hypot(r.se, R.se),
                        cost_ratio=r.cpu_core_seconds / R.cpu_core_seconds if R.cpu_core_seconds else float("nan"),
                        steps_ratio=r.particle_steps / R.particle_steps if R.particle_steps else float("nan"),
                        run_cost_ratio=(r.cpu_core_seconds / r.runs) / (R.cpu_core_seconds / R.runs)
                        if R.cpu_core_seconds and r.runs else float("nan")))
    df = pd.DataFrame(out)
    df["pareto"] = False
    for (sigma, mu, line), g in df.groupby(["sigma", "mu", "line"]):
        for i, r in g.iterrows():
            dominated = ((g.cost_ratio <= r.cost_ratio) & (g["shift"].abs() <= abs(r["shift"]))
                         & ((g.cost_ratio < r.cost_ratio) | (g["shift"].abs() < abs(r["shift"])))).any()
            df.loc[i, "pareto"] = not dominated
    return df


def goal(df, reference):
    """Settings whose every line is within GOAL_SHIFT at <= GOAL_COST of the cost, and for each
    other setting the line that breaks it."""
    verdicts = []
    for setting, g in df[df.setting != reference].groupby("setting", sort=False):
        worst = g.loc[g["shift"].abs().idxmax()]
        cost = g.cost_ratio.max()
        resolved = (g["shift"].abs() + 2 * g.shift_se <= GOAL_SHIFT).all()
        within = (g["shift"].abs() <= GOAL_SHIFT).all()
        verdicts.append({"setting": setting, "cost_ratio": cost, "within": bool(within), "resolved": bool(resolved),
                         "meets": bool(within and cost <= GOAL_COST), "worst_line": worst.line,
                         "worst_shift": worst["shift"], "worst_shift_se": worst.shift_se})
    return verdicts


def calibration_line(study):
    from jammap import accuracy_lines_calibrate as calibration

    cal = calibration.load(study)
    sample = next(iter(cal["settings"].values()))
    loads = [x for s in cal["settings"].values() for k in ("runs", "prepares") for m in s[k] for x in m["load_average"]]
    return (f"{os.path.relpath(calibration.path_of(study), study['results'])} under {study['results']}: "
            f"{sample['jamsim']}, {sample['cpu']}, 1-minute load average {min(loads):.2f}-{max(loads):.2f} "
            f"during the measurements")


def calibration_table(study):
    from jammap import accuracy_lines_calibrate as calibration

    cal = calibration.load(study)
    md = ("\n## CPU per particle-step on a quiet machine (the calibration)\n\n"
          "Short runs (stop.t_max below, no early stop) from the packings of each setting's own finished runs, "
          "and full prepares, each repeated; the median. A run's quiet CPU is its particle-steps x the rate "
          "interpolated at its phi; the spread says how much that weighting can matter.\n\n"
          "| setting | runs: phi → ns/particle-step | prepare ns/particle-step | spread over phi |\n|---|---|---|---|\n")
    for name in study["settings"]:
        c = cal["settings"].get(name)
        if c is None:
            continue
        runs = ", ".join(f"{m['phi']:g} → {m['ns_per_particle_step']:.1f}" for m in sorted(c["runs"], key=lambda m: m["phi"]))
        md += (f"| {name} | {runs} (t_max {c['runs'][0]['t_max']:g} τ) | {calibration.prepare_rate(c):.1f} | "
               f"{100 * calibration.spread(c):.0f} % |\n")
    return md


def figure(df, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lines = list(al.LINES)
    fig, axes = plt.subplots(1, len(lines), figsize=(4.2 * len(lines), 3.8), sharey=True)
    floor = 1e-4
    for ax, line in zip(axes, lines):
        g = df[df.line == line].sort_values("cost_ratio")
        for _, r in g.iterrows():
            y = max(abs(r["shift"]), floor)
            ax.errorbar(r.cost_ratio, y, yerr=[[min(r.shift_se, y - floor * 0.5)], [r.shift_se]], fmt="o",
                        color="C3" if r.pareto else "C0", capsize=2)
            ax.annotate(r.setting, (r.cost_ratio, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        front = g[g.pareto].sort_values("cost_ratio")
        ax.plot(front.cost_ratio, [max(abs(s), floor) for s in front["shift"]], "-", color="C3", lw=1,
                label="Pareto front")
        ax.axhline(GOAL_SHIFT, color="0.5", ls=":", lw=1)
        ax.axvline(GOAL_COST, color="0.5", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(line)
        ax.set_xlabel("CPU cost / reference")
    axes[0].set_ylabel("|line shift| vs reference (φ)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    atomic_savefig(fig, path)


def write(study, study_path, jamana, root):
    df, which = all_rows(study, jamana)
    if df.empty:
        print("accuracy_lines: no finished runs yet; nothing to tabulate")
        return 1
    reference = study["reference"]
    df = with_shifts(df, reference)
    os.makedirs(study["tables"], exist_ok=True)
    with open(study_path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()[:12]
    builds = sorted({b for s in df.jamsim for b in s.split(", ")})
    cpu = df.drop_duplicates("setting")
    measured = cpu[~cpu.setting.str.contains(r"-t\d")]
    header = [f"config: {os.path.relpath(study_path, root)} ({study['name']}, sha256 {sha}; per-setting mapping configs in "
              f"{study['results']}/configs/)",
              f"versions: jamsim {', '.join(builds)} (as the run ledger records it); jamana "
              f"{provenance.tool_version(jamana, 'jamana')}; repository {provenance.repository_version(root)}",
              f"cpu time: {measured.cpu_loaded_seconds.sum():.1f} s in jamsim over {int(measured.runs.sum())} runs "
              f"and their packings (user + system seconds of each jamsim process, getrusage, on cores shared with "
              f"other work: cpu_loaded_seconds); the t_max replays are the reference's runs, their cost its CPU x "
              f"the simulated-time fraction",
              (f"cpu_core_seconds: the quiet-machine CPU, sum of each run's and packing's exact particle-steps x "
               f"the setting's CPU per particle-step measured on a quiet machine ({calibration_line(study)}); "
               f"cost_ratio uses it"
               if which == "quiet" else
               "cpu_core_seconds: the loaded getrusage CPU (no quiet-machine calibration for every setting: "
               "run `accuracy_lines.py calibrate` on a quiet machine); cost_ratio uses it"),
              f"reference: {reference}; shift = phi - phi(reference), shift_se = sqrt(se^2 + se_ref^2); "
              f"cost_ratio = CPU / CPU(reference) of the whole mapping (runs and packings)"]
    columns = ["setting", "sigma", "mu", "line", "phi", "se", "shift", "shift_se", "cpu_core_seconds",
               "cpu_loaded_seconds", "particle_steps", "cost_ratio", "steps_ratio", "run_cost_ratio", "runs", "t_max", "pareto"]
    atomic_write(os.path.join(study["tables"], "lines.csv"), csv_text(df[columns], header, "line-level accuracy study"))
    md = md_header("What accuracy costs at the level of the lines", header)
    md += ("| setting | σ | line | φ | se | shift | ± | CPU s | loaded CPU s | particle-steps | cost ratio | "
           "per-run cost ratio | runs | Pareto |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for _, r in df.iterrows():
        md += (f"| {r.setting} | {r.sigma:g} | {r.line} | {r.phi:.4f} | {r.se:.4f} | {r['shift']:+.4f} | "
               f"{r.shift_se:.4f} | {r.cpu_core_seconds:.0f} | {r.cpu_loaded_seconds:.0f} | "
               f"{r.particle_steps:.3g} | {r.cost_ratio:.3f} | "
               f"{r.run_cost_ratio:.3f} | "
               f"{int(r.runs)} | {'yes' if r.pareto else ''} |\n")
    md += (f"\n## The goal: every line within {GOAL_SHIFT} of the reference's at ≤ {GOAL_COST:g} of its cost\n\n"
           "| setting | cost ratio | all lines within | resolved (abs(shift) + 2 se ≤ goal) | meets the goal (point estimates) | "
           "worst line | its shift |\n|---|---|---|---|---|---|---|\n")
    for v in goal(df, reference):
        md += (f"| {v['setting']} | {v['cost_ratio']:.3f} | {'yes' if v['within'] else 'no'} | "
               f"{'yes' if v['resolved'] else 'no'} | {'yes' if v['meets'] else 'no'} | {v['worst_line']} | "
               f"{v['worst_shift']:+.4f} ± {v['worst_shift_se']:.4f} |\n")
    if which == "quiet":
        md += calibration_table(study)
    atomic_write(os.path.join(study["tables"], "lines.md"), md)
    figure(df, os.path.join(study["tables"], "lines.png"))
    print(f"accuracy_lines: wrote {study['tables']}/lines.csv, lines.md, lines.png ({len(df)} rows)")
    return 0
