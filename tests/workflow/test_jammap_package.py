#!/usr/bin/python3
"""Unit tests of the workflow's jammap package (workflow/scripts/jammap): no simulation,
no jamsim, well under a second. Run: /usr/bin/python3 tests/workflow/test_jammap_package.py"""
import math
import os
import sys
import tempfile
import types
import unittest

import pandas as pd

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "workflow", "scripts"))
from jammap import config as jm_config, experiments, grid, jamsim, paths, provenance, scenes, stats, tables  # noqa: E402
from jammap import cost, experiment_summaries, mapping, phi_scales, summaries, verdicts  # noqa: E402
from snakemake.exceptions import WorkflowError  # noqa: E402

SCHEMA = os.path.join(REPO, "workflow", "schemas", "config.schema.yaml")


def point(config, **values):
    """A grid point: the given values, any other axis at the grid's first value (so the
    tests hold whatever axes grid.AXES lists)."""
    first = {name: v[0] for name, v in grid.axis_values(config["grid"]).items()}
    return dict(first, **values)


def small_config(**extra):
    config = {"name": "unit", "fidelity": "draft", "grid": {"phi": [0.6, 0.64], "sigma": [0.5], "mu": [0, 0.8],
                                                             "seeds": {"first": 3, "count": 2}},
              "scene": {"system": {"box": [6, 6, 6]}, "contact": {"k_n": 1e4}}}
    config.update(extra)
    return jm_config.load(config, SCHEMA)


class Paths(unittest.TestCase):
    def test_canonical_numbers(self):
        # one spelling per number: the shortest round trip, no trailing zeros
        self.assertEqual([paths.canon(x) for x in (0.60, 1.0, 1e-05, 3, 0.617)], ["0.6", "1", "1e-05", "3", "0.617"])
        with self.assertRaises(ValueError):
            paths.canon(True)

    def test_non_canonical_path_is_refused(self):
        paths.check_canonical({"phi": "0.6", "seed": "1"}, ["phi", "seed"])
        with self.assertRaisesRegex(WorkflowError, "phi~0.60: not the canonical spelling 0.6"):
            paths.check_canonical({"phi": "0.60"}, ["phi"])

    def test_params_of_paths(self):
        self.assertEqual(paths.params_of("out/work/runs/draft/phi~0.6/sigma~0.5/mu~0.8/seed~12.h5"),
                         {"phi": "0.6", "sigma": "0.5", "mu": "0.8", "seed": "12"})
        # a value ends at ".<letter>", not at the decimal point or an exponent
        self.assertEqual(paths.params_of("acc/phase/k_n~2e-05/phi~0.64/seed~1.classify.json"),
                         {"k_n": "2e-05", "phi": "0.64", "seed": "1"})
        with self.assertRaises(ValueError):
            paths.params_of("out/tables/runs.csv")

    def test_layout(self):
        layout = paths.Layout("out", ["phi", "sigma", "mu", "seed"], ["phi", "seed"])
        self.assertEqual(layout.packing, "out/work/packings/{fid}/phi~{phi}/seed~{seed}.h5")
        self.assertEqual(layout.run, "out/work/runs/{fid}/phi~{phi}/sigma~{sigma}/mu~{mu}/seed~{seed}.h5")
        self.assertEqual(layout.batch_levels, "phi~{phi}/sigma~{sigma}/mu~{mu}/seeds~{seeds}")
        self.assertEqual(layout.run_files("classify", "json", "draft", ["phi~0.6/sigma~0.5/mu~0/seed~1"]),
                         ["out/work/classify/draft/phi~0.6/sigma~0.5/mu~0/seed~1.json"])


class Grid(unittest.TestCase):
    def test_product_in_table_order(self):
        config = small_config()
        table = grid.grid_table(config["grid"])
        self.assertEqual(list(table.columns), grid.NAMES)
        self.assertEqual(len(table), math.prod(len(v) for v in grid.axis_values(config["grid"]).values()))
        # in ROW_ORDER (mu outermost, the seed innermost): the order of the tables' rows
        rows = table[list(grid.ROW_ORDER)].values.tolist()
        self.assertEqual(rows, sorted(rows, key=lambda r: [float(x) for x in r]))
        self.assertEqual(table.seed.iloc[:2].tolist(), ["3", "4"])

    def test_seeds_and_chunks(self):
        self.assertEqual(grid.seeds({"count": 3}), [1, 2, 3])
        self.assertEqual(grid.seeds([5, 2]), [5, 2])
        self.assertEqual(grid.seed_chunks(list(range(1, 11)), 4), ["1_2_3_4", "5_6_7_8", "9_10"])

    def test_every_axis_has_a_constraint_and_a_scene_key(self):
        constraints = grid.wildcard_constraints()
        self.assertEqual(set(constraints), set(grid.NAMES))
        self.assertEqual(sorted(grid.ROW_ORDER), sorted(grid.NAMES))
        for a in grid.AXES:
            self.assertEqual(len(a.scene_key.split(".")), 2, a)

    def test_sample_is_reproducible(self):
        rows = [f"p{i}" for i in range(10)]
        self.assertEqual(grid.sample(rows, 3, 0), grid.sample(rows, 3, 0))
        self.assertEqual(len(grid.sample(rows, 30, 0)), 10)


