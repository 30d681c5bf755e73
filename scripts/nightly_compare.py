#!/usr/bin/python3
"""Compares a nightly run: same-machine A/B timings, instruction counts, suite records.

Subcommands:

  ab AB.json [--alpha 0.05] [--threshold 0.05] [--test wilcoxon|mannwhitney]
      The interleaved A/B runs written by scripts/nightly_ab.py: per kernel
      the samples of A (baseline build) and B (candidate build), run
      alternately on the same pinned core, sample i of A next to sample i of
      B. Per kernel: the median of the paired ratios B_i / A_i and a one-sided
      test that the ratio exceeds 1 + threshold (the threshold is on the
      ratio): Wilcoxon's signed-rank test of log(B_i / A_i) - log(1 + threshold)
      > 0 (default; scipy.stats.wilcoxon), or Mann-Whitney's U test of
      B > (1 + threshold) A over the unpaired samples (scipy.stats.mannwhitneyu).
      A regression is p < alpha; "faster" the same test the other way round
      (ratio below 1 / (1 + threshold)). The timed figure is the benchmark's
      own: real (wall or manual) time for a run named .../real_time or
      .../manual_time, CPU time otherwise.

      Fewer rounds than can reach p < alpha (2^-n for the paired test, so
      at least 5 at alpha 0.05; 1 / C(2n, n) for the U test) are bad input,
      never a pass.

  rounds N [--alpha 0.05] [--test wilcoxon|mannwhitney]
      Exit 2 unless N rounds can show a regression at alpha.

  counts BASELINE.json CURRENT.json [--tolerance 0.01]
      Instruction counts of scripts/kernel_counts.py (per kernel, Ir per unit
      under callgrind, and simulated cache misses). A regression is an Ir
      change by more than the tolerance either way (the counts are exact, so
      any change is real; the tolerance lets small compiler or library
      drift through); cache-miss changes are listed, not failures.

  bench BASELINE.json CURRENT.json [--alpha 0.05] [--threshold 0.05]
      Two Google Benchmark JSON outputs with per-repetition entries, e.g. a
      stored one against today's (history only: they may come from different
      machines and days, which the A/B comparison exists to avoid). Per
      benchmark the relative change of the median and the two-sided
      Mann-Whitney U p-value (scipy); a regression is p < alpha AND median
      slowdown > threshold.

  suite BASELINE_DIR CURRENT_DIR
      Run directories of `rappids-bench run` (summary.json, episodes.jsonl; a
      baseline may hold episodes.jsonl.gz instead). Quality regression: the
      current success or collision_free rate of a (variant, scene_set) group
      is below the baseline's Wilson 95 % lower bound (ci95[0]). Record
      regression: after removing the timing fields (latency_cpu_s, and
      latency_cpu_s / latency_wall_s of every frame) a record differs from the
      baseline record with the same key, or a key is missing or added.

  nightly [--ab AB.json] [--counts BASELINE.json CURRENT.json]
          [--suite BASELINE_DIR CURRENT_DIR] [--history HISTORY.jsonl]
          [--alpha] [--threshold] [--tolerance] [--test]
      Any of the above in one table (what scripts/nightly runs); with
      --history, appends one JSON line: candidate and baseline commit, date,
      machine, and per kernel the A/B ratio, p-value, medians and the
      candidate's counts (scripts/plot_nightly_history.py plots it).

Prints one aligned table of what changed (name, baseline, current, change %,
p-value, verdict). Exit status: 0 no regression, 1 regression, 2 bad input
(missing file, malformed JSON, ...; the message names the file).
"""

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402

EXIT_OK, EXIT_REGRESSION, EXIT_BAD_INPUT = 0, 1, 2

# Timing fields of an episode record: they differ run to run by nature.
RECORD_TIMING_FIELDS = rappids_records.RECORD_TIMING_FIELDS
FRAME_TIMING_FIELDS = rappids_records.FRAME_TIMING_FIELDS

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
# Tests (scipy.stats)
# --------------------------------------------------------------------------

def mann_whitney_u(x, y):
    """Two-sided Mann-Whitney U test of samples x and y (scipy.stats.mannwhitneyu).

    Returns (U_x, p) with U_x = R_x - n_x (n_x + 1) / 2 (R_x: the rank sum of
    x, mid-ranks for ties). The p-value is exact when both samples have at
    most EXACT_MAX_N values and no ties; otherwise the normal approximation
    with tie and continuity correction. p = 1 when all values are equal.
    """
    x, y = list(x), list(y)
    if not x or not y:
        raise ValueError("mann_whitney_u: both samples need at least one value")
    pooled = x + y
    if all(v == pooled[0] for v in pooled):
        return len(x) * len(y) / 2.0, 1.0
    exact = len(x) <= EXACT_MAX_N and len(y) <= EXACT_MAX_N and len(set(pooled)) == len(pooled)
    r = stats.mannwhitneyu(x, y, alternative="two-sided", method="exact" if exact else "asymptotic")
    return float(r.statistic), max(0.0, min(1.0, float(r.pvalue)))


