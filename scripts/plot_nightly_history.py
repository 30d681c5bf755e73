#!/usr/bin/python3
"""Plots the nightly history: each kernel over the nightly runs (commits).

usage: plot_nightly_history.py HISTORY.jsonl OUT.png [--last N]

One panel per kernel, one point per nightly run (x: the candidate commit,
oldest left): the A/B ratio candidate/baseline of that run (left axis, dots;
the baseline commit may change between runs, see the run's baseline_commit)
and the candidate's instruction count per unit relative to the first run in
the plot that has one (right axis, line), which is machine-independent and
comparable across runs. Regressions are drawn red.
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402


def load(path):
    try:
        rows = [r for _, r in rappids_records.read_json_lines(path)]
    except rappids_records.RecordError as e:
        sys.exit(f"plot_nightly_history: {e}")
    if not rows:
        sys.exit(f"plot_nightly_history: {path}: no runs")
    return rows


def main(argv):
    if len(argv) not in (3, 5) or (len(argv) == 5 and argv[3] != "--last"):
        sys.exit(__doc__)
    rows = load(argv[1])
    if len(argv) == 5:
        rows = rows[-int(argv[4]):]
    kernels = sorted({k for r in rows for k in r.get("kernels", {})})
    cols = 3
    nrows = max(1, math.ceil(len(kernels) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 2.6 * nrows), squeeze=False, sharex=True)
    x = list(range(len(rows)))
    labels = [str(r.get("commit") or "?")[:8] for r in rows]
    for ax, name in zip(axes.flat, kernels):
        ratio = [r["kernels"].get(name, {}).get("ratio") for r in rows]
        bad = [str(r["kernels"].get(name, {}).get("verdict", "")).startswith("REGRESSION") for r in rows]
        ax.axhline(1.0, color="0.7", lw=0.8)
        ax.scatter([i for i, v in zip(x, ratio) if v is not None], [v for v in ratio if v is not None],
                   c=["tab:red" if b else "tab:blue" for v, b in zip(ratio, bad) if v is not None], s=14,
                   label="A/B ratio", zorder=3)
        ax.set_ylabel("time B/A", color="tab:blue", fontsize=8)
        ir = [r["kernels"].get(name, {}).get("Ir") for r in rows]
        first = next((v for v in ir if v), None)
        if first:
            ax2 = ax.twinx()
            ax2.plot([i for i, v in zip(x, ir) if v], [v / first for v in ir if v], color="tab:green", lw=1.2,
                     marker=".", label="Ir / first")
            ax2.set_ylabel("Ir / first", color="tab:green", fontsize=8)
            ax2.tick_params(labelsize=7)
        ax.set_title(name, fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(kernels):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xticks(x)
        ax.set_xticklabels(labels, rotation=60, fontsize=6)
    first, last = rows[0], rows[-1]
    fig.suptitle(f"nightly history: {len(rows)} run(s), {first.get('date', '?')} .. {last.get('date', '?')}; "
                 f"dots: A/B time ratio (red: regression), line: instruction count relative to the first run",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)


if __name__ == "__main__":
    main(sys.argv)
