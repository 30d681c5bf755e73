#!/usr/bin/python3
"""Compares a nightly run against the committed baselines (results/baselines/).

Subcommands (standard library only):

  bench BASELINE.json CURRENT.json [--alpha 0.05] [--threshold 0.05]
      Google Benchmark JSON outputs written with --benchmark_repetitions=N and
      per-repetition entries ("run_type": "iteration"). Benchmarks are paired
      by run_name; for each pair: the relative change of the median cpu_time
      and the two-sided Mann-Whitney U p-value over the repetitions (as
      Google Benchmark's tools/compare.py does). A regression is
      p < alpha AND median slowdown > threshold. Benchmarks on one side only
      are listed, not failures.

  suite BASELINE_DIR CURRENT_DIR
      Run directories of `rappids-bench run` (summary.json, episodes.jsonl; a
      baseline may hold episodes.jsonl.gz instead). Quality regression: the
      current success or collision_free rate of a (variant, scene_set) group
      is below the baseline's Wilson 95 % lower bound (ci95[0]). Record
      regression: after removing the timing fields (latency_cpu_s, and
      latency_cpu_s / latency_wall_s of every frame) a record differs from the
      baseline record with the same key, or a key is missing or added.

  all BASELINE.json CURRENT.json BASELINE_DIR CURRENT_DIR [--alpha] [--threshold]
      Both of the above in one table (what scripts/nightly runs).

Prints one aligned table of what changed (name, baseline, current, change %,
p-value, verdict). Exit status: 0 no regression, 1 regression, 2 bad input
(missing file, malformed JSON, ...; the message names the file).
"""

import argparse
import gzip
import itertools
import json
import math
import os
import statistics
import sys

EXIT_OK, EXIT_REGRESSION, EXIT_BAD_INPUT = 0, 1, 2

# Timing fields of an episode record: they differ run to run by nature.
RECORD_TIMING_FIELDS = ("latency_cpu_s", "planner_stage_wall_s")
FRAME_TIMING_FIELDS = ("latency_cpu_s", "latency_wall_s")

# Both samples at most this size: exact p-value by enumeration.
EXACT_MAX_N = 8

# At most this many changed records are listed one per row.
MAX_RECORD_ROWS = 20

TIME_UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


class Label(str):
    """A table cell that is a description, not a JSON value (printed without quotes)."""


ABSENT, PRESENT, MISSING = Label("(absent)"), Label("present"), Label("(missing)")


class BadInput(Exception):
    """Unusable input; the message names the file."""


# --------------------------------------------------------------------------
# Mann-Whitney U test
# --------------------------------------------------------------------------