def ratio_test(a, b, threshold, test="wilcoxon"):
    """One-sided p-values (p_slower, p_faster) that B's figure exceeds A's by
    more than the factor 1 + threshold (p_slower), or is below A's by more than
    1 / (1 + threshold) (p_faster).

    wilcoxon: a and b are paired (sample i of each next to each other in
    time); Wilcoxon's signed-rank test of d_i = log(b_i / a_i) - log(1 +
    threshold) (and + log(1 + threshold) for faster); zero differences are
    dropped, the exact distribution is used up to 50 pairs without ties.
    mannwhitney: unpaired; U test of b against (1 + threshold) a (and a / (1 +
    threshold)). No usable pair / sample: p = 1.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    shift = math.log1p(threshold)
    if test == "wilcoxon":
        if len(a) != len(b):
            raise ValueError("ratio_test: paired samples of different lengths")
        logr = np.log(b) - np.log(a)

        def one_sided(d, alternative):
            d = d[d != 0.0]
            if len(d) == 0:
                return 1.0
            return float(stats.wilcoxon(d, alternative=alternative).pvalue)

        return one_sided(logr - shift, "greater"), one_sided(logr + shift, "less")
    if test == "mannwhitney":
        la, lb = np.log(a), np.log(b)

        def one_sided(x, y, alternative):
            if np.all(np.concatenate([x, y]) == x[0]):
                return 1.0
            return float(stats.mannwhitneyu(y, x, alternative=alternative).pvalue)

        return one_sided(la + shift, lb, "greater"), one_sided(la - shift, lb, "less")
    raise ValueError(f"ratio_test: unknown test {test!r}")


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


def timed_figure(run_name):
    """The field holding a benchmark's own timed figure: real_time for runs
    named .../real_time (UseRealTime) or .../manual_time (UseManualTime),
    cpu_time otherwise (as Google Benchmark reports them)."""
    return "real_time" if run_name.endswith(("/real_time", "/manual_time")) else "cpu_time"


def kernel_name(run_name):
    """The kernel's name without the time suffix (as rappids_counts names it)."""
    for suffix in ("/real_time", "/manual_time"):
        if run_name.endswith(suffix):
            return run_name[: -len(suffix)]
    return run_name


def load_benchmarks(path):
    """{run_name: {"ns": [...], "unit": str}} of a Google Benchmark JSON file
    (per repetition: the timed figure, see timed_figure, in ns)."""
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
        t = b.get(timed_figure(name)) if isinstance(name, str) else None
        if not isinstance(name, str) or not isinstance(t, (int, float)) or isinstance(t, bool):
            raise BadInput(f"{path}: benchmarks[{i}] lacks a name or a numeric {timed_figure(str(name))}")
        if unit not in TIME_UNIT_NS:
            raise BadInput(f"{path}: benchmarks[{i}] ({name}) has unknown time_unit {unit!r}")
        entry = runs.setdefault(name, {"ns": [], "unit": unit})
        entry["ns"].append(float(t) * TIME_UNIT_NS[unit])
    if not runs:
        raise BadInput(f"{path}: holds no benchmark repetitions (\"run_type\": \"iteration\")")
    return runs


def _positive_list(v):
    return (isinstance(v, list) and v and
            all(isinstance(x, (int, float)) and not isinstance(x, bool) and x > 0 and math.isfinite(x) for x in v))


def load_ab(path):
    """The A/B document of scripts/nightly_ab.py, validated."""
    doc = _load_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("kernels"), dict):
        raise BadInput(f"{path}: not an A/B run of scripts/nightly_ab.py (no \"kernels\" object)")
    for name, k in doc["kernels"].items():
        if not isinstance(k, dict) or not _positive_list(k.get("a_ns")) or not _positive_list(k.get("b_ns")):
            raise BadInput(f"{path}: kernels[{name!r}] needs positive \"a_ns\" and \"b_ns\" lists")
        if len(k["a_ns"]) != len(k["b_ns"]):
            raise BadInput(f"{path}: kernels[{name!r}]: {len(k['a_ns'])} A samples, {len(k['b_ns'])} B samples")
        if k.get("unit", "ns") not in TIME_UNIT_NS:
            raise BadInput(f"{path}: kernels[{name!r}] has unknown unit {k.get('unit')!r}")
    for side in ("only_a", "only_b"):
        if not isinstance(doc.get(side, []), list):
            raise BadInput(f"{path}: {side} is not a list")
    return doc


