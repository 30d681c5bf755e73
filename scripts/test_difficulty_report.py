#!/usr/bin/python3
"""Tests of scripts/difficulty_report.py on a fixture run: per-scene success
rates, the Spearman correlation against a brute-force rank correlation
(average ranks for ties, Pearson of the ranks), null tortuosity as the
hardest value, the quartile table, bad input (exit 2)."""

import importlib.util
import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "difficulty_report.py")

_spec = importlib.util.spec_from_file_location("difficulty_report", SCRIPT)
dr = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(dr)


def ranks(v):
    """Average ranks (1-based) with ties sharing the mean of their positions."""
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return r


def brute_spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / math.sqrt(sxx * syy)


# Six scenes in two sets; `paper` flies each 4 times, `rappids` once.
SCENES = {
    ("a", 1): {"view_free_share": 0.9, "tortuosity": 1.00, "successes": 4},
    ("a", 2): {"view_free_share": 0.8, "tortuosity": 1.01, "successes": 4},
    ("a", 3): {"view_free_share": 0.7, "tortuosity": 1.02, "successes": 3},
    ("b", 1): {"view_free_share": 0.5, "tortuosity": 1.05, "successes": 2},
    ("b", 2): {"view_free_share": 0.4, "tortuosity": None, "successes": 0},
    ("b", 3): {"view_free_share": 0.6, "tortuosity": 1.03, "successes": 1},
}


def write_fixture(d):
    with open(os.path.join(d, "episodes.jsonl"), "w") as f:
        for (s, seed), m in SCENES.items():
            for e in range(4):
                end = "reached" if e < m["successes"] else "timeout"
                f.write(json.dumps({"key": f"{s}/s{seed}/e{e}/paper", "variant": "paper", "scene_set": s,
                                    "scene_seed": seed, "episode": e, "end": end}) + "\n")
            f.write(json.dumps({"key": f"{s}/s{seed}/e0/rappids", "variant": "rappids", "scene_set": s,
                                "scene_seed": seed, "episode": 0, "end": "collision"}) + "\n")
    with open(os.path.join(d, "scenes.jsonl"), "w") as f:
        for (s, seed), m in SCENES.items():
            metrics = {name: 1.0 for name, _, _ in dr.METRICS}
            metrics["view_free_share"] = m["view_free_share"]
            metrics["tortuosity"] = m["tortuosity"]
            metrics["dispersion"] = float(seed)  # ties across the sets
            f.write(json.dumps({"schema": dr.SCHEMA, "scene_set": s, "scene_seed": seed, "density": 0.1,
                                "metrics": metrics}) + "\n")


class DifficultyReportTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.run = os.path.join(self.tmp.name, "run")
        os.makedirs(self.run)
        write_fixture(self.run)
        self.out = os.path.join(self.tmp.name, "out")

    def tearDown(self):
        self.tmp.cleanup()

    def test_correlations_match_brute_force(self):
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.run, "--out", self.out, "--plot"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "correlation.json")) as f:
            doc = json.load(f)
        self.assertEqual(doc["scenes"], 6)
        self.assertEqual(doc["episodes_per_scene"], [4])
        # Even episodes 0, 2 and odd 1, 3: successes are the first ones, so
        # even/odd rates per scene are (1,1), (1,1), (1,.5), (.5,.5), (0,0), (.5,0).
        even = [1, 1, 1, 0.5, 0, 0.5]
        odd = [1, 1, 0.5, 0.5, 0, 0]
        rho = brute_spearman(even, odd)
        self.assertAlmostEqual(doc["split_half_spearman"], rho, places=12)
        self.assertAlmostEqual(doc["spearman_brown"], 2 * rho / (1 + rho), places=12)
        by = {c["metric"]: c for c in doc["metrics"]}
        keys = list(SCENES)
        success = [SCENES[k]["successes"] / 4 for k in keys]
        self.assertAlmostEqual(by["view_free_share"]["spearman"],
                               brute_spearman([SCENES[k]["view_free_share"] for k in keys], success), places=12)
        tort = [math.inf if SCENES[k]["tortuosity"] is None else SCENES[k]["tortuosity"] for k in keys]
        self.assertAlmostEqual(by["tortuosity"]["spearman"], brute_spearman(tort, success), places=12)
        self.assertAlmostEqual(by["dispersion"]["spearman"],
                               brute_spearman([float(k[1]) for k in keys], success), places=12)
        self.assertIsNone(by["visibility"]["spearman"])  # constant metric: no correlation
        # Within set b: free share 0.5, 0.4, 0.6 against 0.5, 0, 0.25.
        self.assertAlmostEqual(by["view_free_share"]["per_set"]["b"],
                               brute_spearman([0.5, 0.4, 0.6], [0.5, 0.0, 0.25]), places=12)
        self.assertEqual(by["tortuosity"]["expected_sign"], -1)
        self.assertEqual(by["view_free_share"]["expected_sign"], 1)
        with open(os.path.join(self.out, "scenes.csv")) as f:
            lines = f.read().splitlines()
        self.assertEqual(len(lines), 7)
        self.assertTrue(lines[1].startswith("a,1,4,4,1,"), lines[1])
        with open(os.path.join(self.out, "success_by_metric.md")) as f:
            table = f.read()
        self.assertIn("#### view_free_share [1], harder when lower", table)
        self.assertIn("| rappids | 0.0 % |", table)
        self.assertTrue(os.path.getsize(os.path.join(self.out, "difficulty_vs_success.png")) > 1000)
        with open(os.path.join(self.out, "correlation.md")) as f:
            self.assertIn("| view_free_share | 1 | lower | + |", f.read())

    def test_missing_metrics_and_bad_schema_exit_2(self):
        with open(os.path.join(self.run, "scenes.jsonl")) as f:
            lines = f.read().splitlines()
        with open(os.path.join(self.run, "scenes.jsonl"), "w") as f:
            f.write("\n".join(lines[:-1]) + "\n")
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.run, "--out", self.out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no difficulty metrics", r.stderr)
        with open(os.path.join(self.run, "scenes.jsonl"), "w") as f:
            f.write(json.dumps({"schema": "other", "scene_set": "a", "scene_seed": 1, "metrics": {}}) + "\n")
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.run, "--out", self.out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("scenes.jsonl:1: schema", r.stderr)
        r = subprocess.run(["/usr/bin/python3", SCRIPT, self.run, "--out", self.out, "--variant", "nope"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)

    def test_metric_list_matches_the_cpp_list(self):
        src = os.path.join(os.path.dirname(HERE), "metrics", "difficulty", "scene_difficulty.cpp")
        with open(src) as f:
            text = f.read()
        block = text[text.index("kMetrics = {"):text.index("};", text.index("kMetrics = {"))]
        import re
        cpp = re.findall(r'\{"(\w+)", "(\w+)", "(\w+)"\}', block)
        self.assertEqual(tuple(cpp), dr.METRICS)


def write_run(d, scenes, episodes=4):
    """A run directory: `paper` flown `episodes` times per scene, successes
    as given; scenes.jsonl with every metric of dr.METRICS."""
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "episodes.jsonl"), "w") as f, open(os.path.join(d, "scenes.jsonl"), "w") as g:
        for (s, seed), (succ, metrics) in scenes.items():
            for e in range(episodes):
                f.write(json.dumps({"key": "%s/s%d/e%d/paper" % (s, seed, e), "variant": "paper", "scene_set": s,
                                    "scene_seed": seed, "episode": e,
                                    "end": "reached" if e < succ else "timeout"}) + "\n")
            g.write(json.dumps({"schema": dr.SCHEMA, "scene_set": s, "scene_seed": seed, "density": 0.1,
                                "metrics": metrics}) + "\n")