def _doubled_ranks(values):
    """Twice the average (mid) ranks of values, 1-based, as integers (exact)."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks2 = [0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        # Positions i..j (0-based) share ranks i+1..j+1; twice their mean:
        r2 = (i + 1) + (j + 1)
        for k in range(i, j + 1):
            ranks2[order[k]] = r2
        i = j + 1
    return ranks2


def _tie_sizes(values):
    counts = {}
    for v in values:
        counts[v] = counts.get(v, 0) + 1
    return [t for t in counts.values() if t > 1]


def mann_whitney_u(x, y):
    """Two-sided Mann-Whitney U test of samples x and y.

    Returns (U_x, p) with U_x = R_x - n_x (n_x + 1) / 2 (R_x: the rank sum of
    x, mid-ranks for ties). When both samples have <= 8 values the p-value is
    exact: all C(n, n_x) assignments of the (tied) ranks to x are enumerated
    and p = P(|U - n_x n_y / 2| >= |U_x - n_x n_y / 2|) (the permutation
    distribution conditional on the ties). Otherwise the normal approximation
    with tie correction and continuity correction:
      sigma^2 = n_x n_y / 12 * ((n + 1) - sum(t^3 - t) / (n (n - 1)))
      z = (|U_x - n_x n_y / 2| - 0.5) / sigma,  p = 2 (1 - Phi(z)),
    clipped to [0, 1]; p = 1 when all values are equal.
    """
    nx, ny = len(x), len(y)
    if nx == 0 or ny == 0:
        raise ValueError("mann_whitney_u: both samples need at least one value")
    pooled = list(x) + list(y)
    n = nx + ny
    ranks2 = _doubled_ranks(pooled)
    # Work with doubled quantities so that the exact comparison is in integers.
    r2_x = sum(ranks2[:nx])
    u2_x = r2_x - nx * (nx + 1)  # 2 * U_x
    mu2 = nx * ny  # 2 * mean of U
    u_x = u2_x / 2.0
    dev2 = abs(u2_x - mu2)
    if nx <= EXACT_MAX_N and ny <= EXACT_MAX_N:
        at_least = 0
        total = 0
        for subset in itertools.combinations(ranks2, nx):
            total += 1
            if abs(sum(subset) - nx * (nx + 1) - mu2) >= dev2:
                at_least += 1
        return u_x, min(1.0, at_least / total)
    ties = sum(t ** 3 - t for t in _tie_sizes(pooled))
    var = nx * ny / 12.0 * ((n + 1) - ties / (n * (n - 1)))
    if var <= 0.0:
        return u_x, 1.0
    z = (dev2 / 2.0 - 0.5) / math.sqrt(var)
    p = math.erfc(z / math.sqrt(2.0))  # = 2 * (1 - Phi(z))
    return u_x, max(0.0, min(1.0, p))


# --------------------------------------------------------------------------
# Reading inputs
# --------------------------------------------------------------------------

def _load_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise BadInput(f"{path}: no such file")
    except IsADirectoryError:
        raise BadInput(f"{path}: is a directory, expected a JSON file")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: malformed JSON: {e}")
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e}")


def load_benchmarks(path):
    """{run_name: {"cpu_ns": [...], "unit": str}} of a Google Benchmark JSON file."""
    doc = _load_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("benchmarks"), list):
        raise BadInput(f"{path}: not a Google Benchmark JSON output (no \"benchmarks\" list)")
    runs = {}
    for i, b in enumerate(doc["benchmarks"]):
        if not isinstance(b, dict):
            raise BadInput(f"{path}: benchmarks[{i}] is not an object")
        if b.get("run_type", "iteration") != "iteration":
            continue  # mean/median/stddev/cv aggregates: recomputed here
        if b.get("error_occurred") or b.get("skipped"):
            continue
        name = b.get("run_name", b.get("name"))
        unit = b.get("time_unit", "ns")
        cpu = b.get("cpu_time")
        if not isinstance(name, str) or not isinstance(cpu, (int, float)) or isinstance(cpu, bool):
            raise BadInput(f"{path}: benchmarks[{i}] lacks a name or a numeric cpu_time")
        if unit not in TIME_UNIT_NS:
            raise BadInput(f"{path}: benchmarks[{i}] ({name}) has unknown time_unit {unit!r}")
        entry = runs.setdefault(name, {"cpu_ns": [], "unit": unit})
        entry["cpu_ns"].append(float(cpu) * TIME_UNIT_NS[unit])
    if not runs:
        raise BadInput(f"{path}: holds no benchmark repetitions (\"run_type\": \"iteration\")")
    return runs


def _open_episodes(run_dir):
    plain = os.path.join(run_dir, "episodes.jsonl")
    packed = plain + ".gz"
    if os.path.isfile(plain):
        return plain, open(plain, "r", encoding="utf-8")
    if os.path.isfile(packed):
        return packed, gzip.open(packed, "rt", encoding="utf-8")
    raise BadInput(f"{plain}: no such file")


def load_records(run_dir):
    """{key: record} of a run directory's episodes.jsonl."""
    path, f = _open_episodes(run_dir)
    records = {}
    try:
        with f:
            for lineno, line in enumerate(f, start=1):
                if not line.strip():
                    continue
                try:
                    r = json.loads(line)
                except json.JSONDecodeError as e:
                    raise BadInput(f"{path}:{lineno}: malformed JSON: {e}")
                if not isinstance(r, dict) or not isinstance(r.get("key"), str):
                    raise BadInput(f"{path}:{lineno}: a record without a string \"key\"")
                if r["key"] in records:
                    raise BadInput(f"{path}:{lineno}: duplicate key {r['key']!r}")
                records[r["key"]] = r
    except (OSError, EOFError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: cannot read: {e}")
    return records


def _rate(obj, where):
    if not isinstance(obj, dict):
        raise BadInput(f"{where}: missing")
    try:
        k, n = int(obj["k"]), int(obj["n"])
        rate = obj.get("rate")
        ci = obj["ci95"]
        lo = ci[0]
    except (KeyError, TypeError, ValueError, IndexError):
        raise BadInput(f"{where}: expected {{\"k\", \"n\", \"rate\", \"ci95\": [lo, hi]}}")
    return {"k": k, "n": n, "rate": rate, "lo": lo, "hi": ci[1] if len(ci) > 1 else None}


def load_groups(run_dir):
    """{(variant, scene_set): {"success": rate, "collision_free": rate}} of summary.json."""
    path = os.path.join(run_dir, "summary.json")
    doc = _load_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("groups"), list):
        raise BadInput(f"{path}: not a rappids-bench summary (no \"groups\" list)")
    groups = {}
    for i, g in enumerate(doc["groups"]):
        where = f"{path}: groups[{i}]"
        if not isinstance(g, dict) or "variant" not in g or "scene_set" not in g:
            raise BadInput(f"{where}: lacks \"variant\" or \"scene_set\"")
        key = (str(g["variant"]), str(g["scene_set"]))
        groups[key] = {m: _rate(g.get(m), f"{where}.{m}") for m in ("success", "collision_free")}
    return groups


