#!/usr/bin/python3
"""Scene difficulty against success: joins a run's episode records with the
per-scene difficulty metrics `rappids-bench difficulty` writes (scenes.jsonl)
and writes, into --out:

  correlation.md / correlation.json  per metric, the Spearman rank correlation
      (scipy.stats.spearmanr) of the metric with the variant's per-scene success
      rate over all scenes, its p-value, the sign expected if the metric orders
      difficulty (a metric that is larger in harder scenes should correlate
      negatively with success), and the same within each scene set and over
      the scene sets' means;
  success_by_metric.md  per metric, success of every variant in the metric's
      quartiles over the scenes (the table of success against each metric);
  scenes.csv            one row per scene: set, seed, episodes, successes,
      success rate of the variant, every metric;
  difficulty_vs_success.png  per metric, the scenes' success rate against it,
      with the quartiles' means (only with --plot).

Usage:
  scripts/difficulty_report.py RUN_DIR [--scenes FILE] [--variant paper] --out DIR [--plot]

RUN_DIR holds episodes.jsonl or episodes.jsonl.gz (scripts/rappids_records.py);
--scenes defaults to RUN_DIR/scenes.jsonl. A scene is (scene_set, scene_seed);
its success rate is the share of the variant's episodes of that scene that
reached the goal (episodes_per_scene of them). Missing metrics (tortuosity is
null when no collision-free path exists) count as the hardest value.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402

SCHEMA = "rappids-bench.scene-difficulty.v1"
# (name, unit, which way the scene gets harder): the order of
# difficulty_metrics() in metrics/difficulty/scene_difficulty.cpp.
METRICS = (
    ("straight_min_clearance", "m", "lower"),
    ("straight_mean_clearance", "m", "lower"),
    ("visibility", "m", "lower"),
    ("dispersion", "1", "higher"),
    ("characteristic_dimension", "m", "lower"),
    ("tortuosity", "1", "higher"),
    ("traversability", "m", "lower"),
    ("relative_gap", "1", "lower"),
    ("mean_relative_gap", "1", "lower"),
    ("blocked_area_fraction", "1", "higher"),
    ("view_free_share", "1", "lower"),
    ("view_blocked_fraction", "1", "higher"),
    ("view_best_depth", "m", "lower"),
    ("greedy_progress", "1", "lower"),
    ("greedy_reach_share", "1", "lower"),
    ("greedy_min_share", "1", "lower"),
)


def read_scenes(path):
    """{(scene_set, scene_seed): {metric: value}}; errors name file and line."""
    out = {}
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                raise ValueError(f"{path}:{lineno}: {e}") from e
            if row.get("schema") != SCHEMA:
                raise ValueError(f"{path}:{lineno}: schema {row.get('schema')!r}, expected {SCHEMA}")
            m = dict(row["metrics"])
            m["density"] = row.get("density")
            out[(row["scene_set"], int(row["scene_seed"]))] = m
    return out


def metric_value(metrics, name, harder):
    """The metric as a float; null (no path) as the hardest value."""
    v = metrics.get(name)
    if v is None:
        return math.inf if harder == "higher" else -math.inf
    return float(v)


def scene_success(records, variant):
    """{(scene_set, scene_seed): (episodes, successes)} of `variant`."""
    out = {}
    for r in records:
        if r.get("variant") != variant:
            continue
        k = (r["scene_set"], int(r["scene_seed"]))
        n, s = out.get(k, (0, 0))
        out[k] = (n + 1, s + (1 if r.get("end") == "reached" else 0))
    return out


def spearman(x, y):
    """(rho, p) by scipy.stats.spearmanr; (nan, nan) if either is constant or n < 3."""
    from scipy.stats import spearmanr
    if len(x) < 3 or len(set(x)) < 2 or len(set(y)) < 2:
        return math.nan, math.nan
    # spearmanr ranks +-inf as the extremes they are; replace them by finite
    # stand-ins beyond the data so that numpy's arithmetic stays finite.
    finite = [v for v in x if math.isfinite(v)]
    lo, hi = (min(finite), max(finite)) if finite else (0.0, 0.0)
    xs = [hi + 1.0 if v == math.inf else lo - 1.0 if v == -math.inf else v for v in x]
    res = spearmanr(xs, y)
    return float(res.statistic if hasattr(res, "statistic") else res[0]), float(res.pvalue if hasattr(res, "pvalue") else res[1])


def quartile_edges(values):
    s = sorted(values)
    n = len(s)
    return [s[min(n - 1, (n * q) // 4)] for q in (1, 2, 3)]


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return f"{v:.{digits}f}"


def fmt_p(p):
    if math.isnan(p):
        return "n/a"
    return "<1e-4" if p < 1e-4 else f"{p:.4f}"


def build(records, scenes, variant):
    """The joined per-scene table and the correlation results."""
    succ = scene_success(records, variant)
    if not succ:
        raise ValueError(f"no records of variant {variant!r}")
    missing = sorted(k for k in succ if k not in scenes)
    if missing:
        raise ValueError(f"{len(missing)} scenes of the records have no difficulty metrics, e.g. {missing[0]}")
    keys = sorted(succ, key=lambda k: (k[0], k[1]))
    rows = []
    for k in keys:
        n, s = succ[k]
        rows.append({"scene_set": k[0], "scene_seed": k[1], "episodes": n, "successes": s, "success": s / n,
                     "metrics": scenes[k]})
    sets = sorted({r["scene_set"] for r in rows}, key=lambda name: [r["scene_set"] for r in rows].index(name))
    corr = []
    for name, unit, harder in METRICS:
        x = [metric_value(r["metrics"], name, harder) for r in rows]
        y = [r["success"] for r in rows]
        rho, p = spearman(x, y)
        per_set = {}
        for sname in sets:
            idx = [i for i, r in enumerate(rows) if r["scene_set"] == sname]
            per_set[sname] = spearman([x[i] for i in idx], [y[i] for i in idx])[0]
        # Over the scene sets' means (e.g. densities): few points, coarse.
        means_x, means_y = [], []
        for sname in sets:
            idx = [i for i, r in enumerate(rows) if r["scene_set"] == sname]
            xs = [x[i] for i in idx if math.isfinite(x[i])]
            means_x.append(sum(xs) / len(xs) if xs else math.nan)
            means_y.append(sum(y[i] for i in idx) / len(idx))
        rho_sets = spearman(means_x, means_y)[0] if all(math.isfinite(v) for v in means_x) else math.nan
        corr.append({"metric": name, "unit": unit, "harder": harder,
                     "expected_sign": -1 if harder == "higher" else 1,
                     "spearman": rho, "p": p, "n": len(rows), "per_set": per_set, "over_set_means": rho_sets})
    return rows, sets, corr


def split_half(records, variant):
    """How reproducible per-scene success is: Spearman between the success
    rates of a scene's even- and odd-numbered episodes, and the
    Spearman-Brown estimate 2 rho / (1 + rho) for all of them, a rough
    ceiling for any metric's rho; (nan, nan) with one episode per scene."""
    even, odd = {}, {}
    for r in records:
        if r.get("variant") != variant:
            continue
        k = (r["scene_set"], int(r["scene_seed"]))
        (even if int(r.get("episode", 0)) % 2 == 0 else odd).setdefault(k, []).append(
            1 if r.get("end") == "reached" else 0)
    keys = sorted(k for k in even if k in odd)
    rho = spearman([sum(even[k]) / len(even[k]) for k in keys], [sum(odd[k]) / len(odd[k]) for k in keys])[0]
    return rho, (2 * rho / (1 + rho) if not math.isnan(rho) and rho > -1 else math.nan)