class CombinationsTest(unittest.TestCase):
    def test_held_out_scenes_perfect_metric_pairs_and_leave_one_out(self):
        import random
        rng = random.Random(3)
        spec = importlib.util.spec_from_file_location("difficulty_combinations",
                                                      os.path.join(HERE, "difficulty_combinations.py"))
        dc = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(dc)

        def scenes(seeds):
            out = {}
            for seed in seeds:
                succ = seed % 5  # 0..4 of 4 episodes
                m = {name: rng.uniform(0, 1) for name, _, _ in dr.METRICS}
                m["view_best_depth"] = succ + 0.1 * rng.uniform(0, 1) if seed % 7 else float(succ)  # orders success
                out[("rho0.1", seed)] = (min(succ, 4), m)
            return out
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            write_run(a, scenes(range(1, 31)))
            write_run(b, scenes(range(21, 61)))  # shares seeds 21..30 with a
            text = dc.report(a, os.path.join(a, "scenes.jsonl"), b, os.path.join(b, "scenes.jsonl"))
            keys, X, y = dc.load(a, os.path.join(a, "scenes.jsonl"), "paper")
            hkeys, HX, hy = dc.load(b, os.path.join(b, "scenes.jsonl"), "paper", exclude=set(keys))
        self.assertIn("Chosen on 30 scenes", text)
        self.assertIn("held out: 30 scenes", text)  # 40 minus the 10 shared
        self.assertEqual(len(set(keys) & set(hkeys)), 0)
        # view_best_depth orders success (ties within a success level only): rho as brute force
        self.assertAlmostEqual(dc.rho(X["view_best_depth"], y), brute_spearman(list(X["view_best_depth"]), list(y)))
        row = [l for l in text.splitlines() if l.startswith("| view_best_depth |")][0]
        self.assertAlmostEqual(float(row.split("|")[2]), brute_spearman(list(X["view_best_depth"]), list(y)), places=3)
        self.assertAlmostEqual(float(row.split("|")[3]), brute_spearman(list(HX["view_best_depth"]), list(hy)), places=3)
        # the best pair contains the metric that orders success
        pairs = text[text.index("Unfitted pairs"):text.index("Ridge")]
        first = [l for l in pairs.splitlines() if l.startswith("| ") and "+" in l][0]
        self.assertIn("view_best_depth", first)
        # leave-one-out: a model never sees the scene it predicts, and still ranks well here
        loo = dc.leave_one_out(X, y, 1.0)
        self.assertGreater(dc.rho(loo, y), 0.8)
        keep = np.arange(len(y)) != 0
        Xtr = {m: X[m][keep] for m in X}
        w = dc.ridge(dc.features(Xtr, Xtr), y[keep], 1.0)
        self.assertAlmostEqual(loo[0], dc.predict(w, dc.features({m: X[m][:1] for m in X}, Xtr))[0])


if __name__ == "__main__":
    unittest.main()