def _check_dir(run_dir):
    if not os.path.isdir(run_dir):
        raise BadInput(f"{run_dir}: no such run directory")


# --------------------------------------------------------------------------
# Comparing
# --------------------------------------------------------------------------

def deterministic_view(record):
    """The record without its timing fields (as bench/harness/suite_run.cpp)."""
    r = {k: v for k, v in record.items() if k not in RECORD_TIMING_FIELDS}
    if isinstance(r.get("frames"), list):
        r["frames"] = [{k: v for k, v in f.items() if k not in FRAME_TIMING_FIELDS}
                       if isinstance(f, dict) else f for f in r["frames"]]
    return r


def _same_scalar(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def first_difference(a, b, path=""):
    """(path, a_value, b_value) of the first difference of two JSON values, or None."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            sub = f"{path}.{k}" if path else k
            if k not in a:
                return sub, ABSENT, b[k]
            if k not in b:
                return sub, a[k], ABSENT
            d = first_difference(a[k], b[k], sub)
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}[{i}]")
            if d:
                return d
        if len(a) != len(b):
            return f"{path} (length)", len(a), len(b)
        return None
    if isinstance(a, (dict, list)) or isinstance(b, (dict, list)):
        return path, a, b
    return None if _same_scalar(a, b) else (path, a, b)


class Report:
    """The rows of the one table, and whether any is a regression."""

    def __init__(self):
        self.rows = []
        self.notes = []
        self.regressions = 0

    def add(self, name, baseline, current, change="", p_value="", verdict="", regression=False):
        self.rows.append((name, baseline, current, change, p_value, verdict))
        if regression:
            self.regressions += 1

    def print(self, out=sys.stdout):
        header = ("name", "baseline", "current", "change %", "p-value", "verdict")
        if self.rows:
            widths = [max(len(str(r[c])) for r in [header] + self.rows) for c in range(len(header))]
            right = (False, True, True, True, True, False)

            def line(r):
                cells = [str(v).rjust(w) if ra else str(v).ljust(w) for v, w, ra in zip(r, widths, right)]
                return "  ".join(cells).rstrip()

            print(line(header), file=out)
            print("  ".join("-" * w for w in widths), file=out)
            for r in self.rows:
                print(line(r), file=out)
        else:
            print("nothing changed", file=out)
        for n in self.notes:
            print(n, file=out)
        if self.regressions:
            print(f"RESULT: {self.regressions} regression(s)", file=out)
        else:
            print("RESULT: no regression", file=out)


def _fmt_time(ns, unit):
    v = ns / TIME_UNIT_NS[unit]
    return f"{v:.4g} {unit}"


def _fmt_value(v, width=28):
    s = v if isinstance(v, Label) else json.dumps(v)
    return s if len(s) <= width else s[: width - 3] + "..."


def compare_bench(base_path, cur_path, alpha, threshold, report):
    base = load_benchmarks(base_path)
    cur = load_benchmarks(cur_path)
    for name in sorted(set(base) | set(cur)):
        if name not in cur:
            b = base[name]
            report.add(name, _fmt_time(statistics.median(b["cpu_ns"]), b["unit"]), "-", "", "",
                       "only in baseline")
            continue
        if name not in base:
            c = cur[name]
            report.add(name, "-", _fmt_time(statistics.median(c["cpu_ns"]), c["unit"]), "", "",
                       "only in current")
            continue
        b, c = base[name], cur[name]
        mb, mc = statistics.median(b["cpu_ns"]), statistics.median(c["cpu_ns"])
        change = (mc - mb) / mb if mb > 0 else (0.0 if mc == mb else math.inf)
        _, p = mann_whitney_u(b["cpu_ns"], c["cpu_ns"])
        significant = p < alpha
        if significant and change > threshold:
            verdict, regression = "REGRESSION (slower)", True
        elif significant and change < -threshold:
            verdict, regression = "faster", False
        else:
            verdict, regression = "same", False
        if min(len(b["cpu_ns"]), len(c["cpu_ns"])) < 2:
            verdict += " (too few repetitions for a U test)"
        report.add(f"{name} (cpu, median of {len(b['cpu_ns'])}/{len(c['cpu_ns'])})",
                   _fmt_time(mb, b["unit"]), _fmt_time(mc, b["unit"]),
                   f"{100.0 * change:+.1f}", f"{p:.4f}", verdict, regression)
    report.notes.append(f"bench: regression = U-test p < {alpha:g} and median cpu_time slowdown > "
                        f"{100.0 * threshold:g} %")


def _fmt_rate(r):
    if r["rate"] is None:
        return f"{r['k']}/{r['n']}"
    return f"{r['k']}/{r['n']} = {r['rate']:.3f}"


def compare_suite(base_dir, cur_dir, report):
    for d in (base_dir, cur_dir):
        _check_dir(d)
    base_groups, cur_groups = load_groups(base_dir), load_groups(cur_dir)
    base_records, cur_records = load_records(base_dir), load_records(cur_dir)

    for key in sorted(set(base_groups) | set(cur_groups)):
        label = f"{key[0]} / {key[1]}"
        if key not in cur_groups:
            report.add(f"group {label}", "present", "-", "", "", "only in baseline")
            continue
        if key not in base_groups:
            report.add(f"group {label}", "-", "present", "", "", "only in current")
            continue
        for metric in ("success", "collision_free"):
            b, c = base_groups[key][metric], cur_groups[key][metric]
            if (b["k"], b["n"], b["rate"]) == (c["k"], c["n"], c["rate"]):
                continue
            change = ""
            if b["rate"] is not None and c["rate"] is not None and b["rate"] > 0:
                change = f"{100.0 * (c['rate'] - b['rate']) / b['rate']:+.1f}"
            if c["rate"] is None or b["lo"] is None:
                verdict, regression = "changed (no rate)", False
            elif c["rate"] < b["lo"]:
                verdict, regression = f"REGRESSION (below baseline ci95 lo {b['lo']:.3f})", True
            elif b["hi"] is not None and c["rate"] > b["hi"]:
                verdict, regression = "improved (above baseline ci95)", False
            else:
                verdict, regression = "changed (within baseline ci95)", False
            report.add(f"{metric} {label}", _fmt_rate(b), _fmt_rate(c), change, "", verdict, regression)

    changed = []
    for key in sorted(set(base_records) | set(cur_records)):
        if key not in cur_records:
            changed.append((key, "(record)", PRESENT, MISSING, "REGRESSION (record missing)"))
        elif key not in base_records:
            changed.append((key, "(record)", ABSENT, PRESENT, "REGRESSION (record added)"))
        else:
            d = first_difference(deterministic_view(base_records[key]), deterministic_view(cur_records[key]))
            if d:
                changed.append((key, d[0], d[1], d[2], "REGRESSION (record changed)"))
    for key, field, bv, cv, verdict in changed[:MAX_RECORD_ROWS]:
        report.add(f"record {key}: {field}", _fmt_value(bv), _fmt_value(cv), "", "", verdict)
    report.regressions += len(changed)
    if len(changed) > MAX_RECORD_ROWS:
        report.notes.append(f"... and {len(changed) - MAX_RECORD_ROWS} more changed records")
    if changed:
        key, field, bv, cv, _ = changed[0]
        report.notes.append(
            f"suite: {len(changed)} of {len(base_records)} baseline records differ (timing fields ignored); "
            f"first: key {key!r}, field {field!r}: baseline {_fmt_value(bv, 60)}, current {_fmt_value(cv, 60)}")
        report.notes.append("suite: if the change is intended, refresh the baseline with "
                            "scripts/nightly --update-baseline and commit results/baselines/")
    else:
        report.notes.append(f"suite: all {len(base_records)} records match the baseline (timing fields ignored)")


# --------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------

def _probability(text):
    v = float(text)
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"must be in (0, 1), got {text}")
    return v


def _non_negative(text):
    v = float(text)
    if not v >= 0.0 or math.isinf(v):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return v


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors are bad input too: exit 2 (argparse's default)
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


def _parser():
    p = _Parser(description=__doc__.split("\n\n")[0],
                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def timing_options(sp):
        sp.add_argument("--alpha", type=_probability, default=0.05,
                        help="U-test significance level (default 0.05)")
        sp.add_argument("--threshold", type=_non_negative, default=0.05,
                        help="relative median slowdown that counts, e.g. 0.05 = 5%% (default 0.05)")

    b = sub.add_parser("bench", help="compare two Google Benchmark JSON outputs")
    b.add_argument("baseline")
    b.add_argument("current")
    timing_options(b)
    s = sub.add_parser("suite", help="compare two rappids-bench run directories")
    s.add_argument("baseline_dir")
    s.add_argument("current_dir")
    a = sub.add_parser("all", help="bench and suite in one table")
    a.add_argument("baseline")
    a.add_argument("current")
    a.add_argument("baseline_dir")
    a.add_argument("current_dir")
    timing_options(a)
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    report = Report()
    try:
        if args.command in ("bench", "all"):
            compare_bench(args.baseline, args.current, args.alpha, args.threshold, report)
        if args.command in ("suite", "all"):
            compare_suite(args.baseline_dir, args.current_dir, report)
    except BadInput as e:
        print(f"nightly_compare: bad input: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    report.print()
    return EXIT_REGRESSION if report.regressions else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
