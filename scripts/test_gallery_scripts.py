#!/usr/bin/python3
"""Tests of the Python side of issue 10's reports: the end-cause list shared by
the scripts (rappids_records.END_CAUSES against metrics/end_cause.cpp), the
"causes moved" wording (as metrics/report_tables.cpp writes it), the causes
table of scripts/paper_effects.py on synthetic paired records, the causes
stacked bars of scripts/plot_suite.py, and scripts/plot_gallery.py: the
border arrow against brute force, the depth PNG's scale, and a whole gallery
drawn from a synthetic episode; scripts/scene_drawing.py's slab clipping of a
mesh scene's triangles against brute force, and the gallery and
scripts/plot_flight.py drawing a mesh scene."""

import importlib.util
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import rappids_records  # noqa: E402


def load(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(HERE, name + ".py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


plot_gallery = load("plot_gallery")
plot_suite = load("plot_suite")
scene_drawing = load("scene_drawing")


class CauseListTest(unittest.TestCase):
    def test_matches_the_cpp_list_in_order_with_ends(self):
        with open(os.path.join(ROOT, "metrics", "end_cause.cpp")) as f:
            text = f.read()
        table = text[text.index("kCauseNames[]"):]
        table = table[:table.index("};")]
        rows = re.findall(r'\{EndCause::k\w+, "([a-z-]+)", (?:EpisodeEnd::k(\w+)|std::nullopt)\}', table)
        cpp = [(name, end.lower() if end else None) for name, end in rows]
        self.assertGreater(len(cpp), 15)
        self.assertEqual(list(rappids_records.END_CAUSES), cpp)

    def test_cause_of_v1_records_is_unknown(self):
        self.assertEqual(rappids_records.cause_of({"end": "collision"}), "unknown")
        self.assertEqual(rappids_records.cause_of({"cause": "stuck"}), "stuck")


class CausesMovedTest(unittest.TestCase):
    def test_wording_of_the_cpp_tables(self):
        cm = rappids_records.causes_moved
        # report_tables.cpp's own example: "+5 outside-fov, -3 stuck".
        self.assertEqual(cm({"outside-fov": 5, "stuck": 1, "reached": 2}, {"stuck": 4, "reached": 9}),
                         "+5 outside-fov, -3 stuck")
        # ties in cause order (near-unchecked before stuck), whatever the dict order
        self.assertEqual(cm({"stuck": 1, "near-unchecked": 1}, {}), "+1 near-unchecked, +1 stuck")
        self.assertEqual(cm({"reached": 3}, {"reached": 1}), "none")
        self.assertEqual(cm({"stuck": 2}, {"stuck": 2}), "none")
        self.assertEqual(cm({}, {"unknown": 2, "flipped": 2}), "-2 flipped, -2 unknown")


def write_run(d, records, sets=(("rho0.1", 0.1),)):
    os.makedirs(d, exist_ok=True)
    run = {"suite": {"suite": "t", "scene_sets": [{"name": n, "spec": {"density": rho}} for n, rho in sets]},
           "provenance": {"git_commit": "test"}}
    with open(os.path.join(d, "run.json"), "w") as f:
        json.dump(run, f)
    with open(os.path.join(d, "episodes.jsonl"), "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")


def rec(variant, seed, end, cause=None, scene_set="rho0.1"):
    r = {"key": "%s/s%d/e0/%s" % (scene_set, seed, variant), "variant": variant, "scene_set": scene_set,
         "scene_seed": seed, "episode": 0, "end": end, "time_to_goal_s": 10.0 if end == "reached" else None,
         "tracking_error_mean_m": 0.05, "min_clearance_m": 0.5, "max_abs_v_W": [3, 1, 1],
         "latency_cpu_s": {"p50": 0.001}, "end_time_s": 10.0}
    if cause is not None:
        r["cause"] = cause
    return r


class PaperEffectsCausesTest(unittest.TestCase):
    def run_effects(self, records):
        with tempfile.TemporaryDirectory() as tmp:
            write_run(tmp, records)
            out = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "paper_effects.py"), tmp],
                                 check=True, capture_output=True, text=True, timeout=120).stdout
        return out

    def test_causes_moved_by_a_change_from_paired_episodes(self):
        rows = []
        # paper-fov-margin vs paper on 6 seeds: paper reaches on 0-3, stuck on 4-5; without the
        # margin: outside-fov on 0-2, reached 3, stuck 4; seed 5 flown by paper only (unpaired).
        paper = ["reached"] * 4 + ["stuck", "stuck"]
        nomargin = ["outside-fov"] * 3 + ["reached", "stuck"]
        end = {"reached": "reached", "stuck": "timeout", "outside-fov": "collision"}
        for s, c in enumerate(paper):
            rows.append(rec("paper", s, end[c], c))
        for s, c in enumerate(nomargin):
            rows.append(rec("paper-fov-margin", s, end[c], c))
        out = self.run_effects(rows)
        self.assertIn("### End causes moved (A - B, paired episodes)", out)
        line = [l for l in out.splitlines() if l.startswith("| fov-margin removed from paper")][-1]
        # A = paper, B = paper-fov-margin over seeds 0-4: stuck 1 vs 1, outside-fov 0 vs 3.
        self.assertEqual(line, "| fov-margin removed from paper | paper | paper-fov-margin | "
                               "-3 outside-fov | -3 outside-fov |")

    def test_no_causes_table_for_v1_records(self):
        rows = [rec("paper", s, "reached") for s in range(3)] + [rec("paper-fov-margin", s, "collision")
                                                                  for s in range(3)]
        self.assertNotIn("End causes moved", self.run_effects(rows))


