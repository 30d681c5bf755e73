#!/usr/bin/python3
"""Plots of a suite run directory written by `rappids-bench run` / `report`.

usage: scripts/plot_suite.py RUN_DIR

success_vs_density.png  success and collision-free rate versus tree density,
                        one line per variant, Wilson 95 % interval bars
latency.png             planner latency (thread CPU time per planned frame)
                        distribution per variant, from frames.csv.gz
Uses Debian's python3-numpy and python3-matplotlib (run with /usr/bin/python3).
"""
import csv
import gzip
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def footer(fig, run):
    prov = run.get("provenance", {})
    fig.text(0.01, 0.005, "rappids-bench %s, suite %s, %s" % (
        prov.get("git_commit", "?")[:12], run["suite"].get("name", "?"), prov.get("time_utc", "")),
        fontsize=6, color="gray")


def scene_set_density(run):
    """Scene set name -> density, from the resolved suite in run.json."""
    out = {}
    for s in run["suite"].get("scene_sets", []):
        spec = s.get("spec", {})
        out[s["name"]] = spec.get("density", s.get("density"))
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "run.json")) as f:
        run = json.load(f)
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    density = scene_set_density(run)
    groups = summary["groups"]
    variants = sorted({g["variant"] for g in groups})

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for metric, ax in zip(("success", "collision_free"), axes):
        for i, v in enumerate(variants):
            rows = sorted((density.get(g["scene_set"], np.nan), g[metric]) for g in groups if g["variant"] == v)
            x = np.array([r[0] for r in rows], dtype=float)
            y = np.array([np.nan if r[1]["rate"] is None else r[1]["rate"] for r in rows])
            lo = np.array([np.nan if r[1]["ci95"][0] is None else r[1]["ci95"][0] for r in rows], dtype=float)
            hi = np.array([np.nan if r[1]["ci95"][1] is None else r[1]["ci95"][1] for r in rows], dtype=float)
            jitter = (i - (len(variants) - 1) / 2) * 0.0015
            ax.errorbar(x + jitter, 100 * y, yerr=[100 * (y - lo), 100 * (hi - y)], marker="o", ms=3, capsize=2,
                        lw=1, label=v)
        ax.set_xlabel("tree density [trees/m^2]")
        ax.set_title(metric.replace("_", "-") + " rate (Wilson 95 %)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("%")
    axes[1].legend(fontsize=6, loc="lower left")
    footer(fig, run)
    fig.savefig(os.path.join(d, "success_vs_density.png"), dpi=150, bbox_inches="tight")

    latency = {v: [] for v in variants}
    with gzip.open(os.path.join(d, "frames.csv.gz"), "rt", newline="") as f:
        for row in csv.DictReader(f):
            if row["planned"] == "1" and row["latency_cpu_s"] != "":
                latency.setdefault(row["variant"], []).append(1e3 * float(row["latency_cpu_s"]))
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(variants) + 2), 4))
    data = [latency[v] or [np.nan] for v in variants]
    ax.boxplot(data, labels=variants, whis=(1, 99), showfliers=False)
    ax.set_ylabel("planner CPU time per frame [ms] (box: quartiles, whiskers: p1-p99)")
    ax.tick_params(axis="x", rotation=60, labelsize=7)
    ax.grid(alpha=0.3, axis="y")
    footer(fig, run)
    fig.savefig(os.path.join(d, "latency.png"), dpi=150, bbox_inches="tight")
    print("plot_suite: wrote success_vs_density.png, latency.png to", d)


if __name__ == "__main__":
    main()