def load_counts(path):
    """{kernel: {"Ir": per unit, ...}} of a scripts/kernel_counts.py file."""
    doc = _load_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("kernels"), dict):
        raise BadInput(f"{path}: not a kernel_counts.py output (no \"kernels\" object)")
    for name, k in doc["kernels"].items():
        ir = k.get("Ir") if isinstance(k, dict) else None
        if not isinstance(ir, (int, float)) or isinstance(ir, bool) or not ir > 0:
            raise BadInput(f"{path}: kernels[{name!r}] lacks a positive \"Ir\"")
    return doc["kernels"]


def load_records(run_dir):
    """{key: record} of a run directory's episodes.jsonl (or .jsonl.gz)."""
    try:
        return rappids_records.records_by_key(run_dir)
    except rappids_records.RecordError as e:
        raise BadInput(str(e))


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
    try:
        doc = rappids_records.read_summary(run_dir)
    except rappids_records.RecordError as e:
        raise BadInput(str(e))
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

deterministic_view = rappids_records.deterministic_view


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

    def print(self, out=None):
        out = out or sys.stdout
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
            report.add(name, _fmt_time(statistics.median(b["ns"]), b["unit"]), "-", "", "",
                       "only in baseline")
            continue
        if name not in base:
            c = cur[name]
            report.add(name, "-", _fmt_time(statistics.median(c["ns"]), c["unit"]), "", "",
                       "only in current")
            continue
        b, c = base[name], cur[name]
        mb, mc = statistics.median(b["ns"]), statistics.median(c["ns"])
        change = (mc - mb) / mb if mb > 0 else (0.0 if mc == mb else math.inf)
        _, p = mann_whitney_u(b["ns"], c["ns"])
        significant = p < alpha
        if significant and change > threshold:
            verdict, regression = "REGRESSION (slower)", True
        elif significant and change < -threshold:
            verdict, regression = "faster", False
        else:
            verdict, regression = "same", False
        if min(len(b["ns"]), len(c["ns"])) < 2:
            verdict += " (too few repetitions for a U test)"
        report.add(f"{name} (median of {len(b['ns'])}/{len(c['ns'])})",
                   _fmt_time(mb, b["unit"]), _fmt_time(mc, b["unit"]),
                   f"{100.0 * change:+.1f}", f"{p:.4f}", verdict, regression)
    report.notes.append(f"bench: regression = U-test p < {alpha:g} and median slowdown > "
                        f"{100.0 * threshold:g} % (stored timings: another day or machine is part of the change)")


def smallest_p(n, test="wilcoxon"):
    """The smallest one-sided p-value the A/B test can give on n rounds: 2^-n
    for the exact signed-rank test of n pairs (every difference of one sign),
    1 / C(2n, n) for the U test of two samples of n (fully separated)."""
    if test == "wilcoxon":
        return 0.5 ** n
    return 1.0 / math.comb(2 * n, n)


def rounds_needed(alpha, test="wilcoxon"):
    """The fewest rounds whose smallest p-value is below alpha."""
    n = 1
    while smallest_p(n, test) >= alpha:
        n += 1
    return n


def check_rounds(n, alpha, test="wilcoxon", what="the A/B"):
    """BadInput when n rounds can never show p < alpha: such a comparison
    would call any slowdown 'same' and exit 0."""
    if smallest_p(n, test) >= alpha:
        raise BadInput(f"{what} has {n} round(s): the {test} test's smallest one-sided p on {n} is "
                       f"{smallest_p(n, test):.4g}, never below alpha {alpha:g}, so no slowdown could be "
                       f"reported; run at least {rounds_needed(alpha, test)} rounds (ROUNDS)")


