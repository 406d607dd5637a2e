#!/usr/bin/python3
"""The paper-fidelity campaign's configs (issue 20, item 1; docs/workflow.md, "The paper's
experiments at paper fidelity"): no simulation, a few seconds.
  * the stage-1 config's runs are the full config's runs with the same scenes (so its run
    files are the full config's: the stages share one campaign);
  * campaign_budget.py counts the runs experiment_jobs.py (checked against the dry runs by
    workflow.experiments) counts, and their simulated time from the protocol;
  * the configs use the paper preset, the packing plates and the arrest-gated settle.
Run: /usr/bin/python3 tests/workflow/test_paper_campaign.py"""
import os
import subprocess
import sys
import unittest

import yaml

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
import campaign_budget  # noqa: E402
from jammap import experiments, scenes  # noqa: E402

CONFIGS = {n: os.path.join(REPO, "config", f"{n}.yaml")
           for n in ("experiments-paper", "experiments-paper-stage1", "experiments-paper-cluster")}


def load(name):
    with open(CONFIGS[name]) as f:
        cfg = yaml.safe_load(f)
    cfg.setdefault("scene", {})
    return cfg


def scene_texts(cfg):
    exp = cfg["experiments"]
    fixed = experiments.fixed_values(cfg["grid"])
    rot = {scenes.scene_text(experiments.rotate_scene(cfg, r)) for r in experiments.rotate_runs(exp, fixed)}
    cyc = {scenes.scene_text(experiments.cycle_scene(cfg, r)) for r in experiments.cycle_runs(exp, fixed)}
    return rot, cyc


class PaperCampaign(unittest.TestCase):
    def test_stage1_runs_are_the_full_configs_runs(self):
        full, stage = load("experiments-paper"), load("experiments-paper-stage1")
        self.assertEqual(full["results"], stage["results"])
        rot_f, cyc_f = scene_texts(full)
        rot_s, cyc_s = scene_texts(stage)
        self.assertEqual(rot_s, rot_f)
        self.assertTrue(cyc_s < cyc_f, "stage 1 is a strict subset of the full config's cycle runs")
        only_5e3 = {r["sigma_m"] for r in experiments.cycle_runs(stage["experiments"])}
        self.assertEqual(only_5e3, {"0.005"})

    def test_budget_counts_the_runs_and_their_time(self):
        for name in CONFIGS:
            cfg = load(name)
            runs = campaign_budget.runs_of(cfg)
            want = subprocess.run([sys.executable, os.path.join(REPO, "tests", "workflow", "experiment_jobs.py"),
                                   CONFIGS[name], "experiments"], capture_output=True, text=True, check=True).stdout
            jobs = dict(line.split() for line in want.splitlines())
            self.assertEqual(sum(1 for k in runs if k[0] == "rotate"), int(jobs["rotate"]), name)
            self.assertEqual(sum(1 for k in runs if k[0] == "cycle"), int(jobs["cycle"]), name)
            self.assertEqual(sum(1 for k in runs if k[0] == "grid"), int(jobs["simulate"]), name)
            resp, cyc = cfg["experiments"]["response"], cfg["experiments"]["cycle"]
            extra = float(resp["settle"]["max"]) - float(resp["t_settle"])
            settled = set()  # the states (every period) whose shared settle is counted (with their first run)
            for (kind, key), (tau, worst) in runs.items():
                k = dict(key) if kind != "grid" else {}
                if kind == "rotate":
                    whole = float(resp["t_hold"]) + float(resp["turns"]) * float(k["period"]) + float(resp["t_after"])
                    state = tuple(k[n] for n in experiments.THRESHOLD if n != "period")
                    if state in settled:  # the settle is the state's first run's
                        self.assertEqual((tau, worst), (whole - float(resp["t_settle"]),) * 2)
                    else:
                        self.assertEqual((tau, worst), (whole, whole + extra))
                    settled.add(state)
                elif kind == "cycle":
                    self.assertEqual(tau, 2 * float(k["ramp"]) + float(cyc["t_after"]))
                else:
                    self.assertEqual(tau, float(cfg["t_max"]))

    def test_paper_preset_packing_plates_and_gated_settle(self):
        for name in CONFIGS:
            cfg = load(name)
            self.assertEqual(cfg["fidelity"], "paper", name)
            self.assertEqual(cfg["scene"]["plates"]["construction"], "packing", name)
            settle = cfg["experiments"]["response"]["settle"]
            self.assertEqual(settle["until"], "arrested", name)
            scene = experiments.rotate_scene(cfg, experiments.rotate_runs(cfg["experiments"])[0])
            self.assertEqual(scene["protocol"]["settle"]["until"], "arrested")
            self.assertIn("phi_scale", cfg["experiments"], name)

    def test_bad_target_is_refused(self):
        r = subprocess.run([sys.executable, os.path.join(REPO, "workflow", "scripts", "campaign_budget.py"),
                            "--s-per-tau", "1", CONFIGS["experiments-paper"] + ":everything"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("target 'everything'", r.stderr)


if __name__ == "__main__":
    unittest.main()
