#!/usr/bin/python3
"""Draws a failure gallery written by `rappids-bench gallery` and its index.

usage: scripts/plot_gallery.py GALLERY_DIR

For every episode of GALLERY_DIR/gallery.json, GALLERY_DIR/<stem>.png:
  left   top-down: the scene (shapes and mesh triangles reaching the flight
         heights dark), start
         and goal, the true path, the trajectory tracked at the end (bold from
         its start), the contact point (x) and the field of view of the frame
         shown;
  right  that frame's depth image (the one whose plan was tracked at the end;
         for an episode without any, the last frame) with the planned camera
         trajectory projected into it (solid where checked, dotted where nearer
         than min_check_distance, the never-checked near part) and the contact
         point: a marker inside the image, or an arrow at the border pointing
         toward it, labelled with how far outside it is.
Then GALLERY_DIR/index.md: the selection rule, the cells (variant, cause,
count, shown) and per episode its facts (cause and evidence from the record)
and the figure. Uses Debian's python3-numpy / matplotlib (/usr/bin/python3).
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rappids_records  # noqa: E402
import scene_drawing  # noqa: E402


def border_arrow(width, height, cx, cy, du, dv, length=0.25):
    """The arrow drawn for a point outside the image, in the direction
    (du, dv) from the principal point (cx, cy): (tail, head), the head on the
    image border (pixel coordinates, [0, width] x [0, height]) where the ray
    from (cx, cy) along (du, dv) leaves the image, the tail `length` of the
    way back toward (cx, cy). None if the direction is zero."""
    n = math.hypot(du, dv)
    if not n > 0:
        return None
    du, dv = du / n, dv / n
    ts = []
    if du > 0:
        ts.append((width - cx) / du)
    if du < 0:
        ts.append(-cx / du)
    if dv > 0:
        ts.append((height - cy) / dv)
    if dv < 0:
        ts.append(-cy / dv)
    t = min(ts)
    head = (cx + t * du, cy + t * dv)
    tail = (cx + (1 - length) * t * du, cy + (1 - length) * t * dv)
    return tail, head


def read_depth_m(path):
    """A depth PNG written by the gallery (16-bit, mm) in metres, NaN where
    there is no return (0)."""
    raw = np.asarray(mpimg.imread(path), dtype=float)  # 16-bit samples scaled to [0, 1]
    depth = np.round(raw * 65535.0) * 1e-3
    depth[depth <= 0] = np.nan
    return depth


def contact_in_camera(frame, surface_W):
    """The contact's surface point in the camera the frame was rendered at [m]."""
    R = np.array(frame["camera_W"]["R"], dtype=float)
    p = np.array(frame["camera_W"]["p"], dtype=float)
    return R.T @ (np.asarray(surface_W, dtype=float) - p)


def view_window(doc):
    """(lo, hi) corners [m] of the top-down view: the part of the path within
    12 m of its end (the contact, else the last position), at least 14 m wide."""
    path = np.array(doc["path_W"], dtype=float).reshape(-1, 4)
    contact = doc.get("contact")
    if contact:
        centre = np.array(contact["surface_W"][:2], dtype=float)
    elif len(path):
        centre = path[-1, 1:3]
    else:
        centre = np.array(doc["start_W"][:2], dtype=float)
    pts = path[:, 1:3] if len(path) else centre[None, :]
    recent = pts[np.linalg.norm(pts - centre, axis=1) < 12.0]
    if not len(recent):
        recent = centre[None, :]
    lo = np.minimum(recent.min(axis=0), centre - 7.0) - 1.0
    hi = np.maximum(recent.max(axis=0), centre + 7.0) + 1.0
    return lo, hi


