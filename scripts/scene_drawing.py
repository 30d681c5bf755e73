"""Top-down drawing of a mesh scene's triangles, shared by scripts/plot_gallery.py
and scripts/plot_flight.py (the C++ twin is scenes/top_down_map.cpp).

The episode and gallery files carry a mesh scene's triangles as
forest["mesh"] = {"vertices": [[x, y, z]...], "triangles": [[i, j, k]...]}
(bench/harness/episode_file.hpp; absent for a forest). A triangle is drawn
light where it projects, and dark where its part inside the flight heights
[z_lo, z_hi] projects (the triangle clipped to that slab), so an arch's
lintel above the path stays light and its posts dark. Edges are drawn too,
so a one-sided vertical wall (a segment from above) shows as a line.
"""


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


def draw_mesh(ax, mesh, lo, hi, z_lo, z_hi, near_colour="#3c3c4b", far_colour="#b9b9c8", zorder=1):
    """Adds the footprints to a matplotlib axis (light, then dark on top)."""
    from matplotlib.collections import PolyCollection

    near, far = mesh_footprints(mesh, lo, hi, z_lo, z_hi)
    if far:
        ax.add_collection(PolyCollection(far, facecolors=far_colour, edgecolors=far_colour, linewidths=0.6,
                                         zorder=zorder))
    if near:
        ax.add_collection(PolyCollection(near, facecolors=near_colour, edgecolors=near_colour, linewidths=0.6,
                                         zorder=zorder + 1))
    return len(near), len(far)
