#!/usr/bin/python3
"""Plots of a suite run directory written by `rappids-bench run` / `report`.

usage: scripts/plot_suite.py RUN_DIR [OUT_DIR]

success_vs_density.png  success and collision-free rate versus tree density,
                        one line per variant, Wilson 95 % interval bars; when
                        the suite has the one-change ablations, one row of
                        panels per family (rappids + one change, paper - one
                        change, everything else against paper)
latency.png             planner latency (thread CPU time per planned frame)
                        per variant: from frames.csv.gz when the run kept its
                        frames, else the per-episode p50 and p99 from the
                        episode records (episodes.jsonl or episodes.jsonl.gz)
causes.png              end causes per variant, one panel per scene set (by
                        density): stacked bars of the share of episodes per
                        cause (summary.json's causes; from the records for
                        older summaries; "unknown" = v1 records)
Figures go to OUT_DIR (default RUN_DIR).
Uses Debian's python3-numpy and python3-matplotlib (run with /usr/bin/python3).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402


def footer(fig, run):
    prov = run.get("provenance", {})
    fig.text(0.01, 0.005, "rappids-bench %s, suite %s, %s" % (
        prov.get("git_commit", "?")[:12], run["suite"].get("suite", run["suite"].get("name", "?")),
        prov.get("time_utc", "")),
        fontsize=6, color="gray")


def scene_set_density(run):
    """Scene set name -> density, from the resolved suite in run.json."""
    out = {}
    for s in run["suite"].get("scene_sets", []):
        spec = s.get("spec", {})
        out[s["name"]] = spec.get("density", s.get("density"))
    return out


def variant_families(variants):
    """[(title, [variants])]: the ablation families if present, else all."""
    added = [v for v in variants if v.startswith("rappids+")]
    removed = [v for v in variants if v.startswith("paper-")]
    if not added and not removed:
        return [("", variants)]
    ends = [v for v in ("rappids", "paper") if v in variants]
    families = []
    if added:
        families.append(("rappids + one of the paper's changes", ends + added))
    if removed:
        families.append(("paper - one of its changes", ends + removed))
    rest = [v for v in variants if v not in added and v not in removed and v not in ends]
    if rest:
        families.append(("other variants against paper", ends + rest))
    return families


def episode_records(d):
    return rappids_records.read_records(d, required=False)


def plot_rates(d, out, run, summary):
    density = scene_set_density(run)
    groups = summary["groups"]
    variants = sorted({g["variant"] for g in groups})
    families = variant_families(variants)
    fig, axes = plt.subplots(len(families), 2, figsize=(11, 4 * len(families)), sharey=True, squeeze=False)
    for row, (title, members) in enumerate(families):
        for metric, ax in zip(("success", "collision_free"), axes[row]):
            for i, v in enumerate(members):
                rows = sorted((density.get(g["scene_set"], np.nan), g[metric]) for g in groups if g["variant"] == v)
                x = np.array([r[0] for r in rows], dtype=float)
                y = np.array([np.nan if r[1]["rate"] is None else r[1]["rate"] for r in rows], dtype=float)
                lo = np.array([np.nan if r[1]["ci95"][0] is None else r[1]["ci95"][0] for r in rows], dtype=float)
                hi = np.array([np.nan if r[1]["ci95"][1] is None else r[1]["ci95"][1] for r in rows], dtype=float)
                jitter = (i - (len(members) - 1) / 2) * 0.0015
                style = {"rappids": dict(color="k", ls="--"), "paper": dict(color="k", ls="-", lw=2)}.get(v, {})
                ax.errorbar(x + jitter, 100 * y, yerr=[100 * (y - lo), 100 * (hi - y)], marker="o", ms=3,
                            capsize=2, lw=style.pop("lw", 1), label=v, **style)
            ax.set_xlabel("tree density [trees/m^2]")
            ax.set_title((title + ": " if title else "") + metric.replace("_", "-") + " rate (Wilson 95 %)",
                         fontsize=9)
            ax.grid(alpha=0.3)
        axes[row][0].set_ylabel("%")
        axes[row][1].legend(fontsize=6, loc="lower left")
    fig.subplots_adjust(hspace=0.35)
    footer(fig, run)
    fig.savefig(os.path.join(out, "success_vs_density.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)


def plot_latency(d, out, run, summary):
    variants = sorted({g["variant"] for g in summary["groups"]})
    per_frame = {v: [] for v in variants}
    frames = rappids_records.frame_columns(d, ("variant", "planned", "latency_cpu_s"))
    for variant, planned, latency in zip(frames.get("variant", ()), frames.get("planned", ()),
                                         frames.get("latency_cpu_s", ())):
        if planned == "1" and latency != "":
            per_frame.setdefault(variant, []).append(1e3 * float(latency))
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(variants) + 2), 4))
    if any(per_frame.values()):
        ax.boxplot([per_frame[v] or [np.nan] for v in variants], labels=variants, whis=(1, 99), showfliers=False)
        ax.set_ylabel("planner CPU time per frame [ms]\n(box: quartiles, whiskers: p1-p99)")
    else:
        p50 = {v: [] for v in variants}
        p99 = {v: [] for v in variants}
        for r in episode_records(d):
            lat = r.get("latency_cpu_s", {})
            if r.get("frames_planned", 0) > 0 and lat.get("p50") is not None:
                p50.setdefault(r["variant"], []).append(1e3 * lat["p50"])
                p99.setdefault(r["variant"], []).append(1e3 * lat["p99"])
        pos = np.arange(len(variants))
        b1 = ax.boxplot([p50[v] or [np.nan] for v in variants], positions=pos - 0.18, widths=0.3,
                        whis=(1, 99), showfliers=False, patch_artist=True)
        b2 = ax.boxplot([p99[v] or [np.nan] for v in variants], positions=pos + 0.18, widths=0.3,
                        whis=(1, 99), showfliers=False, patch_artist=True)
        for b, c in ((b1, "#9ecae1"), (b2, "#fdae6b")):
            for patch in b["boxes"]:
                patch.set_facecolor(c)
        ax.set_xticks(pos, variants)
        ax.legend([b1["boxes"][0], b2["boxes"][0]], ["episode's median frame", "episode's p99 frame"], fontsize=7)
        ax.set_ylabel("planner CPU time per frame [ms]\n(distribution over episodes; whiskers p1-p99)")
    ax.tick_params(axis="x", rotation=60, labelsize=7)
    ax.grid(alpha=0.3, axis="y")
    footer(fig, run)
    fig.savefig(os.path.join(out, "latency.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)


# Colours of the causes: collisions reds/oranges, timeouts blues, diverged
# purples, the rest greys; reached is not drawn (the bars' gap to 100 %).
CAUSE_COLOURS = {
    "near-unchecked": "#67000d", "outside-fov": "#cb181d", "occluded": "#fb6a4a", "never-observed": "#fcbba1",
    "tracking": "#f16913", "checker-miss": "#000000", "ground": "#8c510a", "holding": "#dfc27d",
    "unexplained": "#ff00ff", "stuck": "#08519c", "loitering": "#4292c6", "slow": "#9ecae1",
    "flipped": "#3f007d", "out-of-bounds-x": "#6a51a3", "out-of-bounds-y": "#807dba", "below-ground": "#9e9ac8",
    "above-ceiling": "#cbc9e2", "non-finite": "#54278f", "error": "#525252", "unknown": "#bdbdbd",
}


def cause_counts(d, summary):
    """{(variant, scene set): {cause: count}} and {(variant, scene set): n}."""
    counts, n = {}, {}
    groups = summary.get("groups", [])
    if groups and all("causes" in g for g in groups):
        for g in groups:
            counts[(g["variant"], g["scene_set"])] = dict(g["causes"])
            n[(g["variant"], g["scene_set"])] = g["n"]
        return counts, n
    for r in episode_records(d):
        k = (r["variant"], r["scene_set"])
        c = counts.setdefault(k, {})
        cause = rappids_records.cause_of(r)
        c[cause] = c.get(cause, 0) + 1
        n[k] = n.get(k, 0) + 1
    return counts, n


def plot_causes(d, out, run, summary):
    counts, n = cause_counts(d, summary)
    if not counts:
        return False
    density = scene_set_density(run)
    sets = sorted({s for _, s in counts}, key=lambda s: (density.get(s) is None, density.get(s) or 0, s))
    variants = sorted({v for v, _ in counts})
    order = [c for c in rappids_records.CAUSE_ORDER if c != "reached"]
    order += sorted({c for cs in counts.values() for c in cs} - set(order) - {"reached"})
    present = [c for c in order if any(cs.get(c, 0) for cs in counts.values())]
    fig, axes = plt.subplots(1, len(sets), figsize=(max(6, (0.35 * len(variants) + 1) * len(sets)), 4.5),
                             sharey=True, squeeze=False)
    x = np.arange(len(variants))
    for ax, s in zip(axes[0], sets):
        bottom = np.zeros(len(variants))
        for c in present:
            share = np.array([100.0 * counts.get((v, s), {}).get(c, 0) / max(1, n.get((v, s), 0)) for v in variants])
            ax.bar(x, share, bottom=bottom, color=CAUSE_COLOURS.get(c, "#969696"), label=c, width=0.8)
            bottom += share
        ax.set_xticks(x, variants)
        ax.tick_params(axis="x", rotation=70, labelsize=6)
        ax.set_ylim(0, 100)
        ax.set_title("%s (%s trees/m²)" % (s, density.get(s, "?")), fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].set_ylabel("% of episodes (the rest reached the goal)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="upper center", ncol=min(len(present), 8), bbox_to_anchor=(0.5, 1.06))
    footer(fig, run)
    fig.savefig(os.path.join(out, "causes.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    d = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else d
    os.makedirs(out, exist_ok=True)
    try:
        run = rappids_records.read_run(d)
        summary = rappids_records.read_summary(d)
    except rappids_records.RecordError as e:
        sys.exit(f"plot_suite: {e}")
    plot_rates(d, out, run, summary)
    plot_latency(d, out, run, summary)
    wrote = "success_vs_density.png, latency.png"
    if plot_causes(d, out, run, summary):
        wrote += ", causes.png"
    print("plot_suite: wrote", wrote, "to", out)


if __name__ == "__main__":
    main()
