#!/usr/bin/python3
"""plates_table.py's paper anchors (results/plates/paper_anchors.md, issue 20 item 2): on a
made-up mapping whose lines and packings give known answers, no simulation.
  * a line inside / outside the paper's Fig. 2 bracket is placed so, with its distance in errors;
  * a container of height h reads phi_scene * 8 / h: the heights that put each line in its
    bracket, and their intersection over the three lines;
  * the bulk conversion is the line through the packings, its error the fit's own there.
Run: /usr/bin/python3 tests/workflow/test_plates_table.py"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
import plates_table  # noqa: E402

LINES = {"phi_j1": (0.62, 0.002), "phi_j2": (0.65, 0.002), "phi_j3": (0.68, 0.002)}


def write_mapping(root, key, fidelity):
    tables = os.path.join(root, key, "tables")
    os.makedirs(tables)
    with open(os.path.join(tables, "map_lines.csv"), "w") as f:
        f.write("# the mapping's final lines\n# config: plates-x (fidelity %s, sha256 0)\n# versions: test\n" % fidelity)
        f.write("round,sigma,mu,line,phi,se\n")
        for name, (phi, se) in LINES.items():
            f.write("0,0.5,0.8,%s,0.6,0.01\n1,0.5,0.8,%s,%r,%r\n" % (name, name, phi, se))
    with open(os.path.join(tables, "runs.csv"), "w") as f:
        f.write("# versions: test\nphi,seed,regime,final_displacement,observed_until,cost_run_s,cost_packing_s\n")
        f.write("0.6,1,Flow,10,100,1,1\n")
    # packings whose bulk phi is exactly 0.1 + 0.8 phi_scene, outer centres 0.9 phi_scene
    fields = plates_table.SUMMARY_FIELDS
    with open(os.path.join(root, key, "summary.csv"), "w") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        f.write("# test\n")
        w.writeheader()
        for i, phi in enumerate((0.60, 0.62, 0.64, 0.66, 0.68, 0.70)):
            w.writerow({k: 0 for k in fields} | {
                "phi": phi, "seed": 1, "regime": "Flow", "velocity": 0.1, "phi_scene": phi,
                "phi_bulk": 0.1 + 0.8 * phi, "phi_outer_centres": 0.9 * phi, "phi_mean_centres": 0.85 * phi,
                "grain_z_min": 0, "grain_z_max": 8, "plate_z_min": -1, "plate_z_max": 9})


class PaperAnchors(unittest.TestCase):
    def test_placement(self):
        self.assertEqual(plates_table.placement(0.59, 0.001, 0.578, 0.596), "inside")
        self.assertEqual(plates_table.placement(0.57, 0.002, 0.578, 0.596), "below by 0.0080 (4.0 errors)")
        self.assertEqual(plates_table.placement(0.60, 0.002, 0.578, 0.596), "above by 0.0040 (2.0 errors)")

    def test_a_missing_line_is_not_measured(self):
        self.assertEqual(plates_table.placement(float("nan"), float("nan"), 0.578, 0.596), "not measured")

    def test_container_heights(self):
        lo, hi = plates_table.container_heights(0.62, 0.578, 0.596)
        self.assertAlmostEqual(lo, 8 * 0.62 / 0.596)
        self.assertAlmostEqual(hi, 8 * 0.62 / 0.578)

    def test_tables_of_a_made_up_mapping(self):
        root = tempfile.mkdtemp(prefix="plates_table.")
        try:
            write_mapping(root, "packing", "draft")
            write_mapping(root, "packing-paper", "paper")
            rows = plates_table.anchor_rows(root)
            self.assertEqual(len(rows), 2 * 4 * 3)  # mappings x scales x lines
            bulk = {r["line"]: r for r in rows if r["mapping"] == "packing-paper" and r["scale"] == "phi_bulk"}
            self.assertAlmostEqual(bulk["phi_j1"]["phi"], 0.1 + 0.8 * 0.62)   # 0.596: the bracket's open edge
            self.assertNotEqual(bulk["phi_j1"]["placement"], "inside")
            self.assertAlmostEqual(bulk["phi_j2"]["phi"], 0.62)
            self.assertEqual(bulk["phi_j2"]["placement"], "inside")
            # an exact line through the packings: the conversion adds no error, 0.8 x the se
            self.assertAlmostEqual(bulk["phi_j2"]["err"], 0.8 * 0.002, places=9)
            self.assertEqual(bulk["phi_j3"]["placement"], "inside")  # 0.644
            self.assertEqual(rows[0]["fidelity"], "draft")
            r = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "scripts", "plates_table.py"),
                                "--root", root], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(root, "paper_anchors.md")) as f:
                md = f.read()
            # h for each line: 8 phi / hi .. 8 phi / lo; all three meet in max(lo) .. min(hi)
            want = max(8 * 0.62 / 0.596, 8 * 0.65 / 0.629, 8 * 0.68 / 0.655), min(8 * 0.62 / 0.578, 8 * 0.65 / 0.596,
                                                                               8 * 0.68 / 0.629)
            self.assertIn("| `packing-paper/` | paper | ", md)
            self.assertIn("| %.2f–%.2f |" % want, md)
            self.assertIn("| bulk | 0.1000 + 0.800 φ", md)
        finally:
            shutil.rmtree(root)


if __name__ == "__main__":
    unittest.main()
