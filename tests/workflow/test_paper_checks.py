#!/usr/bin/python3
"""paper_comparison.preparation_check (docs/workflow.md, "Fig. 8's φ_j3 is where the packings
jam as prepared") on made-up sweeps, and why_open and threshold_verdict (the fragility claim,
with the control: docs/workflow.md, "The control") and open_verdict (Fig. 6) on made-up rotate
runs, the Hessian row's
jammed states and the rotate rate check's paired verdicts: each agrees, disagrees and says
"not measured" when it should. No simulation. Run: /usr/bin/python3 tests/workflow/test_paper_checks.py"""
import os
import sys
import unittest

import pandas as pd

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
from paper_comparison import (hessian_state, hessian_verdict, jammed_states, open_verdict, preparation_check,  # noqa: E402
                              rate_check_verdicts, threshold_verdict, vanishing_check, why_open)

SLIP = 1e-4


def sweep(rows):
    """rows: (phi, seed, start contacts, eps_r)."""
    return pd.DataFrame(rows, columns=["phi", "seed", "start_contacts", "residual_strain"])


# two seeds: unjammed and slipping up to 0.694, jammed and elastic from 0.697 (seed 2: 0.699)
GOOD = [(0.69, 1, 0.0, 1e-2), (0.694, 1, 0.0, 1e-3), (0.697, 1, 5.5, 3e-7), (0.699, 1, 5.6, 1e-9),
        (0.69, 2, 0.0, 1e-2), (0.694, 2, 0.0, 1e-3), (0.697, 2, 0.01, 2e-6), (0.699, 2, 5.5, 1e-9)]


class PreparationCheck(unittest.TestCase):
    def test_agrees_where_phi_j3_meets_the_jamming_range(self):
        text, verdict = preparation_check(sweep(GOOD), 0.6942, 0.0001, SLIP)
        self.assertEqual(verdict, "agrees")
        self.assertIn("unjammed up to 0.694 and jammed from 0.699", text)
        self.assertIn("of the 3 runs that start jammed 0 slip; of the 5 that start unjammed 1 do not slip", text)

    def test_phi_j3_outside_the_range_disagrees(self):
        _, verdict = preparation_check(sweep(GOOD), 0.680, 0.001, SLIP)
        self.assertTrue(verdict.startswith("disagrees (φ_j3 outside"), verdict)

    def test_a_jammed_run_that_slips_disagrees(self):
        rows = GOOD[:3] + [(0.699, 1, 5.6, 5e-3)] + GOOD[4:]
        _, verdict = preparation_check(sweep(rows), 0.6942, 0.0001, SLIP)
        self.assertEqual(verdict, "disagrees (φ = 0.699 seed 1 start jammed and slip)")

    def test_not_measured(self):
        # every packing jammed: no side below the jamming point
        rows = [(p, s, 5.5, 1e-9) for p, s, _, _ in GOOD]
        _, verdict = preparation_check(sweep(rows), 0.6942, 0.0001, SLIP)
        self.assertTrue(verdict.startswith("not measured (the sweep does not reach"), verdict)
        _, verdict = preparation_check(sweep(GOOD), float("nan"), float("nan"), SLIP)
        self.assertEqual(verdict, "not measured (no φ_j3)")
        old = sweep(GOOD).drop(columns=["start_contacts"])
        self.assertIsNone(preparation_check(old, 0.6942, 0.0001, SLIP))


SIGMA = 0.01


def rotate_runs(rows, gap=1e-6, control_gap=1e-6):
    """rows: (seed, delta_sigma, closed, creep/dr, control/allowed); noise/dr 0.01; every run's
    widest gap `gap` D, its control's `control_gap` D."""
    return pd.DataFrame([dict(seed=s, delta_sigma=d, closed=c, creep_over_dr=cr, noise_over_dr=0.01,
                              control_over_allowed=ctl, max_gap_D=gap, control_gap_D=control_gap)
                         for s, d, c, cr, ctl in rows])


NAN = float("nan")


