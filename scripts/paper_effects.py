#!/usr/bin/python3
"""The effect of each of the paper's changes, from a paper-suite run.

usage: scripts/paper_effects.py RUN_DIR [OUT.md]

For every change X (fov-margin, goal-progress, thrust-command, goal-yaw,
velocity-check, thrust-adaptation) and every scene set, on the episodes both
variants flew with the same (scene set, seed, episode):
  added:   rappids+X - rappids   (the change alone on the original)
  removed: paper - paper-X       (what the change contributes to the paper's planner)
and for every other variant V derived from paper (such as paper+depth-room):
  V - paper.
Each cell: the difference in success rate in points, with the discordant
pairs b/c (A succeeded and B not / B and not A) and McNemar's exact two-sided
p; and the same for collision-free. A third table pools the scene sets and
gives the mean paired difference of continuous per-episode metrics (tracking
error, time to goal where both reached, minimum clearance, max per-axis
speed, planner CPU latency p50) with a normal 95 % interval (mean +-
1.96 sd / sqrt(n)). When the records carry end causes (schema v2), a last
table says which causes each change moves: per scene set and over all of
them, the paired episodes' cause counts of A minus those of B, as
"+5 outside-fov, -3 stuck" (largest change first; the wording of the C++
tables' "causes moved (A - B)" column). Reads episodes.jsonl or .jsonl.gz and
run.json; scipy for the binomial test. Writes Markdown to OUT.md (default stdout).
"""
import math
import os
import sys

from scipy.stats import binomtest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402

CHANGES = ["fov-margin", "goal-progress", "thrust-command", "goal-yaw", "velocity-check", "thrust-adaptation"]


def records(d):
    try:
        return rappids_records.read_records(d)
    except rappids_records.RecordError as e:
        sys.exit("paper_effects: " + str(e))


def mcnemar_p(b, c):
    """Exact two-sided McNemar p: the binomial test of b successes in b + c
    trials at 1/2 (scipy.stats.binomtest; for p = 1/2 its two-sided p is the
    doubled smaller tail, capped at 1); 1 when there are no discordant pairs."""
    n = b + c
    if n == 0:
        return 1.0
    return float(binomtest(b, n, 0.5, alternative="two-sided").pvalue)


def outcome(r, metric):
    if metric == "success":
        return r["end"] == "reached"
    return r["end"] not in ("collision", "error")


def paired(by_key, a, b, scene_set, metric):
    pairs = [(ra, by_key[(b, s, seed, ep)]) for (va, s, seed, ep), ra in by_key.items()
             if va == a and s == scene_set and (b, s, seed, ep) in by_key]
    if not pairs:
        return None
    bb = sum(1 for x, y in pairs if outcome(x, metric) and not outcome(y, metric))
    cc = sum(1 for x, y in pairs if outcome(y, metric) and not outcome(x, metric))
    return len(pairs), 100.0 * (bb - cc) / len(pairs), bb, cc, mcnemar_p(bb, cc)


def cell(res):
    if res is None:
        return "n/a"
    n, diff, b, c, p = res
    mark = " **" if p < 0.05 else ""
    return "%+.1f (%d/%d, p = %.2g)%s" % (diff, b, c, p, mark)


CONTINUOUS = [
    ("tracking error mean cm", lambda r: 100.0 * r["tracking_error_mean_m"], False),
    ("time to goal s (both reached)", lambda r: r["time_to_goal_s"], True),
    ("min clearance m", lambda r: r["min_clearance_m"], False),
    ("max axis speed m/s", lambda r: max(r["max_abs_v_W"]), False),
    ("CPU latency p50 ms", lambda r: 1e3 * r["latency_cpu_s"]["p50"], False),
]


def number(x):
    return x is not None and not (isinstance(x, float) and math.isnan(x))


def paired_mean(by_key, a, b, value, reached_only):
    diffs = []
    for (va, s, seed, ep), ra in by_key.items():
        rb = by_key.get((b, s, seed, ep))
        if va != a or rb is None:
            continue
        if reached_only and not (ra["end"] == "reached" and rb["end"] == "reached"):
            continue
        try:
            x, y = value(ra), value(rb)
        except (TypeError, KeyError, ValueError):
            continue
        if number(x) and number(y):
            diffs.append(x - y)
    if len(diffs) < 2:
        return "n/a"
    m = sum(diffs) / len(diffs)
    sd = math.sqrt(sum((d - m) ** 2 for d in diffs) / (len(diffs) - 1))
    h = 1.96 * sd / math.sqrt(len(diffs))
    return "%+.3g [%+.3g, %+.3g] (n = %d)" % (m, m - h, m + h, len(diffs))


