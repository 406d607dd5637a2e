#!/usr/bin/python3
"""paper_comparison.preparation_check (docs/workflow.md, "Fig. 8's φ_j3 is where the packings
jam as prepared") on made-up sweeps: it agrees, disagrees and says "not measured" when it
should. No simulation. Run: /usr/bin/python3 tests/workflow/test_paper_checks.py"""
import os
import sys
import unittest

import pandas as pd

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
from paper_comparison import preparation_check  # noqa: E402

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


if __name__ == "__main__":
    unittest.main()