class FragilityVerdict(unittest.TestCase):
    def test_why_open_classes(self):
        runs = rotate_runs([(1, 1e-4, True, 0.5, 5.0), (1, 1e-4, False, 0.5, 5.0), (1, 1e-4, False, 1e-3, 5.0),
                            (1, 1e-4, False, 1e-3, 0.2), (1, 1e-4, False, 1e-3, NAN)])
        self.assertEqual([why_open(r) for r in runs.itertuples()], ["closed", "creeping", "slipping", "open", "open"])
        ringing = runs.iloc[3].copy()
        ringing["noise_over_dr"] = 0.5
        self.assertEqual(why_open(ringing), "ringing")
        # a gap 50 times what sigma alone moves is an answer to delta_sigma, however much it moves
        wide = rotate_runs([(1, 1e-4, False, 1e-3, 5.0)], gap=5e-5, control_gap=1e-6)
        self.assertEqual(why_open(wide.iloc[0]), "open")
        # and a table without the control's columns (made before it) never says slipping
        old = runs.drop(columns=["control_over_allowed", "max_gap_D", "control_gap_D"])
        self.assertEqual(why_open(old.iloc[2]), "open")

    def test_closed_at_every_seed_agrees(self):
        runs = rotate_runs([(1, 5e-6, True, 1e-3, 0.1), (1, 1e-1, False, 1e-3, 1e-4),
                            (2, 5e-6, True, 1e-3, 0.3), (2, 1e-4, True, 1e-3, 0.01)])
        text, verdict = threshold_verdict(runs, SIGMA)
        self.assertEqual(verdict, "agrees")
        self.assertIn("seed 1: 0.0005 closed, 10 open", text)
        # closed only at 10^-2 of sigma and above: agrees, saying on what
        runs = rotate_runs([(1, 5e-6, False, 0.5, 0.1), (1, 1e-4, True, 1e-3, 0.01)])
        self.assertEqual(threshold_verdict(runs, SIGMA)[1],
                         "agrees, from closed paths at δσ/σ ≥ 0.01 only (none below 10⁻³ resolved)")

    def test_open_in_answer_to_a_small_delta_sigma_disagrees(self):
        # seed 2 opens at 5e-4 of sigma with a quiet control: a counterexample, whatever seed 1 does
        runs = rotate_runs([(1, 5e-6, True, 1e-3, 0.1), (2, 5e-6, False, 1e-3, 0.1), (2, 1e-4, False, 1e-3, 0.01)])
        _, verdict = threshold_verdict(runs, SIGMA)
        self.assertEqual(verdict, "disagrees (1 of 2 seeds open in answer to δσ/σ < 10⁻³)")

    def test_open_only_where_sigma_alone_slips_is_not_measured(self):
        # the same opening, but the control moved more than the closed test allows: not fragility
        runs = rotate_runs([(1, 5e-6, False, 1e-3, 3.0), (1, 1e-4, False, 1e-3, 1.5),
                            (2, 5e-6, False, 1e-3, 2.0), (2, 1e-4, False, 0.5, 0.9)])
        _, verdict = threshold_verdict(runs, SIGMA)
        self.assertEqual(verdict, "not measured: the state was still creeping under σ; the state slips under σ alone (control)")

    def test_large_delta_sigma_opening_is_no_counterexample(self):
        # open in answer to delta_sigma only at 10^-2 of sigma and above: nothing closed, nothing against
        runs = rotate_runs([(1, 1e-4, False, 1e-3, 0.1), (1, 1e-3, False, 1e-3, 0.01)])
        _, verdict = threshold_verdict(runs, SIGMA)
        self.assertEqual(verdict, "not measured: open at every δσ, none below 10⁻³ tried")
        runs = rotate_runs([(1, 5e-6, False, 0.5, 0.1), (1, 1e-3, False, 1e-3, 0.01)])
        self.assertEqual(threshold_verdict(runs, SIGMA)[1], "not measured: the state was still creeping under σ; "
                         "open in answer to δσ only at δσ/σ ≥ 10⁻³")
        self.assertEqual(threshold_verdict(rotate_runs([]), SIGMA)[1], "not measured (no runs)")
        runs = rotate_runs([(1, 1e-4, True, 1e-3, 0.1), (2, 1e-4, False, 1e-3, 0.1)])
        self.assertEqual(threshold_verdict(runs, SIGMA)[1], "partly (1 of 2 seeds closed at some δσ)")


def points(rows):
    """rows: (phi, eps_r, u)."""
    return pd.DataFrame(rows, columns=["phi", "residual_strain", "residual_strain_err"])


class Fig7Vanishing(unittest.TestCase):
    def test_falls_and_vanishes(self):
        text, verdict = vanishing_check(points([(0.68, 2e-2, 1e-3), (0.69, 4e-3, 5e-4), (0.70, 1e-8, 1e-8)]))
        self.assertEqual(verdict, "agrees")
        self.assertIn("first φ with ε_r ≤ 2u: 0.7", text)

    def test_a_rise_or_no_zero_disagrees(self):
        rise = points([(0.68, 2e-2, 1e-3), (0.69, 4e-2, 1e-3), (0.70, 1e-8, 1e-8)])
        self.assertEqual(vanishing_check(rise)[1], "disagrees (ε_r rises with φ)")
        # a rise inside 2 combined errors is no rise
        noisy = points([(0.68, 2e-2, 5e-3), (0.69, 3e-2, 5e-3), (0.70, 1e-8, 1e-8)])
        self.assertEqual(vanishing_check(noisy)[1], "agrees")
        never = points([(0.68, 2e-2, 1e-3), (0.69, 4e-3, 5e-4), (0.70, 1e-4, 1e-6)])
        self.assertEqual(vanishing_check(never)[1], "disagrees (ε_r > 2u at every φ)")

    def test_not_measured(self):
        self.assertTrue(vanishing_check(points([(0.68, 2e-2, 1e-3), (0.70, 0, 1e-8)]))[1].startswith("not measured"))
        flat = points([(0.68, 1e-9, 1e-8), (0.69, 0, 1e-8), (0.70, 0, 1e-8)])
        self.assertEqual(vanishing_check(flat)[1], "not measured (ε_r ≤ 2u already at the lowest φ)")



