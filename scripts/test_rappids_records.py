#!/usr/bin/python3
"""Tests of scripts/rappids_records.py, the one module the scripts load run
directories with: plain and gzipped records alike, errors that name file and
line, keys, run.json / summary.json / frames.csv.gz, deterministic_view."""

import gzip
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import rappids_records as rr  # noqa: E402

RECORDS = [
    {"key": "a/s1/e0/paper", "variant": "paper", "end": "reached", "cause": "reached",
     "latency_cpu_s": {"p50": 0.1}, "planner_stage_wall_s": {"check": 0.2},
     "frames": [{"t_s": 0.0, "latency_cpu_s": 0.1, "latency_wall_s": 0.2, "planned": True}]},
    {"key": "a/s1/e0/rappids", "variant": "rappids", "end": "collision", "cause": "ground", "frames": []},
    {"key": "a/s2/e0/paper", "variant": "paper", "end": "timeout", "frames": []},
]


def write_lines(path, lines):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "wt", encoding="utf-8") as f:
        f.write("".join(lines))


class RecordsTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.d = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def lines(self):
        out = [json.dumps(r, sort_keys=True) + "\n" for r in RECORDS]
        out.insert(1, "\n")  # a blank line is skipped but counted
        out.insert(3, "  \t\n")
        return out

    def test_plain_and_gzip_read_alike(self):
        write_lines(os.path.join(self.d, "episodes.jsonl"), self.lines())
        plain = rr.read_records(self.d)
        self.assertEqual(plain, RECORDS)
        gz_dir = os.path.join(self.d, "gz")
        os.makedirs(gz_dir)
        write_lines(os.path.join(gz_dir, "episodes.jsonl.gz"), self.lines())
        self.assertEqual(rr.episodes_path(gz_dir), os.path.join(gz_dir, "episodes.jsonl.gz"))
        self.assertEqual(rr.read_records(gz_dir), plain)
        numbered = rr.read_json_lines(os.path.join(gz_dir, "episodes.jsonl.gz"))
        self.assertEqual([n for n, _ in numbered], [1, 3, 5])
        self.assertEqual(list(rr.records_by_key(gz_dir)), [r["key"] for r in RECORDS])

    def test_errors_name_file_and_line(self):
        path = os.path.join(self.d, "episodes.jsonl")
        bad = self.lines()
        bad.insert(4, '{"key": \n')  # line 5
        write_lines(path, bad)
        with self.assertRaises(rr.RecordError) as c:
            rr.read_records(self.d)
        self.assertTrue(str(c.exception).startswith(path + ":5: malformed JSON: "), str(c.exception))
        write_lines(path, ['{"key": "x"}\n', "[1, 2]\n"])
        with self.assertRaises(rr.RecordError) as c:
            rr.read_records(self.d)
        self.assertEqual(str(c.exception), path + ":2: not a JSON object")
        write_lines(path, ['{"key": "x"}\n', '{"key": "x"}\n'])
        with self.assertRaises(rr.RecordError) as c:
            rr.records_by_key(self.d)
        self.assertEqual(str(c.exception), path + ":2: duplicate key 'x'")
        write_lines(path, ['{"key": 3}\n'])
        with self.assertRaises(rr.RecordError) as c:
            rr.records_by_key(self.d)
        self.assertEqual(str(c.exception), path + ':1: a record without a string "key"')

    def test_a_missing_file_is_an_error_unless_optional(self):
        with self.assertRaises(rr.RecordError) as c:
            rr.read_records(self.d)
        self.assertEqual(str(c.exception), os.path.join(self.d, "episodes.jsonl") + ": no such file (nor .gz)")
        self.assertEqual(rr.read_records(self.d, required=False), [])
        with self.assertRaises(rr.RecordError) as c:
            rr.read_json_lines(os.path.join(self.d, "scenes.jsonl"))
        self.assertEqual(str(c.exception), os.path.join(self.d, "scenes.jsonl") + ": no such file")
        self.assertEqual(rr.frame_columns(self.d, ("variant",)), {})

    def test_a_truncated_gzip_file_is_an_error(self):
        path = os.path.join(self.d, "episodes.jsonl.gz")
        write_lines(path, self.lines() * 50)
        with open(path, "rb") as f:
            data = f.read()
        with open(path, "wb") as f:
            f.write(data[: len(data) // 2])
        with self.assertRaises(rr.RecordError) as c:
            rr.read_records(self.d)
        self.assertTrue(str(c.exception).startswith(path + ": cannot read: "), str(c.exception))

    def test_run_summary_and_json_files(self):
        with self.assertRaises(rr.RecordError) as c:
            rr.read_run(self.d)
        self.assertEqual(str(c.exception), os.path.join(self.d, "run.json") + ": no such file")
        with open(os.path.join(self.d, "run.json"), "w") as f:
            json.dump({"schema": "x", "suite": {"suite": "smoke"}}, f)
        self.assertEqual(rr.read_run(self.d)["suite"]["suite"], "smoke")
        with open(os.path.join(self.d, "summary.json"), "w") as f:
            json.dump({"suite": {}}, f)
        with self.assertRaises(rr.RecordError) as c:
            rr.read_summary(self.d)
        self.assertEqual(str(c.exception),
                         os.path.join(self.d, "summary.json") + ': not a rappids-bench summary (no "groups" list)')
        with open(os.path.join(self.d, "summary.json"), "w") as f:
            f.write("{\"groups\": [")
        with self.assertRaises(rr.RecordError) as c:
            rr.read_summary(self.d)
        self.assertTrue(str(c.exception).startswith(os.path.join(self.d, "summary.json") + ": malformed JSON: "))
        episode = os.path.join(self.d, "e.json.gz")
        write_lines(episode, [json.dumps({"episode": RECORDS[0]})])
        self.assertEqual(rr.read_json(episode)["episode"], RECORDS[0])

    def test_frame_columns(self):
        text = 'variant,scene_set,seed,latency_cpu_s,planned\npaper,"a,b",1,0.5,1\nrappids,a,2,,0\n'
        path = os.path.join(self.d, "frames.csv.gz")
        with gzip.open(path, "wt", newline="") as f:
            f.write(text)
        self.assertEqual(rr.frame_columns(self.d, ("planned", "scene_set", "latency_cpu_s")), {
            "planned": ["1", "0"], "scene_set": ["a,b", "a"], "latency_cpu_s": ["0.5", ""]})
        with self.assertRaises(rr.RecordError) as c:
            rr.frame_columns(self.d, ("variant", "k_V"))
        self.assertEqual(str(c.exception), f"{path}: no column k_V")
        with gzip.open(path, "wt", newline="") as f:
            f.write(text + "paper,a\n")
        with self.assertRaises(rr.RecordError) as c:
            rr.frame_columns(self.d, ("variant",))
        self.assertEqual(str(c.exception), f"{path}:4: 2 fields, the header has 5")

    def test_deterministic_view_strips_only_the_timings(self):
        v = rr.deterministic_view(RECORDS[0])
        self.assertNotIn("latency_cpu_s", v)
        self.assertNotIn("planner_stage_wall_s", v)
        self.assertEqual(v["frames"], [{"t_s": 0.0, "planned": True}])
        self.assertEqual(v["key"], RECORDS[0]["key"])
        self.assertIn("latency_cpu_s", RECORDS[0])  # the record itself is untouched
        self.assertEqual(rr.cause_of(RECORDS[2]), "unknown")


if __name__ == "__main__":
    unittest.main()