class PlotSuiteCausesTest(unittest.TestCase):
    def test_counts_from_summary_or_records_and_plot(self):
        records = [rec("paper", 1, "timeout", "stuck"), rec("paper", 2, "reached", "reached"),
                   rec("rappids", 1, "collision")]
        with tempfile.TemporaryDirectory() as tmp:
            write_run(tmp, records)
            counts, n = plot_suite.cause_counts(tmp, {"groups": [{"variant": "paper", "scene_set": "rho0.1"}]})
            self.assertEqual(counts, {("paper", "rho0.1"): {"stuck": 1, "reached": 1},
                                      ("rappids", "rho0.1"): {"unknown": 1}})
            self.assertEqual(n, {("paper", "rho0.1"): 2, ("rappids", "rho0.1"): 1})
            summary = {"groups": [{"variant": "paper", "scene_set": "rho0.1", "n": 4,
                                   "causes": {"stuck": 3, "reached": 1}}]}
            counts, n = plot_suite.cause_counts(tmp, summary)
            self.assertEqual(counts, {("paper", "rho0.1"): {"stuck": 3, "reached": 1}})
            with open(os.path.join(tmp, "run.json")) as f:
                run = json.load(f)
            self.assertTrue(plot_suite.plot_causes(tmp, tmp, run, summary))
            self.assertGreater(os.path.getsize(os.path.join(tmp, "causes.png")), 1000)


class BorderArrowTest(unittest.TestCase):
    def test_head_on_the_border_along_the_direction(self):
        rnd = random.Random(5)
        for _ in range(2000):
            W, H = rnd.choice([(320, 240), (640, 480), (100, 300)])
            cx, cy = rnd.uniform(0.2, 0.8) * W, rnd.uniform(0.2, 0.8) * H
            a = rnd.uniform(-math.pi, math.pi)
            du, dv = math.cos(a) * rnd.uniform(0.1, 900), math.sin(a) * rnd.uniform(0.1, 900)
            (tx, ty), (hx, hy) = plot_gallery.border_arrow(W, H, cx, cy, du, dv)
            # on the border, inside the closed image
            self.assertTrue(-1e-9 <= hx <= W + 1e-9 and -1e-9 <= hy <= H + 1e-9)
            self.assertAlmostEqual(min(hx, W - hx, hy, H - hy), 0.0, delta=1e-9)
            # along the direction from the principal point (brute force: the
            # farthest in-image point of the ray, by stepping)
            self.assertAlmostEqual((hx - cx) * dv - (hy - cy) * du, 0.0, delta=1e-6 * (W + H) * math.hypot(du, dv))
            self.assertGreater((hx - cx) * du + (hy - cy) * dv, 0)
            n = math.hypot(du, dv)
            step, t = 0.01, 0.0
            while 0 <= cx + (t + step) * du / n <= W and 0 <= cy + (t + step) * dv / n <= H:
                t += step
            self.assertAlmostEqual(math.hypot(hx - cx, hy - cy), t, delta=0.011)
            # the tail on the same ray, inside
            self.assertAlmostEqual(math.hypot(tx - cx, ty - cy), 0.75 * t, delta=0.011)
        self.assertIsNone(plot_gallery.border_arrow(320, 240, 160, 120, 0, 0))