def ab_kernel_results(doc, alpha, threshold, test="wilcoxon"):
    """{kernel name: result dict} of an A/B document (see compare_ab)."""
    out = {}
    for name, k in doc["kernels"].items():
        a, b = k["a_ns"], k["b_ns"]
        check_rounds(len(a), alpha, test, f"kernel {name}")
        ratios = [y / x for x, y in zip(a, b)]
        p_slow, p_fast = ratio_test(a, b, threshold, test)
        if p_slow < alpha:
            verdict, regression = "REGRESSION (slower)", True
        elif p_fast < alpha:
            verdict, regression = "faster", False
        else:
            verdict, regression = "same", False
        out[name] = {"ratio": statistics.median(ratios), "ratio_min": min(ratios), "ratio_max": max(ratios),
                     "p": p_slow if statistics.median(ratios) >= 1.0 else p_fast, "p_slower": p_slow,
                     "p_faster": p_fast, "a_ns": statistics.median(a), "b_ns": statistics.median(b),
                     "n": len(a), "unit": k.get("unit", "ns"), "verdict": verdict, "regression": regression}
    return out


def compare_ab(doc, alpha, threshold, report, test="wilcoxon"):
    results = ab_kernel_results(doc, alpha, threshold, test)
    for name, r in results.items():
        report.add(f"{name} (A/B, median of {r['n']} ratios {r['ratio_min']:.3f}..{r['ratio_max']:.3f})",
                   _fmt_time(r["a_ns"], r["unit"]), _fmt_time(r["b_ns"], r["unit"]),
                   f"{100.0 * (r['ratio'] - 1.0):+.1f}", f"{r['p']:.4f}", r["verdict"], r["regression"])
    for side, where in (("only_a", "only in baseline build"), ("only_b", "only in candidate build")):
        for name in doc.get(side, []):
            report.add(f"{name} (A/B)", "present" if side == "only_a" else "-",
                       "present" if side == "only_b" else "-", "", "", where)
    how = ("Wilcoxon signed-rank of the paired log ratios" if test == "wilcoxon"
           else "Mann-Whitney U of the unpaired samples")
    report.notes.append(f"A/B: baseline build A and candidate B interleaved on one pinned core; regression = "
                        f"{how}, one-sided p < {alpha:g} that B/A > {1.0 + threshold:g}")
    return results


def compare_counts(base, cur, tolerance, report, only=None):
    """Ir per unit of each kernel: a change beyond the relative tolerance either
    way is a regression (a count is a golden value: an intended change is
    accepted by refreshing the baseline); cache-miss changes are listed."""
    names = sorted((set(base) | set(cur)) if only is None else (set(only) & (set(base) | set(cur))))
    changed = 0
    for name in names:
        if name not in cur:
            report.add(f"{name} (Ir/unit)", f"{base[name]['Ir']:.6g}", "-", "", "", "only in baseline")
            continue
        if name not in base:
            report.add(f"{name} (Ir/unit)", "-", f"{cur[name]['Ir']:.6g}", "", "", "only in current")
            continue
        b, c = base[name]["Ir"], cur[name]["Ir"]
        change = (c - b) / b
        if abs(change) > tolerance:
            verdict, regression = ("REGRESSION (more instructions)" if change > 0
                                   else "REGRESSION (fewer instructions: refresh the counts)"), True
        elif change != 0.0:
            verdict, regression = f"changed (within {100.0 * tolerance:g} %)", False
        else:
            verdict, regression = None, False
        if verdict:
            changed += 1
            report.add(f"{name} (Ir/unit)", f"{b:.6g}", f"{c:.6g}", f"{100.0 * change:+.2f}", "", verdict, regression)
        for ev in ("D1mr", "DLmr"):
            if ev in base[name] and ev in cur[name] and base[name][ev] != cur[name][ev]:
                bv, cv = base[name][ev], cur[name][ev]
                pct = f"{100.0 * (cv - bv) / bv:+.1f}" if bv > 0 else ""
                report.add(f"{name} ({ev}/unit)", f"{bv:.4g}", f"{cv:.4g}", pct, "", "listed (cache simulation)")
    same = len([n for n in names if n in base and n in cur]) - changed
    report.notes.append(f"counts: {same} kernel(s) with identical instruction counts; regression = Ir per unit "
                        f"(callgrind) changed by more than {100.0 * tolerance:g} %")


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


def history_entry(ab_results, ab_doc, counts, report, commit=None, baseline_commit=None):
    """One line of the nightly history: commit, date, machine, per kernel the
    A/B ratio and the candidate's counts."""
    kernels = {}
    for name, r in (ab_results or {}).items():
        kernels.setdefault(kernel_name(name), {}).update(
            {"ratio": r["ratio"], "p": r["p"], "a_ns": r["a_ns"], "b_ns": r["b_ns"], "verdict": r["verdict"]})
    for name, c in (counts or {}).items():
        kernels.setdefault(name, {}).update({k: v for k, v in c.items() if k != "units"})
    context = (ab_doc or {}).get("b", {}).get("context", {})
    return {"schema": "rappids-bench.nightly-history.v1",
            "date": datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat(),
            "commit": commit or (ab_doc or {}).get("b", {}).get("commit"),
            "baseline_commit": baseline_commit or (ab_doc or {}).get("a", {}).get("commit"),
            "machine": {"host": context.get("host_name", platform.node()), "cpu_model": context.get("cpu_model"),
                        "num_cpus": context.get("num_cpus"), "load_avg": context.get("load_avg"),
                        "pinned_cpu": (ab_doc or {}).get("cpu")},
            "regressions": report.regressions,
            "kernels": dict(sorted(kernels.items()))}


