"""results/accuracy/accuracy.{csv,md} and early_stop.csv: for each knob setting, its
error against the reference at the contact, static and phase levels, and its cost
(docs/accuracy.md). Reads only the files of the previous stages: jamana outputs and
the /jammap/timing of the run files."""
import math
import os
import re
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(__file__))
from jammap.rule import start  # noqa: E402
from jammap import early_stop, provenance  # noqa: E402
from jammap.accuracy import PHASE_KNOBS  # noqa: E402
from jammap.paths import params_of  # noqa: E402
from jammap.provenance import jamsim_timing  # noqa: E402
from jammap.tables import atomic_write, load_json  # noqa: E402

sm = start(snakemake)  # noqa: F821  (injected by Snakemake)

SETTING_RE = re.compile(r"/(?P<knob>reference|" + "|".join(PHASE_KNOBS) + r")~(?P<value>[^/]+?)(?=/|\.collision\.json$)")
REF = sm.params.reference
REF_STATIC = sm.params.static_reference


def setting_of(path):
    m = SETTING_RE.search(path)
    if not m:
        raise ValueError(f"{path}: no knob~value in the path")
    return m["knob"], m["value"]


def cost_of(paths):
    """jamsim seconds and particle-steps of run files (jammap.provenance.jamsim_timing)."""
    timings = [jamsim_timing(p) for p in paths]
    return sum(t[0] for t in timings), sum(t[1] for t in timings)


rows = {}


def row(knob, value):
    """One row per (knob, value); ("reference", "0") is the setting with every knob at its reference."""
    key = (knob, value)
    if key not in rows:
        rows[key] = {"knob": knob, "value": value}
    return rows[key]


# --- contact level: collisions ------------------------------------------------------
for path in sm.input.contact:
    knob, value = setting_of(path)
    kind = "damped" if "/damped/" in path else "undamped"
    c = load_json(path)
    r = row(knob, value)
    if kind == "damped":
        r["contact_e_exact"] = c["restitution_exact"]
        r["contact_e_bias"] = c["restitution_bias"]
        r["contact_e_max_error"] = c["restitution_max_error"]
    else:
        r["contact_energy_max_error"] = c["energy_max_error"]

# --- static level: G and force balance ----------------------------------------------
static = {}
for path in sm.input.static:
    knob, value = setting_of(path)
    static.setdefault((knob, value), {})[os.path.basename(path)] = load_json(path)
for path in sm.input.static_runs:
    knob, value = setting_of(path)
    static[(knob, value)]["cost"] = cost_of([path])
G_ref = static[("reference", "0")]["response.json"]["modulus"]
for (knob, value), s in static.items():
    r = row(knob, value)
    resp, cont = s["response.json"], s["contacts.json"]
    r["static_G"] = resp["modulus"]
    r["static_G_spread"] = resp.get("modulus_spread")
    r["static_G_rel_error"] = resp["modulus"] / G_ref - 1
    # G scales with the contact stiffness: G/k_n shows what a softer k_n changes beyond that.
    k_n = float(value) if knob == "k_n" else sm.params.preset_k_n.get(value, REF["k_n"]) if knob == "preset" \
        else REF["k_n"]
    r["static_G_over_kn"] = resp["modulus"] / k_n
    r["static_G_over_kn_rel_error"] = r["static_G_over_kn"] / (G_ref / REF["k_n"]) - 1
    r["static_closed"] = resp["closed"]
    r["static_max_abs_xi"] = resp["max_abs_xi"]
    r["static_force_balance"] = cont["force_balance"]["mean_relative"]
    r["static_cpu_s"], r["static_particle_steps"] = s["cost"]

# --- phase level: regimes paired with the reference, and the lines -------------------
def regimes(knob, value):
    out = {}
    for path in sm.input.phase_classified:
        k, v = setting_of(path)
        if (k, v) == (knob, value) or (knob == "reference" and k == "reference"):
            p = params_of(path)
            out[(p["phi"], p["sigma"], p["mu"], p["seed"])] = load_json(path)["regime"]
    return out


reference_regimes = regimes("reference", "0")
runs_by_setting = {tuple(k.split("~", 1)): v for k, v in sm.params.phase_runs.items()}

LINES = ("phi_j1", "phi_j2", "phi_j3")
phase_ref = None
phase = {}
for path in sm.input.phase:
    knob, value = setting_of(path)
    phase[(knob, value)] = load_json(path)
phase_ref = phase[("reference", "0")]


def line_values(diagram):
    """phi_j of the first (sigma, mu) line, with its error; None when not found."""
    if not diagram["lines"]:
        return {name: (None, None) for name in LINES}
    line = diagram["lines"][0]
    return {name: ((line[name]["phi"], line[name]["error"]) if line[name].get("found") else (None, None))
            for name in LINES}


ref_lines = line_values(phase_ref)
for (knob, value), diagram in phase.items():
    r = row(knob, value)
    if knob == "seeds":  # the same runs, fewer of them: only the lines can move
        changed, compared = None, diagram["runs"]
    else:
        mine = regimes(knob, value)
        compared = sum(1 for k in mine if k in reference_regimes)
        changed = sum(1 for k, v in mine.items() if k in reference_regimes and reference_regimes[k] != v)
    r["phase_runs"] = compared
    r["phase_regime_changes"] = changed
    for name, (phi, err) in line_values(diagram).items():
        r[f"{name}"] = phi
        r[f"{name}_err"] = err
        ref_phi = ref_lines[name][0]
        r[f"{name}_shift"] = (phi - ref_phi) if phi is not None and ref_phi is not None else None
    if knob in ("reference", "dt_over_tc", "k_n", "skin", "box", "preset"):
        r["phase_cpu_s"], r["phase_particle_steps"] = cost_of(runs_by_setting.get((knob, value), []))
    elif knob == "t_max":
        # The reference runs cut at t_max: the cost scales with the simulated time.
        s, n = cost_of(runs_by_setting[("reference", "0")])
        r["phase_cpu_s"], r["phase_particle_steps"] = s * float(value) / REF["t_max"], n * float(value) / REF["t_max"]
    elif knob == "seeds":
        s, n = cost_of(runs_by_setting[("reference", "0")])
        r["phase_cpu_s"], r["phase_particle_steps"] = s * float(value) / REF["seeds"], n * float(value) / REF["seeds"]