class Scenes(unittest.TestCase):
    def test_run_scene(self):
        config = small_config()
        p = point(config, phi="0.6", sigma="0.5", mu="0.8", seed="3")
        s = scenes.run_scene(config, p)
        self.assertEqual({k: s["system"][k] for k in ("phi", "seed", "box")}, {"phi": 0.6, "seed": 3, "box": [6, 6, 6]})
        self.assertEqual((s["contact"]["mu"], s["contact"]["k_n"]), (0.8, 1e4))
        self.assertEqual((s["protocol"]["type"], s["protocol"]["sigma"]), ("constant", 0.5))
        self.assertEqual(s["stop"], {"t_max": 100.0})
        for a in grid.AXES:  # every axis lands at its scene key
            section, key = a.scene_key.split(".")
            self.assertEqual(s[section][key], a.kind(p[a.name]))

    def test_one_packing_for_every_sigma_and_mu(self):
        config = small_config()
        a = scenes.prepare_scene(config, point(config, phi="0.6", sigma="0.5", mu="0.8", seed="3"))
        b = scenes.prepare_scene(config, point(config, phi="0.6", sigma="0.1", mu="0", seed="3"))
        self.assertEqual(scenes.scene_text(a), scenes.scene_text(b))
        self.assertNotIn("protocol", a)
        self.assertNotIn("mu", a["contact"])
        self.assertEqual(a["contact"]["k_n"], 1e4)
        self.assertEqual(a["stop"], {})

    def test_size_distribution_reaches_packing_and_run(self):
        sizes = {"size_distribution": "bidisperse", "small_fraction": 0.5, "size_ratio": 1.4}
        config = small_config(scene={"system": dict(box=[6, 6, 6], **sizes)})
        p = point(config, phi="0.6", sigma="0.5", mu="0.8", seed="3")
        for s in (scenes.run_scene(config, p), scenes.prepare_scene(config, p)):
            self.assertEqual({k: s["system"][k] for k in sizes}, sizes)
            self.assertEqual(s["system"]["phi"], 0.6)

    def test_scene_text_is_canonical(self):
        self.assertEqual(scenes.scene_text({"b": 1, "a": {"y": 2, "x": 1}}), '{"a":{"x":1,"y":2},"b":1}')


EXPERIMENTS = {"mu": 0.8, "response": {
    "sigma": 0.01, "seeds": [1, 2], "t_settle": 4, "t_ramp": 1, "t_hold": 7, "period": 8, "turns": 1, "t_after": 2,
    "smooth": 1, "paths": {"phi": [0.64], "delta_sigma": 1e-4}, "threshold": {"phi": [0.64], "delta_sigma": [1e-3, 1e-4]},
    "open": {"phi": [0.6], "delta_sigma": 1e-4}, "rate_check": {"phi": [0.64], "delta_sigma": 1e-4}},
    "cycle": {"seeds": [1], "t_ramp": 3, "t_after": 11, "sweeps": [{"sigma_max": 5e-3, "phi": [0.6, 0.64]}],
              "rate_check": {"sigma_max": 5e-3, "phi": [0.64]}}}


class Experiments(unittest.TestCase):
    def test_shared_runs_are_run_once(self):
        runs = experiments.rotate_runs(EXPERIMENTS)
        keys = [tuple(r.values()) for r in runs]
        self.assertEqual(len(keys), len(set(keys)))
        # paths (1 phi) + threshold (1e-3; 1e-4 is the paths' run) + open (1) + rate check x2 (one shared): 4 per seed
        self.assertEqual(len(runs), 4 * 2)
        self.assertIn({"phi": "0.64", "sigma": "0.01", "dsigma": "0.0001", "period": "16", "mu": "0.8", "seed": "1"}, runs)
        cycles = experiments.cycle_runs(EXPERIMENTS)
        self.assertEqual([(r["phi"], r["ramp"]) for r in cycles], [("0.6", "3"), ("0.64", "3"), ("0.64", "6")])

    def test_scenes(self):
        config = small_config(experiments=EXPERIMENTS)
        fixed = experiments.fixed_values(config["grid"])
        rot = experiments.rotate_scene(config, experiments.rotate_runs(EXPERIMENTS, fixed)[0])
        self.assertEqual(rot["protocol"]["type"], "rotate")
        self.assertEqual(rot["stop"]["t_max"], 7 + 1 * 8 + 2)
        cyc = experiments.cycle_scene(config, experiments.cycle_runs(EXPERIMENTS, fixed)[0])
        self.assertEqual(cyc["protocol"], {"type": "cycle", "sigma_max": 5e-3, "rate": 5e-3 / 3})
        self.assertEqual(cyc["stop"]["t_max"], 2 * 3 + 11)
        self.assertEqual(experiments.smooth_for(EXPERIMENTS["response"], 16), 2.0)

    def test_short_test_and_its_settle(self):
        resp = dict(EXPERIMENTS["response"], control={"phi": [0.64], "delta_sigma": 1e-9},
                    short_period={"phi": [0.64], "period": 4})
        short = [(phi, ds, p) for role, phi, ds, p in experiments.rotate_cases(resp) if p == "4"]
        # the threshold series (1e-3, 1e-4; 1e-4 is also the paths'), then the control
        self.assertEqual(short, [(0.64, 1e-3, "4"), (0.64, 1e-4, "4"), (0.64, 1e-9, "4")])
        self.assertTrue(experiments.is_control(resp, {"phi": "0.64", "dsigma": "1e-09"}))
        exp = dict(EXPERIMENTS, response=resp)
        states = experiments.threshold_states(exp)
        self.assertEqual([(s["period"], s["seed"]) for s in states], [("8", "1"), ("8", "2"), ("4", "1"), ("4", "2")])
        # every run of a (phi, seed), at every period, continues the settle made at the config's period
        runs = experiments.rotate_runs(exp)
        settles = {tuple(experiments.settle_state(resp, r).items()) for r in runs if r["phi"] == "0.64"}
        self.assertEqual({dict(s)["period"] for s in settles}, {"8"})
        self.assertEqual(len(settles), 2)
        for bad, message in (({"phi": [0.64], "period": 8}, r"short_period.period = 8: expected a period other than "
                                                             r"the config's 8 and its rate check's 16"),
                             ({"phi": [0.6], "period": 4}, r"short_period.phi: 0.6 is not in threshold.phi")):
            with self.assertRaisesRegex(WorkflowError, message):
                experiments.check_short_period(dict(resp, short_period=bad))
        experiments.check_short_period(resp)
        # a short test longer than the rate check's period needs the hold its filter does
        with self.assertRaisesRegex(WorkflowError, r"t_hold - t_settle - t_ramp = 2: expected >= 3 \(smooth x the longest period"):
            experiments.check_holds(dict(resp, short_period={"phi": [0.64], "period": 24}))

    def test_short_hold_is_refused(self):
        with self.assertRaisesRegex(WorkflowError, r"experiments.response.t_after = 1: expected >= 2"):
            experiments.check_holds(dict(EXPERIMENTS["response"], t_after=1))