def draw_forest(ax, forest, lo, hi, z_lo, z_hi):
    """The shapes inside the window, as two patch collections: those reaching
    the flight heights [z_lo, z_hi] dark, the rest light; a mesh scene's
    triangles the same way (scene_drawing.py: the part of each triangle
    within those heights dark)."""
    scene_drawing.draw_mesh(ax, forest.get("mesh"), lo, hi, z_lo, z_hi, near_colour="#555555",
                            far_colour="#d9d9d9", zorder=1)
    patches = {True: [], False: []}
    for c in forest.get("cones", []):
        ax_, ay, az, bx, by, bz, ra, rb = c
        r = max(ra, rb)
        if max(ax_, bx) + r < lo[0] or min(ax_, bx) - r > hi[0] or max(ay, by) + r < lo[1] or min(ay, by) - r > hi[1]:
            continue
        near = min(az, bz) <= z_hi and max(az, bz) >= z_lo
        d = np.array([bx - ax_, by - ay])
        L = np.hypot(*d)
        if L > 1e-9:
            nrm = np.array([-d[1], d[0]]) / L
            patches[near].append(Polygon([(ax_ + ra * nrm[0], ay + ra * nrm[1]), (bx + rb * nrm[0], by + rb * nrm[1]),
                                          (bx - rb * nrm[0], by - rb * nrm[1]), (ax_ - ra * nrm[0], ay - ra * nrm[1])],
                                         closed=True))
        patches[near].append(Circle((ax_, ay), ra))
        patches[near].append(Circle((bx, by), rb))
    bushes = {True: [], False: []}
    for x, y, z, r in forest.get("spheres", []):
        if x + r < lo[0] or x - r > hi[0] or y + r < lo[1] or y - r > hi[1]:
            continue
        bushes[z - r <= z_hi and z + r >= z_lo].append(Circle((x, y), r))
    for near in (False, True):
        ax.add_collection(PatchCollection(patches[near], fc="#555555" if near else "#d9d9d9", lw=0, zorder=1 + near))
        ax.add_collection(PatchCollection(bushes[near], fc="#74c476" if near else "#e5f5e0", lw=0, zorder=1 + near))


def draw_top_down(ax, doc):
    path = np.array(doc["path_W"], dtype=float).reshape(-1, 4)
    zs = path[:, 3] if len(path) else np.array([1.0])
    lo, hi = view_window(doc)
    draw_forest(ax, doc["forest"], lo, hi, zs.min() - 1.0, zs.max() + 1.0)
    start, goal = doc["start_W"], doc["goal_W"]
    ax.plot(start[0], start[1], "ks", ms=5, zorder=5, label="start")
    ax.plot(goal[0], goal[1], "k*", ms=9, zorder=5, label="goal")
    if len(path):
        ax.plot(path[:, 1], path[:, 2], "-", color="#2171b5", lw=1.2, zorder=4, label="true path")
    tracked = doc.get("tracked")
    if tracked and tracked.get("body_W"):
        tr = np.array(tracked["body_W"], dtype=float)
        ax.plot(tr[:, 1], tr[:, 2], "-", color="#e6550d", lw=2.0, zorder=4,
                label="tracked trajectory (frame %s)" % tracked.get("frame"))
    frame = doc.get("frame")
    if frame:
        p = np.array(frame["camera_W"]["p"], dtype=float)
        R = np.array(frame["camera_W"]["R"], dtype=float)
        K = frame["intrinsics"]
        rng = K["max_range"]
        edges = []
        for u in (0.0, float(K["width"])):
            ray = R @ np.array([(u - K["cx"]) / K["fx"], 0.0, 1.0])
            edges.append(p[:2] + rng * ray[:2])
        ax.add_patch(Polygon([tuple(p[:2]), tuple(edges[0]), tuple(edges[1])], closed=True, fill=False,
                             ls="--", lw=0.8, ec="#756bb1", zorder=3, label="field of view, frame %d" % frame["index"]))
    contact = doc.get("contact")
    if contact:
        s = contact["surface_W"]
        ax.plot(s[0], s[1], "x", color="#cb181d", ms=10, mew=2.5, zorder=6, label="contact")
        b = contact["body_W"]
        ax.add_patch(Circle((b[0], b[1]), doc["physical_radius_m"], fill=False, ec="#cb181d", lw=1, zorder=6))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    ax.set_title("top-down", fontsize=9)