def write_png16(path, mm):
    from PIL import Image
    Image.fromarray(np.asarray(mm, dtype=np.uint16)).save(path)


class PlotGalleryTest(unittest.TestCase):
    def test_depth_png_in_metres(self):
        with tempfile.TemporaryDirectory() as tmp:
            mm = np.array([[0, 1, 1234], [65535, 100, 9999]], dtype=np.uint16)
            p = os.path.join(tmp, "d.png")
            write_png16(p, mm)
            d = plot_gallery.read_depth_m(p)
            self.assertTrue(np.isnan(d[0, 0]))
            np.testing.assert_allclose(d[~np.isnan(d)], mm[mm > 0] * 1e-3, rtol=0, atol=1e-12)

    def synthetic(self):
        W, H, fx, cx, cy = 80, 60, 50.0, 40.0, 30.0
        # Camera at the origin looking along +x (C: x right = -y_W, y down = -z_W, z forward = +x_W).
        R = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
        surface = [3.0, 4.0, 1.0]  # outside the image to the left
        q = np.array(R).T @ np.array(surface)
        traj = [[0.1 * k, cx + fx * 0.0, cy, 0.5 * k] for k in range(1, 8)]
        doc = {
            "key": "rho0.1/s1/e0/paper", "variant": "paper", "scene_set": "rho0.1", "density": 0.1,
            "end": "collision", "cause": "outside-fov", "end_time_s": 4.2, "end_message": "",
            "record": {"collision": {"surface": "tree", "contact_W": surface, "frame": 3, "since_plan_s": 0.4,
                                     "pixel": [cx + fx * q[0] / q[2], cy + fx * q[1] / q[2]],
                                     "outside_px": 12.0, "depth_m": q[2], "image_depth_m": None,
                                     "planned_depth_m": 2.0, "tracking_error_m": 0.05, "tracking_margin_m": 0.3,
                                     "certified_clearance_m": 0.7, "oracle_free": True, "ground_reason": ""}},
            "forest": {"cones": [[3, 4.3, 0, 3, 4.3, 8, 0.2, 0.1], [2, -3, 2, 3, -2, 2.5, 0.05, 0.02]],
                       "spheres": [[5, 1, 0.5, 0.5]]},
            "physical_radius_m": 0.3, "start_W": [-5, 0, 1], "goal_W": [20, 0, 1],
            "path_W": [[0.1 * k, -5 + 0.8 * k, 0.4 * k, 1.0] for k in range(12)],
            "contact": {"t_s": 4.2, "body_W": [2.8, 3.8, 1.0], "surface_W": surface},
            "tracked": {"frame": 3, "t0_s": 3.8, "duration_s": 1.0, "body_W": [[3.8, 0, 0, 1], [4.8, 3, 4, 1]]},
            "frame": {"index": 3, "certified": True, "t_s": 3.8, "image_t_s": 3.8, "depth_png": "ep.depth.png",
                      "intrinsics": {"width": W, "height": H, "fx": fx, "fy": fx, "cx": cx, "cy": cy,
                                     "max_range": 10.0},
                      "min_check_distance": 1.0, "planning_radius": 0.6,
                      "camera_W": {"p": [0, 0, 0], "R": R}, "trajectory_px": [[0.0, None, None, 0.0]] + traj,
                      "contact_px": {"u": cx + fx * q[0] / q[2], "v": cy + fx * q[1] / q[2], "z": q[2],
                                     "outside_px": 12.0}},
            "replay": {"match": True},
        }
        index = {"run_dir": "somewhere", "suite": "t", "per_cause": 3, "selection_rule": "the rule",
                 "cells": [{"variant": "paper", "end": "collision", "cause": "outside-fov", "count": 5,
                            "keys": [doc["key"]]}],
                 "episodes": [{"key": doc["key"], "variant": "paper", "scene_set": "rho0.1", "end": "collision",
                               "cause": "outside-fov", "file": "ep.json", "replay_match": True}]}
        return doc, index

    def draw(self, tmp, doc, index):
        H, W = doc["frame"]["intrinsics"]["height"], doc["frame"]["intrinsics"]["width"]
        with open(os.path.join(tmp, "gallery.json"), "w") as f:
            json.dump(index, f)
        with open(os.path.join(tmp, "ep.json"), "w") as f:
            json.dump(doc, f)
        write_png16(os.path.join(tmp, "ep.depth.png"), np.full((H, W), 4000, dtype=np.uint16))
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_gallery.py"), tmp], check=True,
                       capture_output=True, timeout=120)

    def test_draws_a_gallery_and_writes_its_index(self):
        doc, index = self.synthetic()
        with tempfile.TemporaryDirectory() as tmp:
            self.draw(tmp, doc, index)
            with open(os.path.join(tmp, "index.md")) as f:
                md = f.read()
            self.assertGreater(os.path.getsize(os.path.join(tmp, "ep.png")), 5000)
        self.assertIn("| paper | collision | outside-fov | 5 | 1 |", md)
        self.assertIn("## paper: outside-fov (`rho0.1/s1/e0/paper`)", md)
        self.assertIn("12 px outside the image", md)
        self.assertIn("![rho0.1/s1/e0/paper](ep.png)", md)

    def test_draws_a_mesh_scene(self):
        # The synthetic episode of test_draws_a_gallery_and_writes_its_index
        # in a mesh scene: a box and a lintel above the flight heights.
        doc, index = self.synthetic()
        doc["density"] = None
        doc["forest"] = {"cones": [], "spheres": [], "mesh": box_mesh([(2, 3, 0, 3, 5, 4), (6, -2, 2.6, 7, 2, 3.2)])}
        with tempfile.TemporaryDirectory() as tmp:
            self.draw(tmp, doc, index)
            self.assertGreater(os.path.getsize(os.path.join(tmp, "ep.png")), 5000)

    def test_refuses_a_directory_without_gallery(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_gallery.py"), tmp],
                               capture_output=True, text=True, timeout=60)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not a gallery", r.stderr)