class Config(unittest.TestCase):
    def test_defaults_filled_in(self):
        config = small_config()
        self.assertEqual((config["t_max"], config["results"], config["batch"]["seeds"]), (100, "results", 1))

    def test_errors_name_the_key(self):
        for bad, text in (({"grid": {"phi": [0.6], "sigma": [0.5], "mu": [0.8], "seeds": [1], "phii": [1]}},
                           "grid.phii: unknown key"),
                          ({"grid": {"phi": [], "sigma": [0.5], "mu": [0.8], "seeds": [1]}},
                           "grid.phi: expected a non-empty list"),
                          ({"grid": {"phi": [0.6], "sigma": [0.5], "mu": [0.8]}}, "grid.seeds: required key missing")):
            with self.assertRaisesRegex(WorkflowError, "invalid config: " + text):
                jm_config.load(dict({"name": "bad"}, **bad), SCHEMA)

    def test_shaping_leaves_out_where_and_how(self):
        self.assertEqual(set(jm_config.shaping(small_config())) & {"results", "build_dir", "repro", "resources", "batch"},
                         set())


class Jamsim(unittest.TestCase):
    def test_collision_time(self):
        # the restitution of the draft preset: e = exp(-gamma_n t_c / 2) = 0.8831 (docs/scene.md)
        t_c = jamsim.collision_time(2e4, 15.811388300841896)
        self.assertAlmostEqual(math.exp(-15.811388300841896 * t_c / 2), 0.8831, places=4)
        self.assertAlmostEqual(jamsim.collision_time(2e4, 0), math.pi / 200)

    def test_batch_list(self):
        self.assertEqual(jamsim.batch_list(["a.json", "b.json"], ["p1.h5", "p2.h5"], ["1", "2"], "out"),
                         "a.json p1.h5 out/seed~1.h5\nb.json p2.h5 out/seed~2.h5\n")
        # A '#' inside a word is part of the path (jamsim batch reads it so); white space,
        # or a word that starts with '#', would split or end the line: refused by name.
        self.assertEqual(jamsim.batch_list(["run#2/a.json"], ["p.h5"], ["1"], "out#3"),
                         "run#2/a.json p.h5 out#3/seed~1.h5\n")
        for scenes, out in ((["my runs/a.json"], "out"), (["a.json"], "#out"), (["a.json"], "o\tut")):
            with self.assertRaisesRegex(ValueError, "white space or starts with '#'"):
                jamsim.batch_list(scenes, ["p.h5"], ["1"], out)


class Tables(unittest.TestCase):
    PROV = {"config_name": "unit", "fidelity": "draft", "config_sha256": "0123456789abcdef",
            "versions": {k: "v" for k in ("jamsim", "jamana", "snakemake", "python", "numpy", "pandas", "h5py",
                                          "matplotlib", "repository")},
            "runs": 2, "packings": 1, "cpu_seconds_runs": 1.0, "cpu_seconds_packings": 0.5, "cpu_seconds_total": 1.5}

    def test_provenance_lines(self):
        lines = provenance.lines(self.PROV)
        self.assertEqual(lines[0], "config: unit (fidelity draft, sha256 0123456789ab; full config in tables/config.yaml)")
        # without cost files the seconds are jamsim's own wall clock, and the line says so
        self.assertEqual(lines[2], "cpu time: 1.5 s in jamsim (2 runs 1.0 s + 1 packings 0.5 s), jamsim's own wall "
                                   "clock (single-threaded: its CPU time only on a quiet machine)")
        self.assertEqual(len(lines), 3)
        # with them (jammap.cost), getrusage CPU seconds, and superseded runs are counted
        cpu = provenance.lines(dict(self.PROV, cpu_measure="getrusage", superseded_runs=1))
        self.assertEqual(cpu[2], "cpu time: 1.5 s in jamsim (2 runs 1.0 s + 1 packings 0.5 s), user + system seconds "
                                 "of each jamsim process (getrusage), 1 runs superseded by an extension included")
        noted = provenance.lines(dict(self.PROV, note="small"), provenance.config_in_repository(self.PROV))
        self.assertEqual(noted[-1], "sizing: small")
        self.assertIn("config/unit.yaml with schema defaults", noted[0])

    def test_csv_round_trip(self):
        df = pd.DataFrame({"phi": [0.6, 0.64], "value": [1 / 3, float("nan")]})
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "sub", "t.csv")
            tables.atomic_write(path, tables.csv_text(df, provenance.lines(self.PROV), "what"))
            with open(path) as f:
                self.assertEqual(f.readline(), "# what\n")
            back = tables.read_table(path)
            self.assertEqual(os.listdir(os.path.dirname(path)), ["t.csv"])  # no temporary left behind
        self.assertAlmostEqual(back.value[0], 0.333333)
        self.assertTrue(math.isnan(back.value[1]))

    def test_markdown(self):
        df = pd.DataFrame({"phi": [0.6], "G": [float("nan")], "ok": [True]})
        self.assertEqual(tables.md_table(df, ["phi", "G", "ok"]), "| phi | G | ok |\n|---|---|---|\n| 0.6 | – | True |\n")
        self.assertEqual(tables.plus_minus(1.23456, 0.011), "1.235 ± 0.011")
        self.assertEqual(tables.plus_minus(None, 1), "–")


