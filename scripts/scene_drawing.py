"""Top-down drawing of a mesh scene's triangles, shared by scripts/plot_gallery.py
and scripts/plot_flight.py (the C++ twin is scenes/top_down_map.cpp).

The episode and gallery files carry a mesh scene's triangles as
forest["mesh"] = {"vertices": [[x, y, z]...], "triangles": [[i, j, k]...]}
(bench/harness/episode_file.hpp; absent for a forest), with "solid": per
triangle +1 / -1 if its component is a closed solid, 0 if open. A triangle
is drawn light where it projects, and dark where its part inside the
flight heights [z_lo, z_hi] projects (the triangle clipped to that slab),
so an arch's lintel above the path stays light and its posts dark; the
inside of a solid at the middle of those heights is dark too (a tall
pillar, whose walls alone would leave it hollow), from the winding number
of an upward ray on a grid. Edges are drawn too, so a one-sided vertical
wall (a segment from above) shows as a line. As scenes/top_down_map.cpp.
"""
import numpy as np


def clip_to_slab(tri, z_lo, z_hi):
    """The part of triangle `tri` ([[x, y, z]] * 3) with z_lo <= z <= z_hi, as
    the xy polygon of its vertices (Sutherland-Hodgman against the two
    planes); [] if none of it is inside. Convex; may be a segment or a point."""
    poly = [tuple(float(c) for c in p) for p in tri]
    for z0, keep_above in ((z_lo, True), (z_hi, False)):
        out = []
        for i, p in enumerate(poly):
            q = poly[(i + 1) % len(poly)]
            p_in = p[2] >= z0 if keep_above else p[2] <= z0
            q_in = q[2] >= z0 if keep_above else q[2] <= z0
            if p_in:
                out.append(p)
            if p_in != q_in:
                t = (z0 - p[2]) / (q[2] - p[2])
                out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), z0))
        poly = out
        if not poly:
            return []
    return [(p[0], p[1]) for p in poly]


def mesh_footprints(mesh, lo, hi, z_lo, z_hi):
    """(near, far): xy polygons of the triangles whose xy box meets the window
    [lo, hi]: near the parts inside [z_lo, z_hi], far the whole projections
    of the triangles (drawn first, under the near ones)."""
    near, far = [], []
    if not mesh:
        return near, far
    vs = mesh.get("vertices", [])
    for t in mesh.get("triangles", []):
        tri = [vs[t[0]], vs[t[1]], vs[t[2]]]
        xs = [p[0] for p in tri]
        ys = [p[1] for p in tri]
        if max(xs) < lo[0] or min(xs) > hi[0] or max(ys) < lo[1] or min(ys) > hi[1]:
            continue
        far.append([(p[0], p[1]) for p in tri])
        part = clip_to_slab(tri, z_lo, z_hi)
        if part:
            near.append(part)
    return near, far


def solid_mask(mesh, lo, hi, z, res=0.05):
    """(xs, ys, mask): grid cell centres every `res` over [lo, hi] and whether
    each, at height z, is inside a closed solid of the mesh (the winding
    number of an upward ray: +1 per triangle above facing up, -1 facing down,
    times the component's orientation)."""
    xs = np.arange(lo[0] + res / 2, hi[0], res)
    ys = np.arange(lo[1] + res / 2, hi[1], res)
    winding = np.zeros((len(ys), len(xs)), dtype=int)
    if not mesh or not len(xs) or not len(ys):
        return xs, ys, winding > 0
    vs = np.asarray(mesh.get("vertices", []), dtype=float).reshape(-1, 3)
    solid = mesh.get("solid") or [0] * len(mesh.get("triangles", []))
    for t, orientation in zip(mesh.get("triangles", []), solid):
        if not orientation:
            continue
        a, b, c = vs[t[0]], vs[t[1]], vs[t[2]]
        ab, ac = b[:2] - a[:2], c[:2] - a[:2]
        area2 = ab[0] * ac[1] - ab[1] * ac[0]
        if area2 == 0:
            continue
        i0, i1 = np.searchsorted(xs, min(a[0], b[0], c[0])), np.searchsorted(xs, max(a[0], b[0], c[0]), "right")
        j0, j1 = np.searchsorted(ys, min(a[1], b[1], c[1])), np.searchsorted(ys, max(a[1], b[1], c[1]), "right")
        if i0 >= i1 or j0 >= j1:
            continue
        qx, qy = np.meshgrid(xs[i0:i1] - a[0], ys[j0:j1] - a[1])
        u = (qx * ac[1] - qy * ac[0]) / area2
        v = (ab[0] * qy - ab[1] * qx) / area2
        inside = (u >= 0) & (v >= 0) & (u + v <= 1) & (a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]) > z)
        winding[j0:j1, i0:i1] += np.where(inside, (1 if area2 > 0 else -1) * int(orientation), 0)
    return xs, ys, winding > 0


def draw_mesh(ax, mesh, lo, hi, z_lo, z_hi, near_colour="#3c3c4b", far_colour="#b9b9c8", zorder=1):
    """Adds the footprints to a matplotlib axis (light, then dark on top)."""
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import ListedColormap

    xs, ys, mask = solid_mask(mesh, lo, hi, 0.5 * (z_lo + z_hi))
    if mask.any():
        res = xs[1] - xs[0] if len(xs) > 1 else 0.05
        ax.imshow(np.ma.masked_where(~mask, mask.astype(float)), cmap=ListedColormap([near_colour]), vmin=0, vmax=1,
                  origin="lower", interpolation="nearest", aspect="auto", zorder=zorder + 1,
                  extent=(xs[0] - res / 2, xs[-1] + res / 2, ys[0] - res / 2, ys[-1] + res / 2))
    near, far = mesh_footprints(mesh, lo, hi, z_lo, z_hi)
    if far:
        ax.add_collection(PolyCollection(far, facecolors=far_colour, edgecolors=far_colour, linewidths=0.6,
                                         zorder=zorder))
    if near:
        ax.add_collection(PolyCollection(near, facecolors=near_colour, edgecolors=near_colour, linewidths=0.6,
                                         zorder=zorder + 1))
    return len(near), len(far)
