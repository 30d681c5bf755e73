#!/usr/bin/python3
"""Tests of the nightly checks on real builds (binaries from RAPPIDS_BINARY_DIR,
default build/): the A/B runner and comparator (scripts/nightly_ab.py,
nightly_compare.py ab) and the instruction counts (scripts/kernel_counts.py).

  python3 scripts/test_nightly_ab.py [-k PATTERN]

- The same build against itself while a competing busy process shares the
  pinned core (busy and idle in turns, so that some runs are slowed and others
  not): no regression reported.
- The test-only build with 20 % planted extra work in BM_InputFeasibility
  (rappids_micro_planted20, see bench/micro/nightly_kernels.hpp): reported by
  the A/B comparison, and BM_Clearance/0 (the same code in both) is not.
- The counts of rappids_counts_planted20 and _planted3: BM_InputFeasibility
  reported (about +20 % and +3 % instructions), BM_Clearance/0 identical.
Small kernels and short runs keep this to well under a minute of CPU; the
A/B of two full builds is scripts/nightly's.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PYTHON = "/usr/bin/python3"
BIN = os.path.join(os.environ.get("RAPPIDS_BINARY_DIR", os.path.join(ROOT, "build")), "bench")
sys.path.insert(0, HERE)
import kernel_counts  # noqa: E402
import nightly_ab  # noqa: E402
import nightly_compare as nc  # noqa: E402

BUSY = """
import time
while True:
    end = time.monotonic() + 0.3
    while time.monotonic() < end:
        pass
    time.sleep(0.2)
"""


def binary(name):
    path = os.path.join(BIN, name)
    if not os.access(path, os.X_OK):
        raise unittest.SkipTest(f"{path} not built")
    return path


def compare_ab(doc, threshold=0.05):
    report = nc.Report()
    results = nc.compare_ab(doc, 0.05, threshold, report)
    return results, report


class AbOnRealBuildsTest(unittest.TestCase):
    def test_same_build_with_a_busy_process_on_the_core_is_not_a_regression(self):
        micro = binary("rappids_micro")
        busy = subprocess.Popen(["taskset", "-c", "0", PYTHON, "-c", BUSY])
        try:
            doc = nightly_ab.run_ab(micro, micro, "^BM_InputFeasibility$|^BM_Clearance/0$|"
                                    "^BM_RenderDepth/rho_x100:5/branches:0/threads:1/real_time$",
                                    rounds=8, min_time=0.1, cpu=0, log=open(os.devnull, "w"))
        finally:
            busy.kill()
            busy.wait()
        results, report = compare_ab(doc)
        self.assertEqual(len(results), 3)
        self.assertEqual(report.regressions, 0, results)
        for name, r in results.items():
            self.assertFalse(r["regression"], f"{name}: {r}")

    def test_planted_twenty_percent_is_reported(self):
        doc = nightly_ab.run_ab(binary("rappids_micro"), binary("rappids_micro_planted20"),
                                "^BM_InputFeasibility$|^BM_Clearance/0$", rounds=12, min_time=0.2, cpu=0,
                                log=open(os.devnull, "w"))
        results, report = compare_ab(doc)
        self.assertTrue(results["BM_InputFeasibility"]["regression"], results["BM_InputFeasibility"])
        self.assertGreater(results["BM_InputFeasibility"]["ratio"], 1.1)
        self.assertFalse(results["BM_Clearance/0"]["regression"], results["BM_Clearance/0"])
        self.assertEqual(report.regressions, 1)


class CountsOnRealBuildsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        regex = "^BM_InputFeasibility$|^BM_Clearance/0$"
        cls.counts = {}
        for variant in ("", "_planted20", "_planted3"):
            driver = binary("rappids_counts" + variant)
            cls.counts[variant] = kernel_counts.run_counts(driver, regex, cache_sim=False)["kernels"]

    def compare(self, variant):
        report = nc.Report()
        nc.compare_counts(self.counts[""], self.counts[variant], 0.01, report)
        return report

    def change(self, variant, name):
        return self.counts[variant][name]["Ir"] / self.counts[""][name]["Ir"] - 1.0

    def test_planted_twenty_percent_is_reported(self):
        self.assertAlmostEqual(self.change("_planted20", "BM_InputFeasibility"), 0.20, delta=0.02)
        self.assertEqual(self.change("_planted20", "BM_Clearance/0"), 0.0)
        self.assertEqual(self.compare("_planted20").regressions, 1)

    def test_planted_three_percent_is_reported(self):
        self.assertAlmostEqual(self.change("_planted3", "BM_InputFeasibility"), 0.03, delta=0.006)
        self.assertEqual(self.change("_planted3", "BM_Clearance/0"), 0.0)
        self.assertEqual(self.compare("_planted3").regressions, 1)

    def test_counts_are_exact_run_to_run(self):
        again = kernel_counts.run_counts(binary("rappids_counts"), "^BM_InputFeasibility$", cache_sim=False)
        self.assertEqual(again["kernels"]["BM_InputFeasibility"], self.counts[""]["BM_InputFeasibility"])


if __name__ == "__main__":
    unittest.main()