def box_mesh(boxes):
    """Closed boxes (x0, y0, z0, x1, y1, z1) as episode-file mesh JSON."""
    vs, ts = [], []
    for x0, y0, z0, x1, y1, z1 in boxes:
        b = len(vs)
        vs += [[x, y, z] for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
        for q in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
            ts += [[b + q[0], b + q[1], b + q[2]], [b + q[0], b + q[2], b + q[3]]]
    return {"vertices": vs, "triangles": ts, "solid": [1] * len(ts)}  # closed, outward


def polygon_area(poly):
    return 0.5 * abs(sum(poly[i][0] * poly[(i + 1) % len(poly)][1] - poly[(i + 1) % len(poly)][0] * poly[i][1]
                         for i in range(len(poly))))


def in_convex(poly, p, tol=1e-9):
    """p in the convex polygon (either orientation; a segment or point: within tol of it)."""
    if len(poly) >= 3 and polygon_area(poly) > 1e-12:
        signs = set()
        for i in range(len(poly)):
            a, b = poly[i], poly[(i + 1) % len(poly)]
            c = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
            if abs(c) > tol * max(1.0, math.hypot(b[0] - a[0], b[1] - a[1])):
                signs.add(c > 0)
        return len(signs) <= 1
    # degenerate: distance to the segment through the extreme points
    a, b = min(poly), max(poly)
    ab = (b[0] - a[0], b[1] - a[1])
    L2 = ab[0] ** 2 + ab[1] ** 2
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / L2))
    return math.hypot(a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]) <= 1e-6


