#!/usr/bin/python3
"""Draws the paper's Fig. 8-11 for one episode written by `rappids-bench fly`.

usage: scripts/plot_flight.py EPISODE_JSON [OUT_DIR]

Fig. 8  path over the trees (or a mesh scene's triangles) seen from above -> fig8_path.png
Fig. 9  position versus time                       -> fig9_position.png
Fig. 10 per-axis velocity with the v_max lines     -> fig10_velocity.png
Fig. 11 candidates sampled / better than current   -> fig11_candidates.png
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
import scene_drawing  # noqa: E402


def frames_array(frames, key):
    return np.array([[np.nan if v is None else v for v in f[key]] for f in frames], dtype=float)


def footer(fig, doc):
    prov = doc.get("provenance", {})
    fig.text(0.01, 0.005, "rappids-bench %s, %s" % (prov.get("git_commit", "?")[:12], prov.get("command", "")),
             fontsize=6, color="gray")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(path))
    os.makedirs(out, exist_ok=True)
    try:
        doc = rappids_records.read_json(path)
    except rappids_records.RecordError as e:
        sys.exit(f"plot_flight: {e}")
    ep = doc["episode"]
    frames = ep["frames"]
    if not frames:
        sys.exit("%s: the episode has no frames" % path)
    t = np.array([f["t_s"] for f in frames])
    p = frames_array(frames, "p_WB_est")
    v = frames_array(frames, "v_WB_est")
    p_true = frames_array(frames, "p_WB_true")
    start = np.array(doc["forest"]["start"])
    goal = np.array(doc["forest"]["goal"])
    v_max = doc["variant"]["v_max_mps"]
    title = "%s, %s seed %s: %s at %.1f s" % (doc["variant"]["name"], doc["scene"]["family"], doc["scene"]["seed"],
                                              ep["end"], ep["end_time_s"])

    # Fig. 8: the path over the trees, from above.
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for c in doc["forest"]["cones"]:
        ax_, ay, az, bx, by, bz, ra, rb = c
        if min(az, bz) <= 2.5 and max(az, bz) >= 0.0 and abs(bz - az) > 0.5 * np.hypot(bx - ax_, by - ay):
            ax.add_patch(plt.Circle((ax_, ay), ra, color="saddlebrown", alpha=0.8))  # trunk
        else:
            ax.plot([ax_, bx], [ay, by], color="peru", lw=1.0, alpha=0.6)  # branch
    for s in doc["forest"]["spheres"]:
        ax.add_patch(plt.Circle((s[0], s[1]), s[3], color="olivedrab", alpha=0.5))
    if doc["forest"].get("mesh"):  # a mesh scene: triangles within 1 m of the flown heights dark
        area_lo, area_hi = doc["forest"]["area_min"], doc["forest"]["area_max"]
        z = p_true[:, 2][~np.isnan(p_true[:, 2])]
        scene_drawing.draw_mesh(ax, doc["forest"]["mesh"], area_lo, area_hi, z.min() - 1.0, z.max() + 1.0)
        ax.set_xlim(area_lo[0], area_hi[0])
        ax.set_ylim(area_lo[1], area_hi[1])
    ax.plot(p_true[:, 0], p_true[:, 1], "r-", lw=1.5, label="path")
    ax.plot(*start[:2], "bo", label="start")
    ax.plot(*goal[:2], "go", label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Fig. 8 - " + title)
    ax.legend(loc="upper left", fontsize=8)
    footer(fig, doc)
    fig.savefig(os.path.join(out, "fig8_path.png"), dpi=150, bbox_inches="tight")

    # Fig. 9: position versus time, relative to the start.
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for i, name in enumerate("xyz"):
        ax.plot(t, p[:, i] - start[i], label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position - start [m]")
    ax.set_title("Fig. 9 - estimated position")
    ax.legend()
    ax.grid(alpha=0.3)
    footer(fig, doc)
    fig.savefig(os.path.join(out, "fig9_position.png"), dpi=150, bbox_inches="tight")

    # Fig. 10: per-axis velocity and magnitude with the v_max lines.
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for i, name in enumerate("xyz"):
        ax.plot(t, v[:, i], label="v_" + name)
    ax.plot(t, np.linalg.norm(v, axis=1), "k", lw=1, label="|v|")
    ax.axhline(v_max, color="r", ls="--", lw=1, label="+-v_max")
    ax.axhline(-v_max, color="r", ls="--", lw=1)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("velocity [m/s]")
    ax.set_title("Fig. 10 - estimated velocity")
    ax.legend(fontsize=8, ncol=5)
    ax.grid(alpha=0.3)
    footer(fig, doc)
    fig.savefig(os.path.join(out, "fig10_velocity.png"), dpi=150, bbox_inches="tight")

    # Fig. 11: candidates sampled and better than the current trajectory.
    planned = np.array([f["planned"] for f in frames])
    sampled = np.array([f["candidates_sampled"] for f in frames], dtype=float)
    better = np.array([f["candidates_better"] for f in frames], dtype=float)
    fig, axes = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    axes[0].plot(t[planned], sampled[planned], ".", ms=3)
    axes[0].set_ylabel("sampled")
    axes[1].plot(t[planned], better[planned], ".", ms=3, color="C2")
    axes[1].set_ylabel("better than current")
    axes[1].set_xlabel("t [s]")
    n_planned = int(planned.sum())
    n_better = int((better[planned] > 0).sum())
    share = 100.0 * n_better / n_planned if n_planned else float("nan")
    axes[0].set_title("Fig. 11 - candidates per frame; a better-than-current trajectory in %d of %d planned "
                      "frames (%.0f %%)" % (n_better, n_planned, share), fontsize=9)
    print("plot_flight: better than current in %d of %d planned frames (%.1f %%); sampled per frame min %d, "
          "median %d, max %d" % (n_better, n_planned, share, sampled[planned].min(), np.median(sampled[planned]),
                                 sampled[planned].max()))
    footer(fig, doc)
    fig.savefig(os.path.join(out, "fig11_candidates.png"), dpi=150, bbox_inches="tight")
    print("plot_flight: wrote fig8..fig11 to", out)


if __name__ == "__main__":
    main()