class Stats(unittest.TestCase):
    def test_combine(self):
        # two seeds 1 and 3 with errors 1: SEM = 1, mean error^2 / n = 0.5
        self.assertEqual(stats.combine([1, 3], [1, 1]), (2.0, math.sqrt(1 + 0.5)))
        self.assertEqual(stats.combine([2], [0.5]), (2.0, 0.5))

    def test_agree(self):
        self.assertTrue(stats.agree(1.0, 0.1, 1.2, 0.1))
        self.assertFalse(stats.agree(1.0, 0.1, 1.3, 0.1))


class RobustFitError(unittest.TestCase):
    def test_larger_of_scaled_and_bootstrap(self):
        # the preview fit of 74 stage-1 runs with the old per-point errors (docs/workflow.md): b = 1.90 +- 0.052,
        # chi2/dof 9.3, bootstrap 1.48-2.24
        self.assertAlmostEqual(stats.robust_fit_error(0.052, 9.3, 1.48, 2.24), 0.38, places=12)
        self.assertAlmostEqual(stats.robust_fit_error(0.1, 4.0), 0.2, places=12)          # sqrt(4) x 0.1
        self.assertAlmostEqual(stats.robust_fit_error(0.1, 0.5, 1.0, 1.1), 0.1, places=12)  # chi2 < 1: unscaled
        self.assertEqual(stats.robust_fit_error(0.1, float("nan")), 0.1)


class RuleParams(unittest.TestCase):
    def test_provenance_of_no_files(self):
        # a table over no run files still states its config and versions
        params = types.SimpleNamespace(config={"name": "unit"}, fidelity="draft", jamana="/bin/echo", repo=REPO)
        prov, cost = provenance.provenance(params, [], [], note="")
        self.assertEqual((prov["runs"], prov["cpu_seconds_total"], prov["note"], cost), (0, 0.0, "", {}))


class Verdicts(unittest.TestCase):
    def test_unchanged_agrees_only_when_resolved(self):
        # G 630 ± 140 vs 621 ± 150: the 2σ band (±410) is 65 % of the value: not resolved
        self.assertEqual(verdicts.unchanged(630.1, 140, 621.1, 150)[0], "not resolved")
        self.assertEqual(verdicts.unchanged(28.08, 59, 29.21, 64)[0], "not resolved")
        self.assertEqual(verdicts.unchanged(-1.7e-6, 1.8e-6, -1.7e-6, 1.7e-6)[0], "not resolved")
        self.assertEqual(verdicts.unchanged(0.0235, 0.0017, 0.0236, 0.002)[0], "not resolved")  # band 22 %
        self.assertEqual(verdicts.unchanged(100.0, 2.0, 101.0, 2.0)[0], "agrees")
        self.assertEqual(verdicts.unchanged(100.0, 2.0, 110.0, 2.0)[0], "disagrees")
        # paired (the same states at both rates): the difference's own error decides; the
        # unpaired 0.0235 +- 0.0017 vs 0.0236 +- 0.002 above was not resolved
        self.assertEqual(verdicts.unchanged_by(1e-4, 5e-4, 0.0236)[0], "agrees")
        self.assertEqual(verdicts.unchanged_by(4e-3, 5e-4, 0.0236)[0], "disagrees")
        self.assertEqual(verdicts.unchanged_by(1e-4, 5e-3, 0.0236)[0], "not resolved")
        # a difference beyond its 2 sigma disagrees however coarse (3.5 sigma here); NaN: not measured
        self.assertEqual(verdicts.unchanged(0.01, 0.002, 0.02, 0.002)[0], "disagrees")
        self.assertEqual(verdicts.unchanged_by(1e-4, float("nan"), 0.0236)[0], "not measured")
        self.assertEqual(verdicts.worst("agrees", "not resolved"), "not resolved")
        self.assertEqual(verdicts.worst("not resolved", "disagrees"), "disagrees")
        self.assertEqual(verdicts.worst("agrees", "agrees"), "agrees")

    def test_resolved_against_a_paper_value(self):
        self.assertEqual(verdicts.resolved(1.9, 0.14, 1.2, 0.2, 0.4), "disagrees")
        self.assertEqual(verdicts.resolved(1.3, 0.05, 1.2, 0.2, 0.4), "agrees")
        self.assertTrue(verdicts.resolved(1.3, 0.5, 1.2, 0.2, 0.4).startswith("not resolved"))
        self.assertEqual(verdicts.resolved(float("nan"), 0.1, 1.2, 0.2, 0.4), "not measured")
        self.assertEqual(verdicts.resolved(0.6351, 0.0001, 0.6495, 0.002, 0.005), "disagrees")
        # too coarse to agree, but 2.4 errors away: a disagreement all the same (the draft's
        # phi_j3 on the bulk scale, 0.6314 +- 0.0076); 1.2 errors away: not resolved
        self.assertEqual(verdicts.resolved(0.6314, 0.0076, 0.6495, 0.002, 0.005), "disagrees")
        self.assertTrue(verdicts.resolved(0.6404, 0.0076, 0.6495, 0.002, 0.005).startswith("not resolved"))