def write_outputs(rows, sets, corr, records, variant, out, source, plot):
    os.makedirs(out, exist_ok=True)
    n_eps = sorted({r["episodes"] for r in rows})
    half = split_half(records, variant)
    def clean(v):
        return None if isinstance(v, float) and not math.isfinite(v) else v
    doc = {"variant": variant, "scenes": len(rows), "episodes_per_scene": n_eps, "source": source,
           "split_half_spearman": clean(half[0]), "spearman_brown": clean(half[1]),
           "metrics": [{k: ({s: clean(x) for s, x in v.items()} if isinstance(v, dict) else clean(v))
                        for k, v in c.items()} for c in corr]}
    with open(os.path.join(out, "correlation.json"), "w", encoding="utf-8") as f:
        f.write(json.dumps(doc, indent=1, allow_nan=False) + "\n")
    lines = [f"### Spearman rank correlation of scene difficulty with `{variant}`'s per-scene success",
             "",
             f"{len(rows)} scenes, {', '.join(str(v) for v in n_eps)} episode(s) of `{variant}` per scene; "
             f"source: {source}. rho > 0: success rises with the metric. 'expected' is the sign if the metric "
             "orders difficulty; |rho| is what predicts.",
             "",
             f"Split-half reliability of the per-scene success (Spearman of even vs odd episodes): "
             f"{fmt(half[0])}; Spearman-Brown for all episodes: {fmt(half[1])} (a rough ceiling for any metric).",
             "",
             "| metric | unit | harder when | expected | rho (all scenes) | p | " +
             " | ".join(f"rho {s}" for s in sets) + " | rho over set means |",
             "| :--- | :--- | :--- | ---: | ---: | ---: | " + " | ".join("---:" for _ in sets) + " | ---: |"]
    for c in corr:
        lines.append(f"| {c['metric']} | {c['unit']} | {c['harder']} | {'+' if c['expected_sign'] > 0 else '-'} | "
                     f"{fmt(c['spearman'])} | {fmt_p(c['p'])} | " +
                     " | ".join(fmt(c["per_set"][s]) for s in sets) + f" | {fmt(c['over_set_means'])} |")
    with open(os.path.join(out, "correlation.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    # Success of every variant in each metric's quartiles.
    variants = sorted({r["variant"] for r in records})
    by_scene = {}
    for r in records:
        k = (r["scene_set"], int(r["scene_seed"]))
        by_scene.setdefault(r["variant"], {}).setdefault(k, []).append(1 if r.get("end") == "reached" else 0)
    tl = [f"### Success against each difficulty metric (quartiles of the {len(rows)} scenes)", ""]
    for name, unit, harder in METRICS:
        vals = {(r["scene_set"], r["scene_seed"]): metric_value(r["metrics"], name, harder) for r in rows}
        edges = quartile_edges(list(vals.values()))
        bins = [[k for k, v in vals.items() if (q == 0 or v > edges[q - 1]) and (q == 3 or v <= edges[q])]
                for q in range(4)]
        labels = [f"Q{q + 1} {'<=' if q < 3 else '>'} {fmt(edges[q] if q < 3 else edges[2], 2)} ({len(bins[q])})"
                  for q in range(4)]
        tl += [f"#### {name} [{unit}], harder when {harder}", "",
               "| variant | " + " | ".join(labels) + " |", "| :--- | " + " | ".join("---:" for _ in labels) + " |"]
        for v in variants:
            cells = []
            for b in bins:
                outcomes = [o for k in b for o in by_scene.get(v, {}).get(k, [])]
                cells.append(f"{100.0 * sum(outcomes) / len(outcomes):.1f} %" if outcomes else "n/a")
            tl.append(f"| {v} | " + " | ".join(cells) + " |")
        tl.append("")
    with open(os.path.join(out, "success_by_metric.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(tl))
    with open(os.path.join(out, "scenes.csv"), "w", encoding="utf-8") as f:
        f.write("scene_set,scene_seed,episodes,successes,success," + ",".join(m[0] for m in METRICS) + "\n")
        for r in rows:
            f.write(f"{r['scene_set']},{r['scene_seed']},{r['episodes']},{r['successes']},{r['success']:.6g}," +
                    ",".join("" if r["metrics"].get(m[0]) is None else f"{r['metrics'][m[0]]:.6g}" for m in METRICS)
                    + "\n")
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        cols = 4
        rws = (len(METRICS) + cols - 1) // cols
        fig, axes = plt.subplots(rws, cols, figsize=(4 * cols, 3.2 * rws))
        set_colors = {s: plt.cm.viridis(i / max(1, len(sets) - 1)) for i, s in enumerate(sets)}
        for ax, (name, unit, harder), c in zip(axes.flat, METRICS, corr):
            xs = [metric_value(r["metrics"], name, harder) for r in rows]
            finite = [v for v in xs if math.isfinite(v)]
            hi = max(finite) if finite else 1.0
            xs = [v if math.isfinite(v) else hi * 1.05 for v in xs]
            for s in sets:
                pts = [(x, r["success"]) for x, r in zip(xs, rows) if r["scene_set"] == s]
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=12, alpha=0.7, color=set_colors[s], label=s)
            ax.set_title(f"{name}: rho = {fmt(c['spearman'], 2)}", fontsize=9)
            ax.set_xlabel(f"{name} [{unit}]", fontsize=8)
            ax.set_ylabel("success rate", fontsize=8)
            ax.set_ylim(-0.05, 1.05)
        for ax in list(axes.flat)[len(METRICS):]:
            ax.axis("off")
        axes.flat[0].legend(fontsize=7)
        fig.suptitle(f"`{variant}` per-scene success against scene difficulty ({len(rows)} scenes)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "difficulty_vs_success.png"), dpi=90)
        plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--scenes", help="scenes.jsonl of `rappids-bench difficulty` (default RUN_DIR/scenes.jsonl)")
    ap.add_argument("--variant", default="paper")
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot", action="store_true")
    a = ap.parse_args(argv)
    scenes_path = a.scenes or os.path.join(a.run_dir, "scenes.jsonl")
    try:
        records = rappids_records.read_records(a.run_dir)
        scenes = read_scenes(scenes_path)
        rows, sets, corr = build(records, scenes, a.variant)
    except (rappids_records.RecordError, ValueError, OSError) as e:
        print(f"difficulty_report.py: error: {e}", file=sys.stderr)
        return 2
    write_outputs(rows, sets, corr, records, a.variant, a.out, os.path.basename(os.path.normpath(a.run_dir)), a.plot)
    best = max((c for c in corr if not math.isnan(c["spearman"])), key=lambda c: abs(c["spearman"]), default=None)
    print(f"difficulty_report: {len(rows)} scenes -> {a.out}" +
          (f"; strongest |rho| {abs(best['spearman']):.3f} ({best['metric']})" if best else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