class SceneDrawingTest(unittest.TestCase):
    def test_clip_to_slab_against_dense_samples(self):
        rng = random.Random(11)
        n = 60
        for case in range(300):
            tri = [[rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 3)] for _ in range(3)]
            if case % 5 == 0:  # vertical: its projection is a segment
                s_ = rng.uniform(-1, 2)
                tri[2][0] = tri[0][0] + s_ * (tri[1][0] - tri[0][0])
                tri[2][1] = tri[0][1] + s_ * (tri[1][1] - tri[0][1])
            z_lo = rng.uniform(-0.5, 2)
            z_hi = z_lo + rng.uniform(0, 1.5)
            poly = scene_drawing.clip_to_slab(tri, z_lo, z_hi)
            inside = total = 0
            for i in range(n + 1):
                for j in range(n + 1 - i):
                    u, v = i / n, j / n
                    w = 1 - u - v
                    p = [u * tri[0][k] + v * tri[1][k] + w * tri[2][k] for k in range(3)]
                    total += 1
                    if z_lo <= p[2] <= z_hi:
                        inside += 1
                        self.assertTrue(poly and in_convex(poly, p[:2], 1e-7), (case, p, poly))
            if not poly:
                self.assertEqual(inside, 0, case)
                continue
            for q in poly:  # every vertex lies on the triangle's projection
                self.assertTrue(in_convex([t[:2] for t in tri], q, 1e-7), (case, q))
            proj = polygon_area([t[:2] for t in tri])
            if case % 5 and proj > 0.05 and inside > 200:
                # area share of the slab part: the grid's share, to the grid's resolution
                self.assertAlmostEqual(polygon_area(poly) / proj, inside / total, delta=0.06, msg=case)

    def test_footprints_near_and_far(self):
        mesh = box_mesh([(2, 3, 0, 3, 5, 4), (6, -2, 2.6, 7, 2, 3.2), (40, 0, 0, 41, 1, 1)])
        near, far = scene_drawing.mesh_footprints(mesh, (0, -5), (20, 6), 0.5, 2.5)
        self.assertEqual(len(far), 24)   # the third box is outside the window
        self.assertEqual(len(near), 8)  # the first box's 4 walls (2 triangles each) cut to the band; not its
        #                                  bottom (z = 0) and top (z = 4), nor the lintel (z 2.6 .. 3.2)
        # Every near polygon belongs to the first box (the lintel is above the band).
        for poly in near:
            self.assertTrue(all(2 - 1e-9 <= x <= 3 + 1e-9 and 3 - 1e-9 <= y <= 5 + 1e-9 for x, y in poly))


    def test_solid_mask_is_the_inside_of_the_boxes(self):
        boxes = [(2.03, 3.01, 0, 3.02, 5.04, 4), (6.01, -2.02, 2.6, 7.03, 2.04, 3.2), (10.02, 0.01, -1, 10.61, 0.52, 0.7)]
        mesh = box_mesh(boxes)
        for z in (0.5, 1.5, 2.9):
            xs, ys, mask = scene_drawing.solid_mask(mesh, (0, -5), (20, 6), z, res=0.1)
            X, Y = np.meshgrid(xs, ys)
            expected = np.zeros_like(mask)
            for x0, y0, z0, x1, y1, z1 in boxes:
                expected |= (X > x0) & (X < x1) & (Y > y0) & (Y < y1) & (z0 < z < z1)
            np.testing.assert_array_equal(mask, expected, err_msg="z = %g" % z)
            self.assertTrue(expected.any())
        # An open surface (solid 0) bounds nothing; an inside-out box (-1) counts as a solid too.
        mesh["solid"] = [0] * len(mesh["triangles"])
        self.assertFalse(scene_drawing.solid_mask(mesh, (0, -5), (20, 6), 1.5)[2].any())
        flipped = box_mesh(boxes[:1])
        flipped["triangles"] = [[t[0], t[2], t[1]] for t in flipped["triangles"]]
        flipped["solid"] = [-1] * len(flipped["triangles"])
        self.assertTrue(scene_drawing.solid_mask(flipped, (0, -5), (20, 6), 1.5)[2].any())


class PlotFlightTest(unittest.TestCase):
    def test_draws_a_mesh_scene_flight(self):
        frames = [{"t_s": 0.1 * k, "p_WB_est": [0.5 * k, 0, 1.5], "v_WB_est": [1, 0, 0],
                   "p_WB_true": [0.5 * k, 0.01, 1.5], "planned": k % 3 == 0, "candidates_sampled": 100 + k,
                   "candidates_better": k % 2} for k in range(30)]
        doc = {"provenance": {"git_commit": "abc", "command": "fly"},
               "scene": {"family": "mesh", "seed": 1}, "variant": {"name": "paper", "v_max_mps": 3.0},
               "episode": {"frames": frames, "end": "timeout", "end_time_s": 3.0},
               "forest": {"cones": [], "spheres": [], "area_min": [-5, -8], "area_max": [35, 8],
                          "start": [0, 0, 1.5], "goal": [30, 0, 1.5],
                          "mesh": box_mesh([(10, -6, 0, 10.4, -2, 4), (20, -3, 2.6, 20.4, 3, 3.2)])}}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "episode.json")
            with open(path, "w") as f:
                json.dump(doc, f)
            subprocess.run(["/usr/bin/python3", os.path.join(HERE, "plot_flight.py"), path], check=True,
                           capture_output=True, timeout=120)
            self.assertGreater(os.path.getsize(os.path.join(tmp, "fig8_path.png")), 5000)


if __name__ == "__main__":
    unittest.main()