class PhiScales(unittest.TestCase):
    def packing(self, d, plates=True):
        import h5py
        import numpy as np
        path = os.path.join(d, "p.h5")
        # 4 x 4 x 8 D between the plate surfaces; 10 grains near the bottom (z = 1), 20 in the
        # bulk slab z in [2, 6) and 2 near the top (z = 7)
        z = [1.0] * 10 + [2.0 + 0.2 * k for k in range(20)] + [7.0] * 2
        pos = np.array([[[0.5, 0.5, zk] for zk in z]])
        with h5py.File(path, "w") as f:
            f["/particles/grains/box/edges"] = [4.0, 4.0, 8.0]
            f["/particles/grains/position/value"] = pos
            if plates:
                f["/particles/bottom_plate/position"] = [[0, 0, -0.5], [1, 1, -0.3]]
                f["/particles/top_plate/position"] = [[0, 0, 8.5], [1, 1, 8.3]]
        return path

    def test_four_scales_of_a_known_packing(self):
        with tempfile.TemporaryDirectory() as d:
            s = phi_scales.packing_scales(self.packing(d))
            v = 32 * math.pi / 6
            self.assertAlmostEqual(s["phi_scene"], v / (4 * 4 * 8), places=15)
            self.assertAlmostEqual(s["phi_bulk"], 20 * math.pi / 6 / (4 * 4 * 4), places=15)
            self.assertAlmostEqual(s["phi_outer_centres"], v / (4 * 4 * (8.3 - (-0.3))), places=15)
            self.assertAlmostEqual(s["phi_mean_centres"], v / (4 * 4 * (8.4 - (-0.4))), places=15)
            self.assertEqual((s["bottom_spheres"], s["top_spheres"]), (2, 2))
            # no plates: no container, no scales
            self.assertIsNone(phi_scales.packing_scales(self.packing(d, plates=False)))

    def test_fit_line(self):
        a, b, sd = phi_scales.fit_line([0.6, 0.65, 0.7], [0.1 + 0.8 * x for x in (0.6, 0.65, 0.7)])
        self.assertAlmostEqual(a, 0.1, places=12)
        self.assertAlmostEqual(b, 0.8, places=12)
        self.assertLess(sd, 1e-12)


class MeasuredScale(unittest.TestCase):
    def table(self, d, phis, bulk):
        path = os.path.join(d, "cycle_runs.csv")
        rows = [f"{p},{k},{b},{0.9 * p},{0.85 * p}" for k, (p, b) in enumerate(zip(phis, bulk))]
        with open(path, "w") as f:
            f.write("# a cycle_runs table\nphi,seed,phi_bulk,phi_outer_centres,phi_mean_centres\n" + "\n".join(rows) + "\n")
        return path

    def test_fit_needs_three_phi_and_gives_the_line_error(self):
        import paper_comparison as pc
        with tempfile.TemporaryDirectory() as d:
            # five packings at one phi: no line
            self.assertIsNone(pc.measured_scale(self.table(d, [0.7] * 5, [0.63] * 5)))
            phis = [0.68, 0.68, 0.7, 0.7, 0.72, 0.72]
            bulk = [0.1 + 0.75 * p + e for p, e in zip(phis, [1e-3, -1e-3] * 3)]
            scale = pc.measured_scale(self.table(d, phis, bulk))
            a, b, sd, n, mean, sxx = scale["bulk"]
            self.assertAlmostEqual(b, 0.75, places=9)
            self.assertAlmostEqual(a, 0.1, places=9)
            self.assertEqual((n, round(mean, 12), round(sxx, 12)), (6, 0.7, 0.0016))
            self.assertIn("measured on the 6 packings", scale["source"])
            # the line's error at its mean phi is sd / sqrt(n); a configured [a, b, sd]: sd
            self.assertAlmostEqual(pc.line_error(scale["bulk"], 0.7), sd / math.sqrt(6), places=12)
            self.assertGreater(pc.line_error(scale["bulk"], 0.74), pc.line_error(scale["bulk"], 0.7))
            self.assertEqual(pc.line_error([0.1886, 0.636, 0.008], 0.7), 0.008)

    def test_paper_phi_of_a_converted_config(self):
        import paper_comparison as pc
        to_paper = pc.paper_phi_of([[0.6736, 0.617], [0.6563, 0.606]])
        self.assertEqual((to_paper(0.6736), to_paper(0.65630000001), to_paper(0.62)), (0.617, 0.606, 0.62))
        self.assertEqual(pc.paper_phi_of(None)(0.617), 0.617)


