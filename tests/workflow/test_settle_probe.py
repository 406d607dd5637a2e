#!/usr/bin/python3
"""settle_probe.py table (issue 20, item 4) on a made-up run file whose plate creeps and
then stops: the windows, the arrest test, the start state and the table. No simulation.
Run: /usr/bin/python3 tests/workflow/test_settle_probe.py"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
import settle_probe  # noqa: E402


def made_up_run(path):
    """100 tau at dt 0.1: the plate creeps at 1e-3 D/tau until t = 60, then stands still;
    sigma_zz 0.03, sigma_zx -0.01 (ratio 1/3), 3 contacts; nothing at t = 0."""
    t = np.arange(0, 100.0001, 0.1)
    x = np.minimum(t, 60.0) * 1e-3
    with h5py.File(path, "w") as f:
        f.create_group("h5md/creator").attrs["version"] = "0.1.0 (test)"
        o = f.create_group("observables")
        o["plate_position/time"] = t
        o["plate_position/value"] = np.stack([x, np.zeros_like(x)], axis=1)
        s = np.zeros((len(t), 3, 3))
        s[1:, 2, 2], s[1:, 0, 2] = 0.03, -0.01
        o["stress/value"] = s
        z = np.full(len(t), 3.0)
        z[0] = 0
        o["mean_contact_number/value"] = z
        o["applied_stress/value"] = np.stack([np.full(len(t), 0.01), np.zeros(len(t))], axis=1)


class SettleProbe(unittest.TestCase):
    def test_windows_and_table(self):
        root = tempfile.mkdtemp(prefix="settle_probe.")
        try:
            case = os.path.join(root, "probe", "c")
            os.makedirs(case)
            made_up_run(os.path.join(case, "run.h5"))
            w = settle_probe.windows(os.path.join(case, "run.h5"))
            self.assertEqual([r["t_from"] for r in w], [0, 20, 40, 60, 80])
            self.assertAlmostEqual(w[0]["displacement"], 0.02, places=9)
            self.assertAlmostEqual(w[2]["displacement"], 0.02, places=9)
            self.assertEqual([r["arrested"] for r in w], [False, False, False, True, True])
            self.assertAlmostEqual(w[3]["stress_ratio"], 1 / 3)
            _, scene = settle_probe.scenes(type("A", (), {"phi": 0.68, "seed": 1, "sigma": 0.01, "how": "step",
                                                          "t": 100.0})())
            with open(os.path.join(case, "run.json"), "w") as f:
                json.dump(scene, f)
            for name, cpu in (("run", 12.0), ("packing", 3.0)):
                with open(os.path.join(case, name + ".cost.json"), "w") as f:
                    json.dump({"cpu_seconds": cpu}, f)
            out = os.path.join(root, "out", "settle")
            r = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "scripts", "settle_probe.py"), "table",
                                os.path.join(root, "probe"), "-o", out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out + ".md") as f:
                md = f.read()
            self.assertIn("| 0.68 | 0.01 | step | 1 | 0 / 0.00 | 60–80 τ |", md)
            self.assertIn("cpu time: 15.0 s in jamsim", md)
            self.assertIn("versions: jamsim 0.1.0 (test)", md)
            self.assertIn("`settle_probe.py run --phi 0.68 --sigma 0.01 --how step --t 100 --seed 1`", md)
            # no run file: a one-line error, non-zero exit
            r = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "scripts", "settle_probe.py"), "table",
                                os.path.join(root, "out"), "-o", out], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no run.h5", r.stderr)
            # a case without its cost: one line naming the file, no table rewritten
            os.remove(os.path.join(case, "run.cost.json"))
            before = os.path.getmtime(out + ".md")
            r = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "scripts", "settle_probe.py"), "table",
                                os.path.join(root, "probe"), "-o", out], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("missing run.cost.json", r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertEqual(os.path.getmtime(out + ".md"), before)
        finally:
            shutil.rmtree(root)


if __name__ == "__main__":
    unittest.main()
