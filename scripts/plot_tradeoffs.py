#!/usr/bin/python3
"""Trade-off curves and tables of the sweep suites (bench/suites/tradeoffs_*.yaml).

usage: scripts/plot_tradeoffs.py SPEED_RUN_DIR BUDGET_RUN_DIR OUT_DIR

Reads each run directory's run.json (the resolved suite: every grid point's
variant and scene set with its settings) and summary.json (success and
collision-free rates with Wilson 95 % intervals per variant x scene set),
and writes into OUT_DIR:

  speed.png, budget.png    success and collision-free rate against maximum
                           speed (v_max of each variant, m/s) or the planner's
                           modelled budget per frame (ms, log scale), one
                           panel per tree density, one curve per planner,
                           Wilson 95 % interval bars
  speed_heatmap.png, budget_heatmap.png
                           success rate per planner over the (setting,
                           density) grid
  tradeoffs.md             the same numbers as tables (rate [interval] n),
                           with each run's commit, suite and episode count

The grid is read from the resolved configurations, not from the names:
a variant's v_max_mps, a scene set's spec density and its planner budget
max_model_time_s; a swept variant's planner is its name before ".v_max-".
Either run directory may be "-" to skip it.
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


def load(run_dir):
    return rappids_records.read_run(run_dir), rappids_records.read_summary(run_dir)


def planner_of(variant_name):
    return variant_name.split(".v_max-")[0]


def cells(run, summary, axis):
    """[(planner, density, x, group)] for every variant x scene set of the run.

    axis "v_max": x = the variant's v_max [m/s]; axis "budget": x = the
    scene set's planner budget max_model_time_s [ms]."""
    variants = {v["name"]: v for v in run["suite"]["variants"]}
    sets = {s["name"]: s for s in run["suite"]["scene_sets"]}
    out = []
    for g in summary["groups"]:
        v, s = variants[g["variant"]], sets[g["scene_set"]]
        density = s["spec"]["density"]
        if axis == "v_max":
            x = v["v_max_mps"]
        else:
            x = 1e3 * s["base_config"]["planner"]["budget"]["max_model_time_s"]
        out.append((planner_of(g["variant"]), density, x, g))
    return out


def rate(g, metric):
    r = g[metric]
    lo, hi = r["ci95"]
    return r["rate"], lo, hi, r["n"]


def plot_curves(data, axis, xlabel, path, provenance):
    planners = sorted({c[0] for c in data}, key=lambda p: (p != "paper", p))
    densities = sorted({c[1] for c in data})
    fig, axes = plt.subplots(2, len(densities), figsize=(4.2 * len(densities), 7), sharey=True, squeeze=False)
    for col, rho in enumerate(densities):
        for row, metric in enumerate(("success", "collision_free")):
            ax = axes[row][col]
            for i, p in enumerate(planners):
                pts = sorted((c[2], rate(c[3], metric)) for c in data if c[0] == p and c[1] == rho)
                x = np.array([q[0] for q in pts], dtype=float)
                y = np.array([q[1][0] for q in pts], dtype=float)
                lo = np.array([q[1][1] for q in pts], dtype=float)
                hi = np.array([q[1][2] for q in pts], dtype=float)
                shift = 1.0 + 0.03 * (i - (len(planners) - 1) / 2) if axis == "budget" else None
                xs = x * shift if shift else x + 0.06 * (i - (len(planners) - 1) / 2)
                ax.errorbar(xs, 100 * y, yerr=[100 * (y - lo), 100 * (hi - y)], marker="o", ms=3, capsize=2,
                            lw=2 if p == "paper" else 1, label=p)
            if axis == "budget":
                ax.set_xscale("log")
                xs_all = sorted({c[2] for c in data})
                ax.set_xticks(xs_all, ["%g" % v for v in xs_all])
                ax.minorticks_off()
            ax.set_title("%s rate, %.2g trees/m$^2$" % (metric.replace("_", "-"), rho), fontsize=9)
            ax.grid(alpha=0.3)
            ax.set_ylim(-2, 102)
            if row == 1:
                ax.set_xlabel(xlabel)
            if col == 0:
                ax.set_ylabel("% of episodes (Wilson 95 %)")
    axes[0][-1].legend(fontsize=7, loc="best")
    fig.text(0.01, 0.005, provenance, fontsize=6, color="gray")
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)