class Mapping(unittest.TestCase):
    CONFIG = {"name": "m", "fidelity": "draft", "t_max": 100, "batch": {"seeds": 1},
              "map": {"precision": 0.002, "budget": {"runs": 10}, "batch": 2, "phi_step": 0.0005, "first_seed": 1,
                      "max_rounds": 30, "coarse": {"phi": [0.56, 0.6, 0.64], "seeds": 1},
                      "targets": [{"sigma": 0.5, "mu": 0.8, "phi": [0.55, 0.65]}]}}

    def config(self, **m):
        return dict(self.CONFIG, map=dict(self.CONFIG["map"], **m))

    def test_shape(self):
        self.assertIn("precision: a mapping key", mapping.check_shape({"grid": {}, "precision": 1}))
        self.assertIn("grid.budget: a mapping key", mapping.check_shape({"grid": {"budget": 1}}))
        self.assertIn("expected no grid", mapping.check_shape({"grid": {}, "map": {}}))
        self.assertIsNone(mapping.check_shape({"map": {}}))

    def test_values(self):
        self.assertIsNone(mapping.check_values(self.config()))
        self.assertIn("map.budget.runs: 2 is smaller than the coarse start (3 runs",
                      mapping.check_values(self.config(budget={"runs": 2})))
        self.assertIn("an empty range", mapping.check_values(self.config(targets=[{"sigma": 0.5, "mu": 0.8, "phi": [0.6, 0.6]}])))
        self.assertIn("map.coarse.phi: expected at least one value inside",
                      mapping.check_values(self.config(targets=[{"sigma": 0.5, "mu": 0.8, "phi": [0.61, 0.63]}])))

    def test_on_step(self):
        self.assertEqual(mapping.on_step(0.5875000000000001, 0.0005), 0.5875)
        self.assertEqual(paths.canon(mapping.on_step(0.58749999, 0.0005)), "0.5875")

    def test_round_zero_and_extension_supersedes(self):
        r0 = mapping.round_zero(self.config())
        self.assertEqual([(p["phi"], p["seed"]) for p in r0["targets"][0]["points"]], [(0.56, 1), (0.6, 1), (0.64, 1)])
        r1 = {"targets": [{"sigma": 0.5, "mu": 0.8, "points": [], "extend": [{"phi": 0.6, "seed": 1, "t_max": 200}]}]}
        everything, effective = mapping.runs_of(self.config(), [r0, r1])
        self.assertEqual(len(everything), 4)
        self.assertIn(("draft-t200", "0.6", "0.5", "0.8", "1"), effective)
        self.assertNotIn(("draft", "0.6", "0.5", "0.8", "1"), effective)
        self.assertEqual(len(effective), 3)

    def test_budget_cut(self):
        targets = [{"points": [{"phi": 0.6, "seed": s, "t_max": 100} for s in (1, 2, 3)], "extend": []},
                   {"points": [{"phi": 0.7, "seed": 1, "t_max": 100}], "extend": [{"phi": 0.6, "seed": 1, "t_max": 200}]}]
        kept, cut = mapping.cut_to_budget(self.config(budget={"cpu_seconds": 100}), targets, 60.0, 6)
        # 10 s per run so far, 40 s left; round-robin over the targets, each target's
        # extensions first: run (10), extension (20, twice the t_max), run (10), then full
        self.assertEqual((kept, cut), (3, True))
        self.assertEqual([len(t["points"]) + len(t["extend"]) for t in targets], [2, 1])
        self.assertEqual(len(targets[1]["extend"]), 1)