def draw_image(ax, doc, gallery_dir):
    frame = doc.get("frame")
    if not frame:
        ax.text(0.5, 0.5, "no frame was taken", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    K = frame["intrinsics"]
    W, H = K["width"], K["height"]
    depth_m = read_depth_m(os.path.join(gallery_dir, frame["depth_png"]))
    im = ax.imshow(depth_m, cmap="viridis_r", vmin=0, vmax=K["max_range"], extent=(0, W, H, 0),
                   interpolation="nearest")
    plt.colorbar(im, ax=ax, fraction=0.035, label="depth [m] (white: no return)")
    m = frame["min_check_distance"]
    px = [p for p in frame.get("trajectory_px", []) if p[1] is not None]
    if px:
        arr = np.array(px, dtype=float)
        checked = arr[:, 3] >= m
        for mask, style, label in ((checked, "-", "planned trajectory (checked)"),
                                   (~checked, ":", "nearer than min_check_distance (unchecked)")):
            if mask.any():
                seg = np.where(mask, arr[:, 1], np.nan), np.where(mask, arr[:, 2], np.nan)
                ax.plot(seg[0], seg[1], style, color="#e6550d", lw=2, label=label)
        # The planning sphere around checked samples (every 0.25 s): where it
        # leaves the image, the checker assumed free space it did not see.
        r = frame["planning_radius"]
        last = -1.0
        for tau, u, v, z in arr[checked]:
            if tau - last >= 0.25 or tau == arr[checked][-1, 0]:
                ax.add_patch(Circle((u, v), K["fx"] * r / z, fill=False, ec="#e6550d", lw=0.6, alpha=0.7))
                last = tau
    contact = doc.get("contact")
    cp = frame.get("contact_px")
    if contact and cp:
        if cp["u"] is not None and cp["outside_px"] == 0:
            ax.plot(cp["u"], cp["v"], "x", color="#cb181d", ms=12, mew=3, label="contact (%.2f m)" % cp["z"])
        else:
            if cp["u"] is not None:
                du, dv = cp["u"] - K["cx"], cp["v"] - K["cy"]
                text = "contact %.0f px outside" % cp["outside_px"]
            else:  # behind the camera: point toward its side
                q = contact_in_camera(frame, contact["surface_W"])
                du, dv = q[0], q[1]
                text = "contact behind the camera (z = %.2f m)" % q[2]
            arrow = border_arrow(W, H, K["cx"], K["cy"], du, dv)
            if arrow:
                (tx, ty), (hx, hy) = arrow
                ax.annotate("", xy=(hx, hy), xytext=(tx, ty),
                            arrowprops=dict(arrowstyle="-|>", color="#cb181d", lw=2.5))
                ax.text(tx, ty, text, color="#cb181d", fontsize=7, ha="center", va="center",
                        bbox=dict(fc="white", ec="none", alpha=0.7))
    ax.set_xlim(0, W)
    ax.set_ylim(H, 0)
    ax.set_xlabel("u [px]")
    ax.set_ylabel("v [px]")
    what = "certified the tracked plan" if frame["certified"] else "last frame (nothing was tracked)"
    ax.set_title("frame %d at %.2f s: %s" % (frame["index"], frame["image_t_s"], what), fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, loc="lower left")


def plot_episode(gallery_dir, doc, png):
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [1, 1.25]})
    draw_top_down(a, doc)
    draw_image(b, doc, gallery_dir)
    fig.suptitle("%s: %s / %s at %.2f s" % (doc["key"], doc["end"], doc.get("cause") or "unknown",
                                             doc.get("end_time_s") or float("nan")), fontsize=10)
    fig.savefig(os.path.join(gallery_dir, png), dpi=110, bbox_inches="tight")
    plt.close(fig)