def paired_causes(by_key, a, b, scene_set=None):
    """The cause counts of A and of B over the episodes both flew (in
    `scene_set`, or all sets if None): ({cause: n}, {cause: n}, pairs)."""
    ca, cb, n = {}, {}, 0
    for (va, s, seed, ep), ra in by_key.items():
        if va != a or (scene_set is not None and s != scene_set):
            continue
        rb = by_key.get((b, s, seed, ep))
        if rb is None:
            continue
        n += 1
        x, y = rappids_records.cause_of(ra), rappids_records.cause_of(rb)
        ca[x] = ca.get(x, 0) + 1
        cb[y] = cb.get(y, 0) + 1
    return ca, cb, n


def causes_cell(by_key, a, b, scene_set=None):
    ca, cb, n = paired_causes(by_key, a, b, scene_set)
    return "n/a" if n == 0 else rappids_records.causes_moved(ca, cb)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    d = sys.argv[1]
    rows = records(d)
    try:
        run = rappids_records.read_run(d)
    except rappids_records.RecordError as e:
        sys.exit("paper_effects: " + str(e))
    sets = [s["name"] for s in run["suite"]["scene_sets"]]
    density = {s["name"]: s.get("spec", {}).get("density") for s in run["suite"]["scene_sets"]}
    by_key = {(r["variant"], r["scene_set"], r["scene_seed"], r["episode"]): r for r in rows}
    variants = sorted({r["variant"] for r in rows})
    comparisons = []
    for x in CHANGES:
        if "rappids+" + x in variants and "rappids" in variants:
            comparisons.append(("%s added to rappids" % x, "rappids+" + x, "rappids"))
        if "paper-" + x in variants and "paper" in variants:
            comparisons.append(("%s removed from paper" % x, "paper", "paper-" + x))
    for v in variants:
        if v.startswith("paper+") and "paper" in variants:
            comparisons.append(("%s against paper" % v, v, "paper"))
    out = []
    prov = run.get("provenance", {})
    out.append("<!-- scripts/paper_effects.py %s; run commit %s -->\n" % (os.path.relpath(d), prov.get("git_commit", "?")))
    for metric in ("success", "collision_free"):
        out.append("### Effect on the %s rate (A - B, points)\n" % metric.replace("_", "-"))
        out.append("Cells: difference in points (discordant pairs A-only/B-only, McNemar exact p); "
                   "** p < 0.05.\n")
        out.append("| change | A | B | " + " | ".join("%s (%s/m²)" % (s, density[s]) for s in sets) + " |")
        out.append("| :--- | :--- | :--- | " + " | ".join("---:" for _ in sets) + " |")
        for title, a, b in comparisons:
            out.append("| %s | %s | %s | " % (title, a, b) +
                       " | ".join(cell(paired(by_key, a, b, s, metric)) for s in sets) + " |")
        out.append("")
    out.append("### Paired differences of continuous metrics, all scene sets (A - B, mean [95 % CI])\n")
    out.append("| change | A | B | " + " | ".join(name for name, _, _ in CONTINUOUS) + " |")
    out.append("| :--- | :--- | :--- | " + " | ".join("---:" for _ in CONTINUOUS) + " |")
    for title, a, b in comparisons:
        out.append("| %s | %s | %s | " % (title, a, b) +
                   " | ".join(paired_mean(by_key, a, b, f, both) for _, f, both in CONTINUOUS) + " |")
    out.append("")
    if any(rappids_records.cause_of(r) != "unknown" for r in rows):
        out.append("### End causes moved (A - B, paired episodes)\n")
        out.append("Cells: the paired episodes' end-cause counts of A minus those of B, largest change first "
                   "(causes: docs/DESIGN.md, \"End causes\").\n")
        out.append("| change | A | B | " + " | ".join("%s (%s/m²)" % (s, density[s]) for s in sets) +
                   " | all scene sets |")
        out.append("| :--- | :--- | :--- | " + " | ".join("---:" for _ in sets) + " | ---: |")
        for title, a, b in comparisons:
            out.append("| %s | %s | %s | " % (title, a, b) +
                       " | ".join(causes_cell(by_key, a, b, s) for s in sets) +
                       " | %s |" % causes_cell(by_key, a, b))
        out.append("")
    text = "\n".join(out) + "\n"
    if len(sys.argv) == 3:
        with open(sys.argv[2], "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
