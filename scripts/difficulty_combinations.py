#!/usr/bin/python3
"""Combined difficulty metrics, judged against overfitting (issue 15 part 3):
is a combination of the metrics of `rappids-bench difficulty` a better
predictor of a variant's per-scene success than the best single metric?

usage: scripts/difficulty_combinations.py RUN SCENES HELD_OUT_RUN HELD_OUT_SCENES
           [--variant paper] [--pairs 5]

RUN / SCENES: the run whose per-scene success the choices are made on (its
directory and its scenes.jsonl); HELD_OUT_RUN / HELD_OUT_SCENES: a second
run judged afterwards, without the scenes it shares with the first. Writes
Markdown to stdout:
  - every metric's Spearman rho on both (oriented: harder = lower success);
  - the best `--pairs` unfitted pairs (the sum of the two metrics' ranks),
    chosen on RUN and judged on the held-out scenes, and the best pair's
    held-out gain over the best single metric with a paired bootstrap
    interval;
  - a fitted combination (ridge regression of the success rate on every
    metric's rank share in [0, 1], lambda 0.1, 1, 10): its leave-one-out
    rho on RUN (each scene predicted by a model fitted on the others, ranks
    taken among those others) and, fitted on all of RUN, its rho on the
    held-out scenes.
Reads through scripts/difficulty_report.py (same orientation and null
handling: a null metric counts as the hardest value).
"""
import argparse
import itertools
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import difficulty_report as dr  # noqa: E402
import rappids_records  # noqa: E402


def load(run_dir, scenes_path, variant, exclude=()):
    """(keys, {metric: oriented values (higher = easier)}, success rates)."""
    scenes = dr.read_scenes(scenes_path)
    success = dr.scene_success(rappids_records.read_records(run_dir), variant)
    keys = sorted(k for k in success if k in scenes and k not in exclude)
    if not keys:
        raise ValueError("%s: no scene of variant %r has a line in %s" % (run_dir, variant, scenes_path))
    X = {}
    for name, _, harder in dr.METRICS:
        vals = np.array([dr.metric_value(scenes[k], name, harder) for k in keys], dtype=float)
        X[name] = vals if harder == "lower" else -vals
    y = np.array([success[k][1] / success[k][0] for k in keys], dtype=float)
    return keys, X, y


def rho(x, y):
    return dr.spearman(list(x), list(y))[0]


def rank_share(values, reference):
    """Each value's mid-rank share among `reference`, in [0, 1]."""
    ref = np.asarray(reference)
    return np.array([(np.sum(ref < v) + 0.5 * np.sum(ref == v)) / len(ref) for v in values])


def features(X, reference):
    return np.column_stack([rank_share(X[m], reference[m]) for m, _, _ in dr.METRICS])


def ridge(F, y, lam):
    A = np.column_stack([np.ones(len(F)), F])
    penalty = lam * np.eye(A.shape[1])
    penalty[0, 0] = 0.0
    return np.linalg.solve(A.T @ A + penalty, A.T @ y)


def predict(w, F):
    return np.column_stack([np.ones(len(F)), F]) @ w


def leave_one_out(X, y, lam):
    pred = np.empty(len(y))
    for i in range(len(y)):
        keep = np.arange(len(y)) != i
        Xtr = {m: X[m][keep] for m in X}
        w = ridge(features(Xtr, Xtr), y[keep], lam)
        pred[i] = predict(w, features({m: X[m][i:i + 1] for m in X}, Xtr))[0]
    return pred


def report(run, scenes, held_run, held_scenes, variant="paper", pairs=5):
    keys, X, y = load(run, scenes, variant)
    hkeys, HX, hy = load(held_run, held_scenes, variant, exclude=set(keys))
    names = [m for m, _, _ in dr.METRICS]
    out = ["# Difficulty combinations for `%s`" % variant, "",
           "Chosen on %d scenes of %s; held out: %d scenes of %s (without the scenes the two share)." % (
               len(keys), run, len(hkeys), held_run), "",
           "| metric | rho, chosen on | rho, held out |", "| :--- | ---: | ---: |"]
    single = {m: (rho(X[m], y), rho(HX[m], hy)) for m in names}
    for m in names:
        out.append("| %s | %.3f | %.3f |" % (m, single[m][0], single[m][1]))
    ranked = sorted(((rho(dr_rank(X[a]) + dr_rank(X[b]), y), a, b) for a, b in itertools.combinations(names, 2)),
                    reverse=True)
    out += ["", "Unfitted pairs (sum of the two ranks), the best %d on the first set:" % pairs, "",
            "| pair | rho, chosen on | rho, held out |", "| :--- | ---: | ---: |"]
    for r, a, b in ranked[:pairs]:
        out.append("| %s + %s | %.3f | %.3f |" % (a, b, r, rho(dr_rank(HX[a]) + dr_rank(HX[b]), hy)))
    # The best pair's gain over the best single metric (both chosen on the
    # first set) on the held-out scenes, with a paired bootstrap interval.
    best_single = max(names, key=lambda m: single[m][0])
    _, a, b = ranked[0]
    pair = dr_rank(HX[a]) + dr_rank(HX[b])
    gain = rho(pair, hy) - single[best_single][1]
    rng = np.random.default_rng(1)
    diffs = []
    for _ in range(2000):
        i = rng.integers(0, len(hy), len(hy))
        diffs.append(rho(dr_rank(HX[a][i]) + dr_rank(HX[b][i]), hy[i]) - rho(HX[best_single][i], hy[i]))
    lo, hi = np.nanpercentile(diffs, [2.5, 97.5])
    out += ["", "Held out, %s + %s minus %s: %+.3f (95 %% paired bootstrap over the held-out scenes, 2000 "
            "resamples: [%+.3f, %+.3f])." % (a, b, best_single, gain, lo, hi)]
    out += ["", "Ridge on every metric's rank share:", "",
            "| lambda | leave-one-out rho | fitted on all, rho held out |", "| ---: | ---: | ---: |"]
    for lam in (0.1, 1.0, 10.0):
        w = ridge(features(X, X), y, lam)
        out.append("| %g | %.3f | %.3f |" % (lam, rho(leave_one_out(X, y, lam), y), rho(predict(w, features(HX, X)), hy)))
    return "\n".join(out) + "\n"


def dr_rank(v):
    """Average ranks (1-based), ties sharing their mean."""
    from scipy.stats import rankdata
    return rankdata(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("scenes")
    ap.add_argument("held_out_run")
    ap.add_argument("held_out_scenes")
    ap.add_argument("--variant", default="paper")
    ap.add_argument("--pairs", type=int, default=5)
    a = ap.parse_args()
    try:
        sys.stdout.write(report(a.run, a.scenes, a.held_out_run, a.held_out_scenes, a.variant, a.pairs))
    except (OSError, ValueError, rappids_records.RecordError) as e:
        sys.exit("difficulty_combinations: %s" % e)


if __name__ == "__main__":
    main()
