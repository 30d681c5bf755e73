#!/usr/bin/python3
"""Tests of scripts/plot_tradeoffs.py on fixture runs: the grid is read from
the resolved configurations (a variant's v_max, a scene set's density and
budget), not from the names; every cell's rate and interval reach the
table; the figures are written."""

import importlib.util
import json
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "plot_tradeoffs.py")

_spec = importlib.util.spec_from_file_location("plot_tradeoffs", SCRIPT)
pt = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pt)


def rate(k, n):
    return {"k": k, "n": n, "rate": k / n, "ci95": [max(0.0, k / n - 0.1), min(1.0, k / n + 0.1)]}


def write_run(d, variants, sets, groups):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "run.json"), "w") as f:
        json.dump({"suite": {"suite": "t", "source": "t.yaml", "variants": variants, "scene_sets": sets},
                   "provenance": {"git_commit": "0123456789abcdef", "time_utc": "now"}}, f)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"schema": "x", "groups": groups}, f)


def set_of(name, density, budget_s):
    return {"name": name, "spec": {"density": density},
            "base_config": {"planner": {"budget": {"max_model_time_s": budget_s}}}}


class PlotTradeoffs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.speed = os.path.join(self.tmp.name, "speed")
        self.budget = os.path.join(self.tmp.name, "budget")
        # Names that disagree with the settings: the settings must win.
        variants = [{"name": "paper.v_max-2", "v_max_mps": 2.0}, {"name": "paper.v_max-4", "v_max_mps": 5.0},
                    {"name": "other", "v_max_mps": 3.0}]
        sets = [set_of("a", 0.1, -1), set_of("b", 0.2, -1)]
        groups = []
        for i, v in enumerate(variants):
            for j, s in enumerate(sets):
                groups.append({"variant": v["name"], "scene_set": s["name"], "n": 10,
                               "success": rate(i + j, 10), "collision_free": rate(10 - i, 10)})
        write_run(self.speed, variants, sets, groups)
        bsets = [set_of("f.b1", 0.05, 0.00025), set_of("f.b2", 0.05, 0.002)]
        bgroups = [{"variant": "paper", "scene_set": s["name"], "n": 4, "success": rate(k, 4),
                    "collision_free": rate(4, 4)} for k, s in ((1, bsets[0]), (3, bsets[1]))]
        write_run(self.budget, [{"name": "paper", "v_max_mps": 3.0}], bsets, bgroups)

    def tearDown(self):
        self.tmp.cleanup()

    def test_cells_come_from_the_settings(self):
        run, summary = pt.load(self.speed)
        cells = {(p, rho, x): g["success"]["k"] for p, rho, x, g in pt.cells(run, summary, "v_max")}
        self.assertEqual(cells[("paper", 0.1, 2.0)], 0)
        self.assertEqual(cells[("paper", 0.2, 5.0)], 2)  # v_max from the config, not the name's 4
        self.assertEqual(cells[("other", 0.2, 3.0)], 3)
        self.assertEqual(len(cells), 6)
        run, summary = pt.load(self.budget)
        cells = {(p, rho, x): g["success"]["k"] for p, rho, x, g in pt.cells(run, summary, "budget")}
        self.assertEqual(cells, {("paper", 0.05, 0.25): 1, ("paper", 0.05, 2.0): 3})

    def test_table_holds_every_cell(self):
        run, summary = pt.load(self.speed)
        lines = pt.table(pt.cells(run, summary, "v_max"), "v_max", "m/s")
        self.assertIn("| planner | trees/m^2 | 2 | 3 | 5 |", lines)
        # paper at 0.2: v_max 2 -> k 1 of 10, v_max 5 -> 2 of 10; no v_max-3 cell for paper.
        self.assertIn("| paper | 0.2 | 10 [0, 20] (10) |  | 20 [10, 30] (10) |", lines)
        self.assertIn("| other | 0.1 |  | 20 [10, 30] (10) |  |", lines)

    def test_main_writes_the_figures_and_tables(self):
        out = os.path.join(self.tmp.name, "out")
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.speed, self.budget, out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for f in ("speed.png", "speed_heatmap.png", "budget.png", "budget_heatmap.png", "tradeoffs.md"):
            self.assertGreater(os.path.getsize(os.path.join(out, f)), 0, f)
        md = open(os.path.join(out, "tradeoffs.md")).read()
        self.assertIn("suite t (t.yaml), 60 episodes", md)
        self.assertIn("| paper | 0.05 | 25 [15, 35] (4) | 75 [65, 85] (4) |", md)
        # "-" skips a grid.
        out2 = os.path.join(self.tmp.name, "out2")
        r = subprocess.run(["/usr/bin/python3", SCRIPT, "-", self.budget, out2], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out2, "speed.png")))


if __name__ == "__main__":
    unittest.main()