# --- the early stop, judged on the reference runs ------------------------------------
early_df = early_stop.rows(sm.input.early_stop)
r = row("early", "1")
r["phase_runs"] = len(early_df)
r["phase_regime_changes"] = int((~early_df["same_regime"]).sum())
s, n = cost_of(runs_by_setting[("reference", "0")])
frac = 1 - early_df["saved_time"].sum() / early_df["run_until"].sum()
r["phase_cpu_s"], r["phase_particle_steps"] = s * frac, n * frac

# --- write -----------------------------------------------------------------------------
df = pd.DataFrame(list(rows.values()))
# value: a number, or a preset's name (knob preset); empty for the reference
df["value"] = ["" if k == "reference" else (v if k == "preset" else float(v)) for k, v in zip(df["knob"], df["value"])]
df["is_reference"] = df["knob"] == "reference"
order = {"reference": 0, "dt_over_tc": 1, "k_n": 2, "skin": 3, "box": 4, "t_max": 5, "seeds": 6, "early": 7,
         "preset": 8}
df["_order"] = df["knob"].map(order)
df["_num"] = [v if isinstance(v, float) else math.nan for v in df["value"]]
df = df.sort_values(["_order", "_num", "value"], key=lambda c: c.astype(str) if c.name == "value" else c)
df = df.drop(columns=["_order", "_num"]).reset_index(drop=True)

prov = load_json(sm.input.runs_provenance)
prov["config_name"] = sm.params.config["name"]
total_cpu = float(df.get("static_cpu_s", pd.Series(dtype=float)).fillna(0).sum()
                  + df.get("phase_cpu_s", pd.Series(dtype=float)).where(
                      df["knob"].isin(["reference", "dt_over_tc", "k_n", "skin", "box", "preset"])).fillna(0).sum())
reference_text = ", ".join(f"{k} = {v}" for k, v in REF.items()) + f"; static level box l_x = {REF_STATIC['box']}"
header = provenance.lines(prov) + [
    f"accuracy study: reference {reference_text}; jamsim CPU of the study's own simulations {total_cpu:.0f} s "
    f"(phase-level reference runs included; packings and collisions not counted)",
    "levels: contact = collisions (contact_*), static = one jammed state under a rotating perturbation "
    "(static_*), phase = the grid's runs paired with the reference runs (phase_*, phi_j*)",
]
csv_text = "".join(f"# {line}\n" for line in header) + df.to_csv(index=False)
atomic_write(sm.output.csv, csv_text)
early_text = "".join(f"# {line}\n" for line in header[:-1]) + early_df.to_csv(index=False)
atomic_write(sm.output.early_csv, early_text)


def fmt(x, spec=".3g"):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if isinstance(x, bool):
        return "yes" if x else "no"
    return format(x, spec)


md = ["# Accuracy against cost", ""] + [f"- {line}" for line in header] + [""]
md.append("| knob | value | e bias | e max err | energy err | G | G/k_n | G/k_n err | force bal. | "
          "regime changes | φ_j1 shift | φ_j2 shift | φ_j3 shift | static CPU s | phase CPU s |")
md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for _, r in df.iterrows():
    def g(k):
        return r[k] if k in r and not (isinstance(r[k], float) and math.isnan(r[k])) else None
    runs, changed = g("phase_runs"), g("phase_regime_changes")
    changes = "–" if runs is None else (f"same runs ({int(runs)})" if changed is None else f"{int(changed)}/{int(runs)}")
    shown = "all reference" if r["knob"] == "reference" else (r["value"] if r["knob"] == "preset" else fmt(g("value")))
    md.append(f"| {r['knob']} | {shown} | "
              f"{fmt(g('contact_e_bias'), '.2e')} | {fmt(g('contact_e_max_error'), '.2e')} | "
              f"{fmt(g('contact_energy_max_error'), '.2e')} | {fmt(g('static_G'), '.4g')} | "
              f"{fmt(g('static_G_over_kn'), '.3f')} | {fmt(g('static_G_over_kn_rel_error'), '+.4f')} | "
              f"{fmt(g('static_force_balance'), '.2e')} | {changes} | "
              f"{fmt(g('phi_j1_shift'), '+.4f')} | {fmt(g('phi_j2_shift'), '+.4f')} | {fmt(g('phi_j3_shift'), '+.4f')} | "
              f"{fmt(g('static_cpu_s'), '.0f')} | {fmt(g('phase_cpu_s'), '.0f')} |")
n_early = len(early_df)
md += ["", f"Early stop (rule `displacement`, judged on the {n_early} reference runs with `jamana early-stop`): "
       f"{early_df['saved_time'].sum():.0f} of {early_df['run_until'].sum():.0f} τ simulated time saved "
       f"({100 * early_df['saved_time'].sum() / early_df['run_until'].sum():.0f} %), "
       f"{int((~early_df['same_regime']).sum())} classifications changed, "
       f"max |Δt_jam| {early_df['delta_t_jam'].abs().max():.3g} τ. Per run: early_stop.csv.", ""]
atomic_write(sm.output.md, "\n".join(md))