class OpenVerdict(unittest.TestCase):
    """Fig. 6: the paper's open path at 0.606 is restored flow; ours counts only where it opened
    in answer to delta_sigma (why_open 'open'), not where the state moved as much under sigma alone."""

    def test_each_way(self):
        self.assertEqual(open_verdict(0, ["open", "slipping"]), "agrees")
        self.assertEqual(open_verdict(1, ["open", "closed"]), "disagrees")
        self.assertEqual(open_verdict(0, ["creeping", "creeping"]), "agrees only trivially: the state had not stopped under σ")
        self.assertEqual(open_verdict(0, ["slipping", "creeping"]),
                         "agrees only trivially: the state moves as much under σ alone (control)")
        # ringing: the gap test is not resolved, so no path is known to have opened in answer
        self.assertEqual(open_verdict(0, ["ringing", "slipping"]),
                         "not resolved: no path opened in answer to δσ (ringing, slipping)")



class HessianOfJammedStates(unittest.TestCase):
    """§3's "no unstable modes" is judged on the states whose path closed only."""

    RUNS = pd.DataFrame([dict(phi=0.70, seed=1, delta_sigma=1e-4, period=200.0, roles="paths", closed=True),
                         dict(phi=0.70, seed=2, delta_sigma=1e-4, period=200.0, roles="paths,rate_check", closed=True),
                         dict(phi=0.68, seed=1, delta_sigma=1e-4, period=200.0, roles="paths", closed=False),
                         # neither the control nor another period's run is the state the Hessian reads
                         dict(phi=0.68, seed=2, delta_sigma=1e-4, period=50.0, roles="short_period", closed=True),
                         dict(phi=0.68, seed=2, delta_sigma=1e-9, period=200.0, roles="control", closed=True)])

    def hess(self, negatives):
        return pd.DataFrame([dict(phi=p, seed=s, dsigma=1e-4, negative=n) for (p, s), n in negatives.items()])

    def test_only_closed_paths_are_judged(self):
        jammed = jammed_states(self.RUNS, 200.0)
        self.assertEqual(jammed, {(0.7, 1, 1e-4): True, (0.7, 2, 1e-4): True, (0.68, 1, 1e-4): False})
        self.assertEqual(hessian_state(jammed, 0.70, 2, 1e-4), "")
        self.assertEqual(hessian_state(jammed, 0.68, 1, 1e-4), " (path open: not judged)")
        self.assertEqual(hessian_state(jammed, 0.68, 2, 1e-4), " (no path run: not judged)")

    def test_verdicts(self):
        hess = self.hess({(0.70, 1): 0, (0.70, 2): 0})
        self.assertEqual(hessian_verdict(hess, 2), "agrees")
        hess = self.hess({(0.70, 1): 0, (0.70, 2): 3})
        self.assertEqual(hessian_verdict(hess, 2), "disagrees (1 of 2 jammed states)")
        self.assertEqual(hessian_verdict(hess.iloc[:0], 0), "not measured (no jammed state: no path closed)")


class RotateRateCheck(unittest.TestCase):
    """Period x 2: judged on the paired differences where the table has them."""

    ROW = dict(G=4.886e4, G_err=290.0, G2=4.888e4, G2_err=320.0, max_abs_xi=0.0094, max_abs_xi_err=0.004,
               max_abs_xi2=0.0099, max_abs_xi2_err=0.004)

    def test_paired(self):
        r = pd.Series({**self.ROW, "paired_seeds": 3, "G_paired_difference": 16.0, "G_paired_difference_err": 36.0,
                       "xi_paired_difference": 4.8e-4, "xi_paired_difference_err": 5.6e-5})
        (vg, _), (vx, wx), text = rate_check_verdicts(r)
        self.assertEqual((vg, vx), ("agrees", "disagrees"))
        self.assertIn("paired difference over 3 seeds", wx)
        self.assertIn("paired differences G 16 ± 36", text)
        # a paired difference inside its band, which is small against the value, agrees
        r["xi_paired_difference"] = 5e-5
        self.assertEqual(rate_check_verdicts(r)[1][0], "agrees")

    def test_unpaired_fallback(self):
        # the theta spreads as errors: max|xi|'s band is wider than the value, the check cannot fail
        (vg, _), (vx, _), text = rate_check_verdicts(pd.Series(self.ROW))
        self.assertEqual((vg, vx, text), ("agrees", "not resolved", ""))
        r = pd.Series({**self.ROW, "G_paired_difference": float("nan")})
        self.assertEqual(rate_check_verdicts(r)[1][0], "not resolved")


if __name__ == "__main__":
    unittest.main()