class Summaries(unittest.TestCase):
    """The compact set of a mapping: save, restore, and which runs count as summarised."""
    RUN = ("draft", "0.6", "0.5", "0.8", "1")
    UNFINISHED = ("draft", "0.64", "0.5", "0.8", "1")

    def make_work(self, root):
        import h5py

        work = os.path.join(root, "results", "work")
        tables.atomic_write(os.path.join(work, "map", "round-0.json"), "{}\n")
        for run in (self.RUN, self.UNFINISHED):
            for kind in ("classify", "contacts") if run == self.RUN else ("classify",):
                tables.atomic_write(os.path.join(work, kind, summaries.run_rel(run) + ".json"), '{"kind": "%s"}\n' % kind)
        cost.atomic_json(summaries.run_summaries(work, self.RUN)["cost/runs"], {"cpu_seconds": 1.5})
        cost.atomic_json(summaries.packing_summaries(work, "draft", "0.6", "1")["cost/packings"], {"cpu_seconds": 0.5})
        for path in (summaries.run_file(work, self.RUN), summaries.packing_file(work, "draft", "0.6", "1")):
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with h5py.File(path, "w") as f:
                f.create_group("/h5md/creator").attrs["version"] = "0.1.0 (abc1234)"
            cost.atomic_json(provenance.timing_path(path), {"wall_seconds": 2.0, "total_wall_seconds": 2.5})
        return work

    def test_save_restore_and_summarised(self):
        with tempfile.TemporaryDirectory() as d:
            work = self.make_work(d)
            self.assertFalse(summaries.summarised_run(work, self.RUN))  # its run file is there
            saved = os.path.join(d, "saved")
            m = summaries.save(work, "draft", [self.RUN, self.UNFINISHED], saved, "m")
            self.assertEqual((m["runs"], m["packings"]), (1, 1))
            self.assertEqual(m["unfinished_runs"], [summaries.run_rel(self.UNFINISHED)])
            found = sorted(os.path.relpath(os.path.join(p, f), saved) for p, _, fs in os.walk(saved) for f in fs)
            self.assertFalse([f for f in found if not f.endswith(".json")], found)  # no run file, packing or timing
            self.assertEqual(len(found), 1 + 1 + 4 + 2)  # manifest, the round, 4 per run, 2 per packing
            s = summaries.load(os.path.join(saved, "summary/runs", summaries.run_rel(self.RUN) + ".json"))
            self.assertEqual(s["creator_version"], "0.1.0 (abc1234)")
            self.assertEqual(summaries.wall_seconds(s), 2.5)
            self.assertEqual(len(s["sha256"]), 64)
            self.assertEqual(m["bytes_per_run"], sum(os.path.getsize(os.path.join(saved, k, summaries.run_rel(self.RUN) + ".json"))
                                                     for k in summaries.RUN_KINDS))

            fresh = os.path.join(d, "fresh", "work")
            self.assertEqual(summaries.restore(saved, fresh, "m"), len(found) - 1)
            self.assertTrue(summaries.summarised_run(fresh, self.RUN))  # its file is gone, its summaries there
            self.assertFalse(summaries.summarised_run(fresh, self.UNFINISHED))  # nothing of it was saved
            self.assertTrue(summaries.summarised_packing(fresh, "draft", "0.6", "1"))
            self.assertEqual(summaries.restore(saved, fresh, "m"), 0)  # the same files: nothing to do
            with self.assertRaisesRegex(summaries.RestoreError, "saved from config 'm', expected .* 'other'"):
                summaries.restore(saved, fresh, "other")
            # a summarised run's recorded version and clock stand in for its file
            recorded = {summaries.run_file(fresh, self.RUN): s}
            self.assertEqual(provenance.creator_versions([summaries.run_file(fresh, self.RUN)], recorded), "0.1.0 (abc1234)")

            # a save of a restored (summarised) work dir copies the summaries it has
            again = os.path.join(d, "again")
            self.assertEqual(summaries.save(fresh, "draft", [self.RUN], again, "m")["runs"], 1)
            self.assertEqual(summaries.load(os.path.join(again, "summary/runs", summaries.run_rel(self.RUN) + ".json")), s)

    def test_refusals(self):
        with tempfile.TemporaryDirectory() as d:
            work = self.make_work(d)
            other = os.path.join(d, "other")
            tables.atomic_write(os.path.join(other, "notes.txt"), "mine\n")
            with self.assertRaisesRegex(summaries.SaveError, "not a saved summary set"):
                summaries.save(work, "draft", [self.RUN], other, "m")
            self.assertEqual(os.listdir(other), ["notes.txt"])
            saved = os.path.join(d, "saved")
            summaries.save(work, "draft", [self.RUN], saved, "m")
            # a later save replaces the earlier one: a file the work dir no longer has goes
            tables.atomic_write(os.path.join(saved, "map", "round-9.json"), "{}\n")
            summaries.save(work, "draft", [self.RUN], saved, "m")
            self.assertFalse(os.path.exists(os.path.join(saved, "map", "round-9.json")))
            with self.assertRaisesRegex(summaries.RestoreError, "not a saved summary set"):
                summaries.restore(other, os.path.join(d, "w2"), "m")
            # a restore over a work dir whose files differ copies nothing
            target = os.path.join(d, "w3")
            tables.atomic_write(os.path.join(target, "map", "round-0.json"), '{"other": 1}\n')
            with self.assertRaisesRegex(summaries.RestoreError, "round-0.json: exists and differs"):
                summaries.restore(saved, target, "m")
            self.assertEqual(os.listdir(target), ["map"])


    def test_digest(self):
        with tempfile.TemporaryDirectory() as d:
            work = self.make_work(d)
            saved = os.path.join(d, "saved")
            summaries.save(work, "draft", [self.RUN], saved, "m")
            manifest = os.path.join(saved, summaries.MANIFEST)
            # a saved file changed: refused, nothing copied
            tables.atomic_write(os.path.join(saved, "contacts", summaries.run_rel(self.RUN) + ".json"), "{}\n")
            with self.assertRaisesRegex(summaries.RestoreError, "not the ones saved"):
                summaries.restore(saved, os.path.join(d, "w"), "m")
            self.assertFalse(os.path.exists(os.path.join(d, "w")))
            tables.atomic_write(manifest, "not json\n")
            with self.assertRaisesRegex(summaries.RestoreError, "not a readable manifest"):
                summaries.restore(saved, os.path.join(d, "w"), "m")