def _parser():
    p = _Parser(description=__doc__.split("\n\n")[0],
                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def timing_options(sp, with_test=False):
        sp.add_argument("--alpha", type=_probability, default=0.05,
                        help="significance level (default 0.05)")
        sp.add_argument("--threshold", type=_non_negative, default=0.05,
                        help="relative slowdown that counts, e.g. 0.05 = 5%% (default 0.05)")
        if with_test:
            sp.add_argument("--test", choices=("wilcoxon", "mannwhitney"), default="wilcoxon",
                            help="A/B test: paired Wilcoxon signed-rank (default) or unpaired Mann-Whitney U")

    def tolerance_option(sp):
        sp.add_argument("--tolerance", type=_non_negative, default=0.01,
                        help="relative instruction-count change that fails (default 0.01)")

    r = sub.add_parser("rounds", help="exit 2 unless ROUNDS rounds can show a regression at alpha")
    r.add_argument("rounds", type=int)
    timing_options(r, with_test=True)
    a = sub.add_parser("ab", help="compare the interleaved A/B samples of scripts/nightly_ab.py")
    a.add_argument("ab")
    timing_options(a, with_test=True)
    c = sub.add_parser("counts", help="compare two kernel_counts.py outputs")
    c.add_argument("baseline")
    c.add_argument("current")
    tolerance_option(c)
    b = sub.add_parser("bench", help="compare two Google Benchmark JSON outputs (unpaired)")
    b.add_argument("baseline")
    b.add_argument("current")
    timing_options(b)
    s = sub.add_parser("suite", help="compare two rappids-bench run directories")
    s.add_argument("baseline_dir")
    s.add_argument("current_dir")
    n = sub.add_parser("nightly", help="A/B, counts and suite in one table, appended to a history")
    n.add_argument("--ab", metavar="AB.json")
    n.add_argument("--counts", nargs=2, metavar=("BASELINE.json", "CURRENT.json"))
    n.add_argument("--suite", nargs=2, metavar=("BASELINE_DIR", "CURRENT_DIR"))
    n.add_argument("--history", metavar="HISTORY.jsonl", help="append this run's figures here")
    n.add_argument("--commit", help="candidate commit for the history (default: the A/B file's)")
    n.add_argument("--baseline-commit", help="baseline commit for the history (default: the A/B file's)")
    timing_options(n, with_test=True)
    tolerance_option(n)
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    report = Report()
    try:
        if args.command == "rounds":
            check_rounds(args.rounds, args.alpha, args.test, "ROUNDS")
            return EXIT_OK
        if args.command == "ab":
            compare_ab(load_ab(args.ab), args.alpha, args.threshold, report, args.test)
        elif args.command == "counts":
            compare_counts(load_counts(args.baseline), load_counts(args.current), args.tolerance, report)
        elif args.command == "bench":
            compare_bench(args.baseline, args.current, args.alpha, args.threshold, report)
        elif args.command == "suite":
            compare_suite(args.baseline_dir, args.current_dir, report)
        else:
            if not (args.ab or args.counts or args.suite):
                raise BadInput("nightly: nothing to compare (give --ab, --counts and/or --suite)")
            ab_doc = load_ab(args.ab) if args.ab else None
            ab_results = compare_ab(ab_doc, args.alpha, args.threshold, report, args.test) if ab_doc else None
            counts = None
            if args.counts:
                counts = load_counts(args.counts[1])
                compare_counts(load_counts(args.counts[0]), counts, args.tolerance, report)
            if args.suite:
                compare_suite(args.suite[0], args.suite[1], report)
            if args.history:
                entry = history_entry(ab_results, ab_doc, counts, report, args.commit, args.baseline_commit)
                with open(args.history, "a", encoding="utf-8") as f:
                    f.write(json.dumps(entry, sort_keys=True) + "\n")
    except BadInput as e:
        print(f"nightly_compare: bad input: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    report.print()
    return EXIT_REGRESSION if report.regressions else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
