#!/usr/bin/python3
"""Tests of scripts/nightly_compare.py (standard library unittest).

Fixtures are built programmatically in a temporary directory: synthetic Google
Benchmark JSON outputs (10 repetitions, baseline ~ N(100, 1.5) ns) and two tiny
`rappids-bench run` directories. The Mann-Whitney U implementation is checked
against values derived independently (rank-sum tables, a counting recurrence,
hand-computed normal approximations).
"""

import importlib.util
import itertools
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "nightly_compare.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

_spec = importlib.util.spec_from_file_location("nightly_compare", SCRIPT)
nc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(nc)


def run_compare(*args):
    p = subprocess.run([PYTHON, SCRIPT, *args], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


# --------------------------------------------------------------------------
# Fixture builders
# --------------------------------------------------------------------------

def normal_sample(seed, n=10, mean=100.0, sd=1.5, scale=1.0):
    rng = random.Random(seed)
    return [scale * rng.gauss(mean, sd) for _ in range(n)]


def write_gbench(path, runs, unit="ns", aggregates=True):
    """A Google Benchmark JSON output with per-repetition entries for {run_name: [cpu times]}."""
    benchmarks = []
    for name, times in runs.items():
        for i, t in enumerate(times):
            benchmarks.append({"name": name, "family_index": 0, "per_family_instance_index": 0,
                               "run_name": name, "run_type": "iteration", "repetitions": len(times),
                               "repetition_index": i, "threads": 1, "iterations": 1000,
                               "real_time": t * 1.01, "cpu_time": t, "time_unit": unit})
        if aggregates:  # as --benchmark_report_aggregates_only=false writes them: must be ignored
            mean = sum(times) / len(times)
            sd = math.sqrt(sum((t - mean) ** 2 for t in times) / max(1, len(times) - 1))
            for agg, value, agg_unit in (("mean", mean, unit), ("median", sorted(times)[len(times) // 2], unit),
                                         ("stddev", sd, unit), ("cv", sd / mean, "percentage")):
                benchmarks.append({"name": f"{name}_{agg}", "run_name": name, "run_type": "aggregate",
                                   "repetitions": len(times), "threads": 1, "aggregate_name": agg,
                                   "aggregate_unit": agg_unit, "iterations": len(times),
                                   "real_time": value, "cpu_time": value, "time_unit": unit})
    doc = {"context": {"date": "2026-12-12T00:00:00+00:00", "host_name": "fixture", "num_cpus": 2,
                       "library_build_type": "release", "commit": "0" * 40},
           "benchmarks": benchmarks}
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
    return path


def wilson(k, n, z=1.959963984540054):
    """Wilson score interval (as metrics/ computes ci95)."""
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return [max(0.0, centre - half), min(1.0, centre + half)]


def rate(k, n):
    return {"k": k, "n": n, "rate": k / n, "ci95": wilson(k, n)}


def make_records():
    records = []
    for variant in ("paper", "rappids"):
        for seed in (101, 102):
            key = f"nightly/{variant}/sparse/{seed}/0"
            frames = [{"t_s": 0.04 * i, "p_WB_true": [1.5 * i, 0.01 * seed, 1.0], "planned": True,
                       "status": {"collision_free": 7 + i, "in_collision": 1},
                       "latency_cpu_s": 1e-4 * (i + 1), "latency_wall_s": 1.1e-4 * (i + 1)}
                      for i in range(3)]
            records.append({"key": key, "variant": variant, "scene_set": "sparse", "scene_seed": seed,
                            "episode_seed": 15729729450982737836 + seed,  # > 2^53: must stay exact
                            "end": "reached", "end_time_s": 5.6200000000002115, "path_length_m": 30.25,
                            "latency_cpu_s": {"p50": 1e-4, "p90": 2e-4, "p99": 3e-4, "max": 3e-4, "mean": 2e-4},
                            "frames": frames})
    return records


def write_run(run_dir, records, groups=None):
    os.makedirs(run_dir, exist_ok=True)
    if groups is None:
        groups = [{"variant": v, "scene_set": "sparse", "n": 10, "success": rate(9, 10),
                   "collision_free": rate(10, 10)} for v in ("paper", "rappids")]
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump({"schema": "rappids-bench.summary.v1", "provenance": {}, "groups": groups,
                   "comparisons": []}, f, indent=2)
    with open(os.path.join(run_dir, "episodes.jsonl"), "w") as f:
        for r in sorted(records, key=lambda r: r["key"]):
            f.write(json.dumps(r, sort_keys=True) + "\n")
    return run_dir


# --------------------------------------------------------------------------
# Mann-Whitney U
# --------------------------------------------------------------------------

def pair_count_u(x, y):
    """U of x by its definition: pairs with x > y, ties counting one half."""
    return sum(1.0 if a > b else 0.5 if a == b else 0.0 for a in x for b in y)


def exact_counts(m, n):
    """counts[u] = number of rank assignments with U = u, no ties (recurrence f(u;m,n) =
    f(u-n;m-1,n) + f(u;m,n-1): the largest value belongs to x or to y)."""
    memo = {}

    def f(u, m, n):
        if u < 0:
            return 0
        if m == 0 or n == 0:
            return 1 if u == 0 else 0
        if (u, m, n) not in memo:
            memo[(u, m, n)] = f(u - n, m - 1, n) + f(u, m, n - 1)
        return memo[(u, m, n)]

    return [f(u, m, n) for u in range(m * n + 1)]


class MannWhitneyTest(unittest.TestCase):
    def test_fully_separated_small_samples_exact(self):
        u, p = nc.mann_whitney_u([1, 2, 3, 4, 5], [6, 7, 8, 9, 10])
        self.assertEqual(u, 0.0)
        self.assertAlmostEqual(p, 2 / 252, places=12)  # only U = 0 and U = 25 are as extreme
        u, p = nc.mann_whitney_u([6, 7, 8, 9, 10], [1, 2, 3, 4, 5])
        self.assertEqual(u, 25.0)
        self.assertAlmostEqual(p, 2 / 252, places=12)

    def test_identical_samples_give_one(self):
        self.assertEqual(nc.mann_whitney_u([1, 2, 3, 4, 5], [1, 2, 3, 4, 5])[1], 1.0)
        x = normal_sample(1)
        self.assertEqual(nc.mann_whitney_u(x, list(x))[1], 1.0)  # n = 10: normal approximation
        self.assertEqual(nc.mann_whitney_u([3.0] * 4, [3.0] * 6)[1], 1.0)  # all tied, exact
        self.assertEqual(nc.mann_whitney_u([3.0] * 10, [3.0] * 12)[1], 1.0)  # all tied, normal

    def test_u_statistic_is_the_pair_count(self):
        rng = random.Random(5)
        for _ in range(50):
            x = [rng.randint(0, 6) for _ in range(rng.randint(1, 12))]
            y = [rng.randint(0, 6) for _ in range(rng.randint(1, 12))]
            self.assertEqual(nc.mann_whitney_u(x, y)[0], pair_count_u(x, y))

    def test_exact_p_matches_counting_recurrence(self):
        rng = random.Random(11)
        for m in range(1, 9):
            for n in range(1, 9):
                counts = exact_counts(m, n)
                total = sum(counts)
                self.assertEqual(total, math.comb(m + n, m))
                values = rng.sample(range(1000), m + n)
                x, y = values[:m], values[m:]
                u = pair_count_u(x, y)
                dev = abs(u - m * n / 2)
                expected = sum(c for k, c in enumerate(counts) if abs(k - m * n / 2) >= dev - 1e-9) / total
                self.assertAlmostEqual(nc.mann_whitney_u(x, y)[1], min(1.0, expected), places=12,
                                       msg=f"m={m} n={n} x={x} y={y}")

    def test_table_critical_value_n8(self):
        # Two-sided alpha = 0.05 critical value of U for n1 = n2 = 8 is 13 (standard tables):
        # U <= 13 is significant, U = 14 is not.
        found = {}
        for ranks in itertools.combinations(range(1, 17), 8):
            x = list(ranks)
            y = [r for r in range(1, 17) if r not in ranks]
            u = pair_count_u(x, y)
            if u in (13, 14) and u not in found:
                found[u] = nc.mann_whitney_u(x, y)[1]
            if len(found) == 2:
                break
        self.assertLessEqual(found[13], 0.05)
        self.assertGreater(found[14], 0.05)

    def test_normal_approximation_no_ties(self):
        x, y = list(range(1, 11)), list(range(11, 21))
        u, p = nc.mann_whitney_u(x, y)
        self.assertEqual(u, 0.0)
        z = (50 - 0.5) / math.sqrt(10 * 10 * 21 / 12)  # sigma^2 = n1 n2 (n + 1) / 12
        self.assertAlmostEqual(p, math.erfc(z / math.sqrt(2)), places=12)
        self.assertAlmostEqual(p, 1.8267e-4, delta=2e-7)  # scipy mannwhitneyu(..., method="asymptotic")

    def test_normal_approximation_with_ties(self):
        x = [1] * 5 + [2] * 5
        y = [2] * 5 + [3] * 5
        # Mid-ranks: 1 -> 3, 2 -> 10.5, 3 -> 18. R_x = 5*3 + 5*10.5 = 67.5, U_x = 67.5 - 55 = 12.5.
        # Ties t = 5, 10, 5: sum(t^3 - t) = 1230; sigma^2 = 100/12 * (21 - 1230 / 380).
        u, p = nc.mann_whitney_u(x, y)
        self.assertEqual(u, 12.5)
        sigma = math.sqrt(100 / 12 * (21 - 1230 / 380))
        self.assertAlmostEqual(p, math.erfc((37.5 - 0.5) / sigma / math.sqrt(2)), places=12)
        self.assertAlmostEqual(p, 0.002357, delta=5e-6)

    def test_exact_and_normal_agree_roughly_at_n8(self):
        x, y = normal_sample(3, n=8), normal_sample(4, n=8, mean=101.5)
        _, exact = nc.mann_whitney_u(x, y)
        saved = nc.EXACT_MAX_N
        try:
            nc.EXACT_MAX_N = 0
            _, approx = nc.mann_whitney_u(x, y)
        finally:
            nc.EXACT_MAX_N = saved
        self.assertAlmostEqual(exact, approx, delta=0.02)


# --------------------------------------------------------------------------
# bench
# --------------------------------------------------------------------------

class BenchCompareTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.base_times = normal_sample(1)
        self.base = write_gbench(os.path.join(self.dir, "base.json"), {"BM_Kernel/1": self.base_times})

    def tearDown(self):
        self.tmp.cleanup()

    def current(self, times, name="cur.json", **kw):
        return write_gbench(os.path.join(self.dir, name), {"BM_Kernel/1": times}, **kw)

    def test_aggregates_are_ignored(self):
        runs = nc.load_benchmarks(self.base)
        self.assertEqual(len(runs["BM_Kernel/1"]["cpu_ns"]), 10)
        self.assertEqual(runs["BM_Kernel/1"]["cpu_ns"], self.base_times)

    def test_twenty_percent_slowdown_is_flagged(self):
        status, out, _ = run_compare("bench", self.base, self.current(normal_sample(1, scale=1.2)))
        self.assertEqual(status, 1, out)
        self.assertIn("REGRESSION", out)
        self.assertIn("BM_Kernel/1", out)
        self.assertIn("+20.0", out)

    def test_noise_is_not_flagged(self):
        status, out, _ = run_compare("bench", self.base, self.current(normal_sample(2)))
        self.assertEqual(status, 0, out)
        self.assertNotIn("REGRESSION", out)

    def test_three_percent_slowdown_below_threshold(self):
        cur = self.current(normal_sample(2, scale=1.03))
        status, out, _ = run_compare("bench", self.base, cur, "--threshold", "0.05")
        self.assertEqual(status, 0, out)
        # It is significant: a lower threshold flags it, so the threshold is what let it pass.
        status, out, _ = run_compare("bench", self.base, cur, "--threshold", "0.02")
        self.assertEqual(status, 1, out)

    def test_faster_is_not_a_regression(self):
        status, out, _ = run_compare("bench", self.base, self.current(normal_sample(2, scale=0.8)))
        self.assertEqual(status, 0, out)
        self.assertIn("faster", out)

    def test_alpha_is_configurable(self):
        # 3 repetitions each: the smallest exact two-sided p is 2 / C(6, 3) = 0.1.
        base = write_gbench(os.path.join(self.dir, "b3.json"), {"BM_K": [100.0, 101.0, 99.0]})
        cur = write_gbench(os.path.join(self.dir, "c3.json"), {"BM_K": [120.0, 121.0, 119.0]})
        self.assertEqual(run_compare("bench", base, cur)[0], 0)
        self.assertEqual(run_compare("bench", base, cur, "--alpha", "0.2")[0], 1)

    def test_time_units_are_normalized(self):
        cur = self.current([t / 1000.0 for t in self.base_times], unit="us")
        status, out, _ = run_compare("bench", self.base, cur)
        self.assertEqual(status, 0, out)
        self.assertRegex(out, r"[+-]0\.0 ")
        slow = self.current([1.2 * t / 1e6 for t in self.base_times], name="slow.json", unit="ms")
        self.assertEqual(run_compare("bench", self.base, slow)[0], 1)

    def test_one_sided_benchmarks_are_listed_not_failures(self):
        base = write_gbench(os.path.join(self.dir, "b2.json"),
                            {"BM_A": self.base_times, "BM_Gone": self.base_times})
        cur = write_gbench(os.path.join(self.dir, "c2.json"),
                           {"BM_A": normal_sample(2), "BM_New": normal_sample(3)})
        status, out, _ = run_compare("bench", base, cur)
        self.assertEqual(status, 0, out)
        self.assertRegex(out, r"BM_Gone .*only in baseline")
        self.assertRegex(out, r"BM_New .*only in current")

    def test_only_the_slow_benchmark_is_flagged(self):
        base = write_gbench(os.path.join(self.dir, "b2.json"), {"BM_A": self.base_times, "BM_B": self.base_times})
        cur = write_gbench(os.path.join(self.dir, "c2.json"),
                           {"BM_A": normal_sample(2), "BM_B": normal_sample(3, scale=1.2)})
        status, out, _ = run_compare("bench", base, cur)
        self.assertEqual(status, 1, out)
        lines = {l.split()[0]: l for l in out.splitlines() if l.startswith("BM_")}
        self.assertIn("REGRESSION", lines["BM_B"])
        self.assertNotIn("REGRESSION", lines["BM_A"])


# --------------------------------------------------------------------------
# suite
# --------------------------------------------------------------------------

class SuiteCompareTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.base = write_run(os.path.join(self.dir, "base"), make_records())

    def tearDown(self):
        self.tmp.cleanup()

    def cur(self, records, groups=None):
        return write_run(os.path.join(self.dir, "cur"), records, groups)

    def test_identical_runs_pass(self):
        status, out, _ = run_compare("suite", self.base, self.cur(make_records()))
        self.assertEqual(status, 0, out)
        self.assertIn("all 4 records match", out)

    def test_changed_end_is_flagged_with_key_and_field(self):
        records = make_records()
        records[2]["end"] = "collision"
        status, out, _ = run_compare("suite", self.base, self.cur(records))
        self.assertEqual(status, 1, out)
        self.assertIn(records[2]["key"], out)
        self.assertRegex(out, r"first: key '" + records[2]["key"] + r"', field 'end'")
        self.assertIn('"collision"', out)

    def test_changed_frame_field_is_flagged(self):
        records = make_records()
        records[0]["frames"][1]["p_WB_true"][2] += 1e-12
        status, out, _ = run_compare("suite", self.base, self.cur(records))
        self.assertEqual(status, 1, out)
        self.assertIn("frames[1].p_WB_true[2]", out)

    def test_timing_only_change_passes(self):
        records = make_records()
        for r in records:
            r["latency_cpu_s"] = {k: 10 * v for k, v in r["latency_cpu_s"].items()}
            for f in r["frames"]:
                f["latency_cpu_s"] *= 3.0
                f["latency_wall_s"] *= 7.0
        status, out, _ = run_compare("suite", self.base, self.cur(records))
        self.assertEqual(status, 0, out)

    def test_missing_and_added_records_are_flagged(self):
        records = make_records()
        gone = records.pop(1)["key"]
        status, out, _ = run_compare("suite", self.base, self.cur(records))
        self.assertEqual(status, 1, out)
        self.assertRegex(out, gone + r".*record missing")
        records = make_records()
        extra = dict(records[0], key="nightly/paper/sparse/103/0")
        status, out, _ = run_compare("suite", self.base, self.cur(records + [extra]))
        self.assertEqual(status, 1, out)
        self.assertRegex(out, r"nightly/paper/sparse/103/0.*record added")

    def groups(self, paper_success, paper_free=(10, 10)):
        return [{"variant": "paper", "scene_set": "sparse", "n": 10, "success": rate(*paper_success),
                 "collision_free": rate(*paper_free)},
                {"variant": "rappids", "scene_set": "sparse", "n": 10, "success": rate(9, 10),
                 "collision_free": rate(10, 10)}]

    def test_success_rate_below_ci_lower_bound_is_flagged(self):
        lo = wilson(9, 10)[0]  # about 0.596
        self.assertLess(0.5, lo)
        status, out, _ = run_compare("suite", self.base, self.cur(make_records(), self.groups((5, 10))))
        self.assertEqual(status, 1, out)
        self.assertRegex(out, r"success paper / sparse .*REGRESSION")
        self.assertNotRegex(out, r"rappids / sparse .*REGRESSION")

    def test_success_rate_drop_within_ci_passes(self):
        self.assertGreater(0.8, wilson(9, 10)[0])
        status, out, _ = run_compare("suite", self.base, self.cur(make_records(), self.groups((8, 10))))
        self.assertEqual(status, 0, out)
        self.assertIn("within baseline ci95", out)

    def test_collision_free_rate_drop_is_flagged(self):
        status, out, _ = run_compare("suite", self.base,
                                     self.cur(make_records(), self.groups((9, 10), paper_free=(6, 10))))
        self.assertEqual(status, 1, out)
        self.assertRegex(out, r"collision_free paper / sparse .*REGRESSION")

    def test_gzipped_baseline_records_are_read(self):
        import gzip
        src = os.path.join(self.base, "episodes.jsonl")
        with open(src, "rb") as f, gzip.open(src + ".gz", "wb") as g:
            g.write(f.read())
        os.remove(src)
        records = make_records()
        self.assertEqual(run_compare("suite", self.base, self.cur(records))[0], 0)
        records[3]["end"] = "timeout"
        self.assertEqual(run_compare("suite", self.base, self.cur(records))[0], 1)


# --------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------

class BadInputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.good = write_gbench(os.path.join(self.dir, "good.json"), {"BM_K": normal_sample(1)})

    def tearDown(self):
        self.tmp.cleanup()

    def assertBad(self, args, names):
        status, out, err = run_compare(*args)
        self.assertEqual(status, 2, out + err)
        self.assertIn(names, err)

    def test_missing_bench_file(self):
        missing = os.path.join(self.dir, "nope.json")
        self.assertBad(("bench", self.good, missing), missing)

    def test_malformed_bench_json(self):
        bad = os.path.join(self.dir, "bad.json")
        with open(bad, "w") as f:
            f.write('{"benchmarks": [ {"name": ')
        self.assertBad(("bench", bad, self.good), bad)

    def test_json_without_benchmarks(self):
        other = os.path.join(self.dir, "other.json")
        with open(other, "w") as f:
            json.dump({"groups": []}, f)
        self.assertBad(("bench", self.good, other), other)

    def test_missing_run_directory_and_summary(self):
        base = write_run(os.path.join(self.dir, "base"), make_records())
        missing = os.path.join(self.dir, "nope")
        self.assertBad(("suite", base, missing), missing)
        cur = write_run(os.path.join(self.dir, "cur"), make_records())
        os.remove(os.path.join(cur, "summary.json"))
        self.assertBad(("suite", base, cur), os.path.join(cur, "summary.json"))

    def test_malformed_episode_line(self):
        base = write_run(os.path.join(self.dir, "base"), make_records())
        cur = write_run(os.path.join(self.dir, "cur"), make_records())
        path = os.path.join(cur, "episodes.jsonl")
        with open(path, "a") as f:
            f.write('{"key": "x", "end": \n')
        self.assertBad(("suite", base, cur), path + ":5")

    def test_bad_option_value(self):
        self.assertEqual(run_compare("bench", self.good, self.good, "--alpha", "1.5")[0], 2)


if __name__ == "__main__":
    unittest.main()