class ExperimentSummaries(unittest.TestCase):
    """The compact set of an experiments config: which runs are summarised, save, restore."""

    def make_work(self, root, config):
        """Every run and packing of the config finished, with fake files."""
        import h5py

        work = os.path.join(root, "results", "work")
        plan = experiment_summaries.Plan(config, work)
        for u in plan.runs + list(plan.packings.values()):
            os.makedirs(os.path.dirname(u.h5), exist_ok=True)
            with h5py.File(u.h5, "w") as f:
                f.create_group("/h5md/creator").attrs["version"] = "0.1.0 (abc1234)"
            cost.atomic_json(provenance.timing_path(u.h5), {"wall_seconds": 2.0})
            tables.atomic_write(u.scene_file, u.scene_text + "\n")  # as the scene rules write it
            for m in u.measured:
                if not os.path.exists(m):
                    cost.atomic_json(m, {"cpu_seconds": 1.0} if "/cost/" in m else {"of": os.path.basename(m)})
        return work, plan

    def remove_files(self, plan):
        for u in plan.runs + list(plan.packings.values()):
            os.remove(u.h5)

    def test_save_restore_and_status(self):
        config = small_config(experiments=EXPERIMENTS)
        with tempfile.TemporaryDirectory() as d:
            work, plan = self.make_work(d, config)
            self.assertEqual(plan.status(), (set(), set(), set()))  # every file is here
            saved = os.path.join(d, "saved")
            m = experiment_summaries.save(config, work, saved)
            self.assertEqual(m["runs"], {"rotate": 8, "cycle": 3, "runs": 8})
            # packings: the grid's (0.6, 0.64) x seeds 3, 4 and the experiments' x seeds 1, 2
            self.assertEqual((m["packings"], m["thresholds"], m["unfinished_runs"]), (8, 2, []))
            fresh = os.path.join(d, "fresh", "work")
            n, other_scene = experiment_summaries.restore(config, fresh, saved)
            self.assertEqual((n, other_scene), (m["files"] - 1, []))
            done, packings, thresholds = experiment_summaries.Plan(config, fresh).status()
            self.assertEqual(len(done), 8 + 3 + 8)
            self.assertEqual(len(packings), 8)
            self.assertEqual(len(thresholds), 2)
            # the tables' provenance reads a summarised run's version from its summary
            s = summaries.load(summaries.file_of(plan.runs[0].h5.replace(work, fresh), fresh))
            self.assertEqual(s["creator_version"], "0.1.0 (abc1234)")
            self.assertEqual(s["scene_sha256"], experiment_summaries.scene_sha256(plan.runs[0].scene_text))

            # another cycle protocol: its runs are restored but not summarised (they are made
            # again, and need their packings)
            other = small_config(experiments=dict(EXPERIMENTS, cycle=dict(EXPERIMENTS["cycle"], t_after=12)))
            n, other_scene = experiment_summaries.restore(other, os.path.join(d, "w2"), saved)
            self.assertEqual(len(other_scene), 3)
            done2, packings2, _ = experiment_summaries.Plan(other, os.path.join(d, "w2")).status()
            self.assertEqual({k for k, _ in done2}, {"rotate", "runs"})
            self.assertEqual(len(packings2), 8 - 2)  # the cycle runs' (0.6, 1) and (0.64, 1) are needed
            # another box: no run of the set is this config's; refused, nothing copied
            box = small_config(experiments=EXPERIMENTS, scene={"system": {"box": [5, 5, 5]}, "contact": {"k_n": 1e4}})
            with self.assertRaisesRegex(summaries.RestoreError, "none of its runs is a run of config"):
                experiment_summaries.restore(box, os.path.join(d, "w3"), saved)
            self.assertFalse(os.path.exists(os.path.join(d, "w3")))

    def test_threshold_states_go_together(self):
        config = small_config(experiments=EXPERIMENTS)
        with tempfile.TemporaryDirectory() as d:
            work, plan = self.make_work(d, config)
            # in place: saved, the files deleted, restored (the files alone deleted are no summaries)
            saved = os.path.join(d, "saved")
            experiment_summaries.save(config, work, saved)
            self.remove_files(plan)
            self.assertEqual(plan.status(), (set(), set(), set()))
            experiment_summaries.restore(config, work, saved)
            done, _, thresholds = plan.status()
            self.assertEqual(len(thresholds), 2)
            # one run of a threshold state (0.64, seed 1: delta_sigma 1e-3 and 1e-4) has no
            # summary: both are made again, and the state's JSON with them
            lone = next(u for u in plan.runs if u.kind == "rotate" and "dsigma~0.001/" in u.key and "seed~1" in u.key)
            os.remove(lone.summary)
            done, packings, thresholds = plan.status()
            members = plan.thresholds[plan.threshold_of[lone.key]]
            self.assertEqual(len(members), 2)
            self.assertFalse({("rotate", k) for k in members} & done)
            self.assertEqual(len(thresholds), 1)
            self.assertNotIn(("0.64", "1"), packings)  # needed by the runs to be made
            m = experiment_summaries.save(config, work, os.path.join(d, "again"))
            self.assertEqual(m["runs"]["rotate"], 8 - 2)
            self.assertEqual(len(m["unfinished_runs"]), 2, m["unfinished_runs"])


class Cost(unittest.TestCase):
    def test_measure_is_the_child_cpu(self):
        status, c = cost.measure([sys.executable, "-c", "import time\nt = time.process_time()\n"
                                  "while time.process_time() - t < 0.2: pass\ntime.sleep(0.3)"])
        self.assertEqual(status, 0)
        self.assertGreater(c["cpu_seconds"], 0.15)
        self.assertGreater(c["wall_seconds"], c["cpu_seconds"] + 0.2)

    def test_shares_split_over_the_runs_of_each_process(self):
        costs = {"a": {"cpu_seconds": 1.0, "shared_cost": "s.json", "shared_cpu_seconds": 30.0},
                 "b": {"cpu_seconds": 2.0, "shared_cost": "s.json", "shared_cpu_seconds": 30.0},
                 "c": {"cpu_seconds": 3.0, "shared_cost": "s.json", "shared_cpu_seconds": 30.0},
                 "d": {"cpu_seconds": 4.0}}
        self.assertEqual(cost.with_shares(costs), {"a": 11.0, "b": 12.0, "c": 13.0, "d": 4.0})
        # the same state settled again (12 s) for a run made again: two processes, all the CPU counted
        costs["c"] = dict(costs["c"], shared_cpu_seconds=12.0)
        out = cost.with_shares(costs)
        self.assertEqual(out, {"a": 16.0, "b": 17.0, "c": 15.0, "d": 4.0})
        self.assertEqual(sum(out.values()), 10.0 + 30.0 + 12.0)

    def test_failure_writes_nothing(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "c.json")
            self.assertEqual(cost.main(["run", out, "--", sys.executable, "-c", "raise SystemExit(3)"]), 3)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
