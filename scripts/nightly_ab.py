#!/usr/bin/python3
"""Runs two builds' benchmark kernels interleaved on one pinned core (A/B).

usage: nightly_ab.py --a BIN_A --b BIN_B --out AB.json [--filter REGEX]
                     [--rounds 10] [--min-time 0.5] [--cpu 0] [--a-commit C] [--b-commit C]

BIN_A (the baseline build's rappids_micro) and BIN_B (the candidate's) are
listed with the filter; for each kernel both have, ROUNDS rounds run it once
in A and once in B (one process each, --benchmark_repetitions=1,
--benchmark_min_time=MIN_TIME), alternating the order A B, B A, ... so that
neither side always runs first, both under `taskset -c CPU`. The pair of a
round ran seconds apart on the same core, so a slower or busier machine slows
both. Kernels are taken in turn within a round, so slow drift spreads over
all of them. Writes AB.json for `nightly_compare.py ab`: per kernel the A and
B samples (the benchmark's timed figure in ns, see nightly_compare.timed_figure),
and the kernels only one side has. Progress goes to stderr.
"""

import argparse
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import nightly_compare as nc  # noqa: E402


class RunError(Exception):
    pass


def list_kernels(binary, regex):
    p = subprocess.run([binary, "--benchmark_list_tests=true", f"--benchmark_filter={regex}"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RunError(f"{binary} --benchmark_list_tests failed ({p.returncode}): {p.stderr.strip()}")
    return [line.strip() for line in p.stdout.splitlines() if line.strip()]


def exact_filter(name):
    # Google Benchmark matches the filter as a regex against the whole name.
    return "^" + re.sub(r"([.^$|()\[\]{}*+?\\])", r"\\\1", name) + "$"


def run_once(binary, name, min_time, pin):
    """(figure in ns, the JSON context) of one run of one kernel."""
    cmd = pin + [binary, f"--benchmark_filter={exact_filter(name)}", "--benchmark_repetitions=1",
                 f"--benchmark_min_time={min_time:g}", "--benchmark_format=json"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RunError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()[-2000:]}")
    try:
        doc = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        raise RunError(f"{' '.join(cmd)}: malformed JSON output: {e}")
    runs = [b for b in doc.get("benchmarks", []) if b.get("run_type", "iteration") == "iteration"
            and b.get("run_name", b.get("name")) == name]
    if len(runs) != 1:
        raise RunError(f"{' '.join(cmd)}: expected one run of {name}, got {len(runs)}")
    b = runs[0]
    if b.get("error_occurred"):
        raise RunError(f"{' '.join(cmd)}: {name}: {b.get('error_message')}")
    t = b[nc.timed_figure(name)] * nc.TIME_UNIT_NS[b.get("time_unit", "ns")]
    return t, b.get("time_unit", "ns"), doc.get("context", {})


def run_ab(bin_a, bin_b, regex, rounds, min_time, cpu, log=sys.stderr):
    pin = []
    if cpu is not None:
        if shutil.which("taskset") is None:
            print("nightly_ab: taskset not found; the runs are not pinned", file=log)
            cpu = None
        else:
            pin = ["taskset", "-c", str(cpu)]
    names_a, names_b = list_kernels(bin_a, regex), list_kernels(bin_b, regex)
    common = [n for n in names_a if n in names_b]
    if not common:
        raise RunError(f"no kernel matching {regex!r} is in both {bin_a} and {bin_b}")
    kernels = {n: {"a_ns": [], "b_ns": [], "unit": "ns", "figure": nc.timed_figure(n)} for n in common}
    contexts = {}
    t_start = time.monotonic()
    for r in range(rounds):
        for i, name in enumerate(common):
            order = (("a", bin_a), ("b", bin_b)) if (r + i) % 2 == 0 else (("b", bin_b), ("a", bin_a))
            for side, binary in order:
                t, unit, context = run_once(binary, name, min_time, pin)
                kernels[name][f"{side}_ns"].append(t)
                kernels[name]["unit"] = unit
                contexts.setdefault(side, context)
        print(f"nightly_ab: round {r + 1}/{rounds} done ({time.monotonic() - t_start:.0f} s)", file=log)
    return {"schema": "rappids-bench.ab.v1",
            "date": datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat(),
            "cpu": cpu, "rounds": rounds, "min_time_s": min_time, "filter": regex,
            "wall_time_s": round(time.monotonic() - t_start, 1),
            "a": {"binary": bin_a, "context": contexts.get("a", {})},
            "b": {"binary": bin_b, "context": contexts.get("b", {})},
            "kernels": kernels,
            "only_a": [n for n in names_a if n not in names_b],
            "only_b": [n for n in names_b if n not in names_a]}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--a", required=True, help="baseline build's rappids_micro")
    p.add_argument("--b", required=True, help="candidate build's rappids_micro")
    p.add_argument("--out", required=True, help="A/B samples (JSON) for nightly_compare.py ab")
    p.add_argument("--filter", default=".", help="--benchmark_filter regex")
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--min-time", type=float, default=0.5, help="--benchmark_min_time per run [s]")
    p.add_argument("--cpu", type=int, default=0, help="core both sides are pinned to; -1: not pinned")
    p.add_argument("--a-commit", help="commit of A (recorded; default: A's benchmark context)")
    p.add_argument("--b-commit", help="commit of B (recorded; default: B's benchmark context)")
    args = p.parse_args(argv)
    if args.rounds < 2:
        p.error("--rounds must be at least 2")
    try:
        doc = run_ab(args.a, args.b, args.filter, args.rounds, args.min_time, None if args.cpu < 0 else args.cpu)
    except (RunError, OSError) as e:
        print(f"nightly_ab: {e}", file=sys.stderr)
        return 2
    for side, commit in (("a", args.a_commit), ("b", args.b_commit)):
        doc[side]["commit"] = commit or doc[side]["context"].get("rappids_git_commit")
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
