#!/usr/bin/python3
"""Tests of scripts/paper_effects.py: McNemar's exact p against hand-computed
values (the same cases as metrics/test/test_statistics.cpp), and the committed
results/paper/effects.md regenerated from the committed records."""

import importlib.util
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCRIPT = os.path.join(HERE, "paper_effects.py")

_spec = importlib.util.spec_from_file_location("paper_effects", SCRIPT)
pe = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pe)


class McNemarTest(unittest.TestCase):
    def test_hand_computed(self):
        self.assertAlmostEqual(pe.mcnemar_p(1, 9), 22.0 / 1024.0, places=15)  # 2 (1 + 10) / 2^10
        self.assertAlmostEqual(pe.mcnemar_p(9, 1), 22.0 / 1024.0, places=15)
        self.assertAlmostEqual(pe.mcnemar_p(0, 7), 2.0 / 128.0, places=15)
        self.assertEqual(pe.mcnemar_p(5, 5), 1.0)
        self.assertEqual(pe.mcnemar_p(0, 0), 1.0)
        self.assertEqual(pe.mcnemar_p(3, 4), 1.0)  # doubled tail 2 * 64/128 > 1: capped

    def test_doubled_tail_by_counting(self):
        from math import comb
        for b in range(0, 40):
            for c in range(0, 40):
                if b + c == 0:
                    continue
                n, k = b + c, min(b, c)
                want = min(1.0, 2.0 * sum(comb(n, i) for i in range(k + 1)) / 2.0 ** n)
                self.assertAlmostEqual(pe.mcnemar_p(b, c), want, delta=1e-13 * max(want, 1e-300) + 1e-300,
                                       msg=f"b={b} c={c}")


class CommittedEffectsTest(unittest.TestCase):
    def test_effects_md_regenerates_from_the_committed_records(self):
        committed = os.path.join(ROOT, "results", "paper", "effects.md")
        if not os.path.exists(os.path.join(ROOT, "results", "paper", "episodes.jsonl.gz")):
            self.skipTest("no committed paper records")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "effects.md")
            subprocess.run(["/usr/bin/python3", SCRIPT, os.path.join(ROOT, "results", "paper"), out],
                           check=True, timeout=120)
            with open(out) as f:
                new = f.read().splitlines()
        with open(committed) as f:
            old = f.read().splitlines()
        # Line 1 is a comment naming the run directory as it was given: only the rest is compared.
        self.assertTrue(old[0].startswith("<!-- scripts/paper_effects.py "))
        self.assertEqual(new[1:], old[1:])


if __name__ == "__main__":
    unittest.main()