def plot_heatmap(data, xlabel, path, provenance):
    planners = sorted({c[0] for c in data}, key=lambda p: (p != "paper", p))
    densities = sorted({c[1] for c in data})
    xs = sorted({c[2] for c in data})
    fig, axes = plt.subplots(1, len(planners), figsize=(3.6 * len(planners), 3.2), squeeze=False)
    for ax, p in zip(axes[0], planners):
        m = np.full((len(densities), len(xs)), np.nan)
        for c in data:
            if c[0] == p:
                m[densities.index(c[1]), xs.index(c[2])] = 100 * rate(c[3], "success")[0]
        im = ax.imshow(m, origin="lower", vmin=0, vmax=100, cmap="viridis", aspect="auto")
        for r in range(len(densities)):
            for k in range(len(xs)):
                if not np.isnan(m[r, k]):
                    ax.text(k, r, "%.0f" % m[r, k], ha="center", va="center", fontsize=7,
                            color="w" if m[r, k] < 60 else "k")
        ax.set_xticks(range(len(xs)), ["%g" % x for x in xs], fontsize=7)
        ax.set_yticks(range(len(densities)), ["%g" % d for d in densities], fontsize=7)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_title(p + ": success %", fontsize=9)
    axes[0][0].set_ylabel("trees/m$^2$", fontsize=8)
    fig.colorbar(im, ax=axes[0].tolist(), shrink=0.8)
    fig.text(0.01, -0.02, provenance, fontsize=6, color="gray")
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)


def table(data, xname, unit):
    planners = sorted({c[0] for c in data}, key=lambda p: (p != "paper", p))
    densities = sorted({c[1] for c in data})
    xs = sorted({c[2] for c in data})
    lines = []
    for metric in ("success", "collision_free"):
        lines.append("")
        lines.append("%s rate, %% [Wilson 95 %%] (episodes), by %s [%s]:" % (metric.replace("_", "-"), xname, unit))
        lines.append("")
        lines.append("| planner | trees/m^2 | " + " | ".join("%g" % x for x in xs) + " |")
        lines.append("|---|---|" + "---|" * len(xs))
        for p in planners:
            for rho in densities:
                row = []
                for x in xs:
                    found = [c for c in data if c[0] == p and c[1] == rho and c[2] == x]
                    if not found:
                        row.append("")
                        continue
                    r, lo, hi, n = rate(found[0][3], metric)
                    row.append("%.0f [%.0f, %.0f] (%d)" % (100 * r, 100 * lo, 100 * hi, n))
                lines.append("| %s | %g | %s |" % (p, rho, " | ".join(row)))
    return lines


def provenance_line(run, summary):
    prov = run.get("provenance", {})
    n = sum(g["n"] for g in summary["groups"])
    return "rappids-bench %s, suite %s (%s), %d episodes, %s" % (
        prov.get("git_commit", "?")[:12], run["suite"].get("suite", run["suite"].get("name", "?")), run["suite"].get("source", "?"), n,
        prov.get("time_utc", ""))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    speed_dir, budget_dir, out = sys.argv[1:]
    os.makedirs(out, exist_ok=True)
    md = ["# Trade-off tables", "", "Written by scripts/plot_tradeoffs.py from the runs named below."]
    for run_dir, axis, name, xlabel, xname, unit in (
            (speed_dir, "v_max", "speed", "maximum speed v_max [m/s]", "v_max", "m/s"),
            (budget_dir, "budget", "budget", "budget per frame on xavier [ms]", "budget", "ms")):
        if run_dir == "-":
            continue
        run, summary = load(run_dir)
        data = cells(run, summary, axis)
        if not data:
            sys.exit("plot_tradeoffs: %s has no groups in summary.json" % run_dir)
        prov = provenance_line(run, summary)
        plot_curves(data, axis, xlabel, os.path.join(out, name + ".png"), prov)
        plot_heatmap(data, xlabel.split(" [")[0], os.path.join(out, name + "_heatmap.png"),
                     prov)
        md += ["", "## " + name, "", prov] + table(data, xname, unit)
    with open(os.path.join(out, "tradeoffs.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("plot_tradeoffs: wrote %s" % out)


if __name__ == "__main__":
    main()
