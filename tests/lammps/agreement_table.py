"""docs/validation.md's "Measured agreement" table, written from one run of
compare_lammps.py (`--table docs/validation.md`) instead of copied by hand: the page's
block 'agreement' (tools/marked_block.py) holds the command, the versions (jamsim's own,
LAMMPS', and the repository revision of the code, as every results table names it) and
the numbers of that run."""
import datetime
import itertools
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from jammap import provenance  # noqa: E402

BLOCK = "agreement"
SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def sci(x, digits=2):
    """2.5e-15 -> 2.5·10⁻¹⁵ (the page's notation); numbers in [0.01, 1000) stay plain."""
    if x == 0:
        return "0"
    if 1e-2 <= abs(x) < 1e3:
        return "%.*g" % (digits, x)
    mantissa, exponent = ("%.*e" % (digits - 1, x)).split("e")
    return "%s·10%s" % (mantissa.replace("-", "−"), str(int(exponent)).translate(SUPERSCRIPT))


def phases_text(phases):
    """'sssSSs' -> '3 stuck → 2 sliding at the cap → 1 stuck'."""
    names = {"s": "stuck", "S": "sliding at the cap"}
    return " → ".join("%d %s" % (len(list(run)), names[k]) for k, run in itertools.groupby(phases))


def markdown(a, b, c, args, lammps, total_seconds, thresholds):
    jamsim_version = subprocess.run([args.jamsim, "--version"], text=True, capture_output=True).stdout.strip()
    rows = c["force_rows"]
    fi, ti = max(r["f_inner"] for r in rows), max(r["t_inner"] for r in rows)
    fa, ta = max(r["f_all"] for r in rows), max(r["t_all"] for r in rows)
    fu, tu = max(r["f_ulps"] for r in rows), max(r["t_ulps"] for r in rows)
    t_jamsim = c["seconds"][1] + a["seconds"][0] + b["seconds"][0]
    t_lammps = c["seconds"][2] + a["seconds"][1] + b["seconds"][1]
    de = abs(a["e_jamsim"] - a["e_lammps"])
    e_text = ("%.9f in both (difference %s)" % (a["e_jamsim"], sci(de)) if "%.9f" % a["e_jamsim"] == "%.9f" % a["e_lammps"]
              else "jamsim %.9f, LAMMPS %.9f (difference %s)" % (a["e_jamsim"], a["e_lammps"], sci(de)))
    st, dx, dv, pr, disp = c["final"]
    out = [
        "Command: `/usr/bin/python3 tests/lammps/compare_lammps.py --jamsim build/engine/jamsim --table docs/validation.md`",
        "(%s, Debian; %s; repository %s; %s UTC)."
        % (lammps, jamsim_version, provenance.repository_version(ROOT),
           datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M")),
        "Total %.0f s of wall clock, of which LAMMPS took %.1f s and jamsim %.1f s. Written by that"
        % (total_seconds, t_lammps, t_jamsim),
        "command; do not edit by hand.",
        "",
        "| quantity | jamsim vs LAMMPS |",
        "|---|---|",
        "| (a) force, max relative over the %d contact steps | %s |" % (a["contact_steps"], sci(a["force"])),
        "| (a) x, v, ω, max | %s |" % sci(a["state"]),
        "| (a) restitution | %s; analytic 0.883133, so %s from the first-order dashpot |"
        % (e_text, sci(a["e_jamsim"] - 0.883133)),
        "| (b) force / torque, max relative over %d contact steps | %s / %s |" % (b["contact_steps"], sci(b["force"]), sci(b["torque"])),
        "| (b) x, v, ω | %s |" % sci(b["state"]),
        "| (b) phases | %s |" % phases_text(b["phases"]),
        "| (c) inner grains, steps 0–%d: force / torque, max relative | %s / %s (%s at step 0) |"
        % (rows[-1]["step"], sci(fi), sci(ti), sci(rows[0]["f_inner"])),
        "| (c) all grains, steps 0–%d: force / torque, max relative | %s / %s |" % (rows[-1]["step"], sci(fa), sci(ta)),
        "| (c) all grains, error per contact in k_n·ULP | ≤ %.2f (force), ≤ %.2f (torque) |" % (fu, tu),
        "",
        "Trajectories of (c). The step is the first one at which the difference exceeds each",
        "threshold:",
        "",
        "| | " + " | ".join(sci(th, 1).replace("1·", "") for th in thresholds) + " |",
        "|---|" + "---|" * len(thresholds),
    ]

    def crossing(d):
        return " | ".join(str(d[th]) if d[th] is not None else "> %d" % args.steps for th in thresholds)

    out += [
        "| grain positions, max \\|Δx\\|/D (sampled every %d steps) | %s |" % (args.dump_every, crossing(c["pos_exceed"])),
        "| plate displacement, relative (every step) | %s |" % crossing(c["plate_exceed"]),
        "",
        "At step %d the plate has moved %s D and the two codes differ by %s of that." % (st, sci(disp), sci(pr, 1)),
        "The largest grain separation is %s D. The separation grows as exp(t/%.2g τ) from" % (sci(dx, 1), c["efold"]),
        "~10⁻¹⁶: round-off is amplified by the chaotic granular flow.",
    ]
    return "\n".join(out) + "\n"