def fmt(x, unit="", digits=2):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return ("%." + str(digits) + "f%s") % (x, unit)
    return str(x)


def facts(doc):
    """The record's cause evidence, one Markdown line."""
    r = doc["record"]
    parts = ["end **%s**, cause **%s** at %s s" % (doc["end"], doc.get("cause") or "unknown", fmt(doc["end_time_s"]))]
    c = r.get("collision")
    if isinstance(c, dict):
        pix = c.get("pixel") or [None, None]
        where = ("pixel (%s, %s)" % (fmt(pix[0], "", 0), fmt(pix[1], "", 0)) if pix[0] is not None
                 else "behind the camera")
        if c.get("outside_px"):
            where += ", %s px outside the image" % fmt(c["outside_px"], "", 0)
        parts += ["%s hit at (%s)" % (c.get("surface", "?"), ", ".join(fmt(v) for v in c.get("contact_W") or [])),
                  "tracked plan of frame %s, %s s before" % (c.get("frame"), fmt(c.get("since_plan_s"))),
                  where, "depth %s m (image %s m, planned %s m)" % (
                      fmt(c.get("depth_m")), fmt(c.get("image_depth_m")), fmt(c.get("planned_depth_m"))),
                  "tracking error %s m (margin %s m)" % (fmt(c.get("tracking_error_m"), "", 3),
                                                         fmt(c.get("tracking_margin_m"), "", 2)),
                  "certified clearance %s m" % fmt(c.get("certified_clearance_m"), "", 3),
                  "oracle free: %s" % fmt(c.get("oracle_free"))]
        if c.get("ground_reason"):
            parts.append("ground reason: %s" % c["ground_reason"])
    t = r.get("timeout")
    if isinstance(t, dict):
        parts.append("last %s s: progress %s m, plan found in %s of the planned frames" % (
            fmt(t.get("window_s"), "", 1), fmt(t.get("progress_m")),
            "n/a" if t.get("found_share") is None else "%.0f %%" % (100 * t["found_share"])))
    if doc["end"] == "diverged" and r.get("end_message"):
        parts.append(r["end_message"])
    if not doc.get("replay", {}).get("match", True):
        parts.append("**the replay differs from the record at %s**" % doc["replay"].get("difference", {}).get("path"))
    return "; ".join(parts) + "."


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    try:
        index = rappids_records.read_json(os.path.join(d, "gallery.json"))
    except rappids_records.RecordError as e:
        sys.exit("plot_gallery: %s: not a gallery (%s)" % (d, e))
    out = ["# Failure gallery of %s\n" % index["run_dir"],
           "Suite `%s`; up to %d episodes per (variant, cause), replayed by `rappids-bench gallery`. "
           "Chosen: %s.\n" % (index["suite"], index["per_cause"], index["selection_rule"]),
           "| variant | end | cause | failures | shown |", "| :--- | :--- | :--- | ---: | ---: |"]
    for c in index["cells"]:
        out.append("| %s | %s | %s | %d | %d |" % (c["variant"], c["end"], c["cause"], c["count"], len(c["keys"])))
    out.append("")
    for e in index["episodes"]:
        try:
            doc = rappids_records.read_json(os.path.join(d, e["file"]))
        except rappids_records.RecordError as err:
            sys.exit(f"plot_gallery: {err}")
        png = e["file"][:-len(".json")] + ".png"
        plot_episode(d, doc, png)
        out.append("## %s: %s (`%s`)\n" % (e["variant"], e.get("cause") or "unknown", e["key"]))
        out.append(facts(doc) + "\n")
        out.append("![%s](%s)\n" % (e["key"], png))
    with open(os.path.join(d, "index.md"), "w") as f:
        f.write("\n".join(out) + "\n")
    print("plot_gallery: %d episodes -> %s" % (len(index["episodes"]), os.path.join(d, "index.md")))


if __name__ == "__main__":
    main()
