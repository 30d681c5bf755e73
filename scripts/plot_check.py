#!/usr/bin/python3
"""Draws the RAPPIDS paper's Monte-Carlo figures from `rappids-bench check`.

usage: scripts/plot_check.py CHECK_DIR [OUT_DIR]

CHECK_DIR holds check_timing.json, check_budget.json, check_conservativeness.json
(any may be missing). Figures, each with the original code's reference values
(black crosses / dashed lines) beside ours:
  check_timing.png            ns per collision check and pyramids per scene
  check_budget.png            candidates evaluated versus planner time budget
  check_conservativeness.png  share of free trajectories called in collision
                              versus the cap on pyramids (both definitions)
Uses Debian's python3-numpy and python3-matplotlib (run with /usr/bin/python3).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"synthetic": "tab:blue", "forest": "tab:green"}


def load(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def footer(fig, doc):
    prov = doc.get("provenance", {})
    fig.text(0.01, 0.005, "rappids-bench %s, %s" % (prov.get("git_commit", "?")[:12], prov.get("command", "")),
             fontsize=6, color="gray")


def plot_timing(doc, out):
    ref = doc["reference"]
    sources = list(doc["results"].keys())
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, key, per_scene, ref_value, label in (
            (axes[0], "ns_per_check", "ns_per_check", ref["ns_per_check"], "collision check per trajectory [ns]"),
            (axes[1], "pyramids_per_scene", "pyramids", ref["pyramids_per_scene"], "pyramids built per scene")):
        data = [doc["results"][s]["per_scene"][per_scene] for s in sources]
        parts = ax.boxplot(data, labels=sources, showmeans=True, patch_artist=True)
        for patch, s in zip(parts["boxes"], sources):
            patch.set_facecolor(COLORS.get(s, "gray"))
            patch.set_alpha(0.4)
        ax.axhline(ref_value, color="k", ls="--", label="original (synthetic): %g" % ref_value)
        ax.set_ylabel(label)
        ax.set_yscale("log")
        ax.legend(fontsize=8)
    fig.suptitle("Collision checking time (inflation excluded, %.2f ms pyramid budget per scene)"
                 % (1e3 * doc["config"][sources[0]]["timing_pyramid_time_s"]), fontsize=10)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(os.path.join(out, "check_timing.png"), dpi=120)
    plt.close(fig)


def plot_budget(doc, out):
    ref = doc["reference"]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for s, r in doc["results"].items():
        b = 1e3 * np.array(r["budgets_s"])
        ax.plot(b, r["candidates_mean"], "o-", color=COLORS.get(s, "gray"), label="%s mean" % s)
        ax.plot(b, r["candidates_median"], "s:", color=COLORS.get(s, "gray"), alpha=0.7, label="%s median" % s)
    ax.plot(1e3 * np.array(ref["budgets_s"]), ref["candidates_mean"], "kx--", ms=9,
            label="original, synthetic, mean of %d scenes" % ref["scenes"])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("planner time budget [ms]")
    ax.set_ylabel("trajectories evaluated")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Trajectories evaluated versus allocated time", fontsize=10)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(os.path.join(out, "check_budget.png"), dpi=120)
    plt.close(fig)


def plot_conservativeness(doc, out):
    ref = doc["reference"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    definitions = (
        ("share_of_free_called_collision", "truly free called in collision [%]"),
        ("share_of_called_collision_truly_free", "called in collision that are truly free [%]\n(the original's metric)"),
    )
    for ax, (key, label) in zip(axes, definitions):
        for s, r in doc["results"].items():
            caps = r["caps"]
            finite = [c["max_pyramids"] for c in caps if c["max_pyramids"] > 0]
            inf_x = (max(finite) * 2) if finite else 1
            x = [c["max_pyramids"] if c["max_pyramids"] > 0 else inf_x for c in caps]
            ax.plot(x, [100 * c["points"][key] for c in caps], "o-", color=COLORS.get(s, "gray"),
                    label="%s (FOV + points)" % s)
            ax.plot(x, [100 * c["occlusion"][key] for c in caps], "^:", color=COLORS.get(s, "gray"), alpha=0.7,
                    label="%s (FOV + occlusion)" % s)
        if key == "share_of_called_collision_truly_free":
            ax.plot(ref["max_pyramids"], [100 * v for v in ref["share_of_free_called_collision"]], "kx--", ms=9,
                    label="original, synthetic")
        ax.set_xscale("log")
        ax.set_xlabel("max pyramids per scene (rightmost: unlimited)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    false_free = sum(r["false_free_total"] + r["false_free_occlusion_total"] for r in doc["results"].values())
    fig.suptitle("Conservativeness of the pyramid collision checker (trajectories called free but not free: %d)"
                 % false_free, fontsize=10)
    footer(fig, doc)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(os.path.join(out, "check_conservativeness.png"), dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    src = argv[1]
    out = argv[2] if len(argv) > 2 else src
    os.makedirs(out, exist_ok=True)
    drawn = 0
    for name, fn in (("timing", plot_timing), ("budget", plot_budget), ("conservativeness", plot_conservativeness)):
        doc = load(os.path.join(src, "check_%s.json" % name))
        if doc is None:
            continue
        fn(doc, out)
        print("plot_check: wrote %s" % os.path.join(out, "check_%s.png" % name))
        drawn += 1
    if drawn == 0:
        print("plot_check: no check_*.json in %s" % src, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
