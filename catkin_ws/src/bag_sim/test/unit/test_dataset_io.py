import copy
import json
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from bag_sim.camera import d435, render
from bag_sim.camera_pose import POSE_STREAM, optical_pose, sample_pose
from bag_sim.config import load_extrinsics, load_physics
from bag_sim.dataset import elevation_deg, image_camera, make_dataset, image_spec
from bag_sim.io import write_pcd, read_pcd, write_frame
from bag_sim.scene import make_scene, build_scene, BAG_COLOURS, WORKSPACE_CENTER


def test_dataset_voc_and_yolo_agree(tmp_path):
    out = str(tmp_path / "ds")
    idx = make_dataset(out, 8, seed=5, width=320, height=192, progress=False)
    assert len(idx) == 8
    assert open(os.path.join(out, "classes.txt")).read().split() == ["bag"]
    nboxes = 0
    for it in idx:
        name = it["image"][:-4]
        assert os.path.getsize(os.path.join(out, "images", it["image"])) > 1000
        root = ET.parse(os.path.join(out, "annotations", name + ".xml")).getroot()
        assert root.find("filename").text == it["image"]
        assert int(root.find("size/width").text) == 320 and int(root.find("size/height").text) == 192
        objs = root.findall("object")
        lines = open(os.path.join(out, "labels", name + ".txt")).read().split("\n")
        lines = [ln for ln in lines if ln]
        assert len(objs) == len(lines) == len(it["boxes"])
        for o, ln in zip(objs, lines):
            assert o.find("name").text == "bag"
            x0, y0, x1, y1 = [int(o.find("bndbox/" + k).text) for k in ("xmin", "ymin", "xmax", "ymax")]
            assert 0 <= x0 < x1 <= 320 and 0 <= y0 < y1 <= 192
            c, cx, cy, w, h = ln.split()
            assert c == "0"
            assert abs(float(cx) * 320 - (x0 + x1) / 2) < 0.01 and abs(float(w) * 320 - (x1 - x0)) < 0.01
            assert abs(float(cy) * 192 - (y0 + y1) / 2) < 0.01 and abs(float(h) * 192 - (y1 - y0)) < 0.01
            nboxes += 1
    assert nboxes >= 8
    meta = json.load(open(os.path.join(out, "index.json")))
    assert meta["count"] == 8 and len(meta["images"]) == 8


def test_dataset_specs_cover_sizes_colours_facing_locations_and_empty():
    sizes, colours, facing, locs, empty = set(), set(), set(), set(), 0
    for i in range(300):
        spec, _ = image_spec(0, i)
        locs.add(spec["location"])
        if not spec["bags"]:
            empty += 1
        for b in spec["bags"]:
            sizes.add(b["size"])
            colours.add(b["colour"])
            facing.add(b["facing"])
    assert sizes == {"small", "big"} and colours == set(BAG_COLOURS) and facing == {"up", "down"}
    assert len(locs) >= 6 and empty > 3


def test_pcd_organized_roundtrip(tmp_path):
    sc = make_scene(0, size="small")
    fr = render(sc, d435(), seed=0)
    p = str(tmp_path / "f.pcd")
    write_pcd(p, fr.points, fr.rgb)
    head = open(p, "rb").read(400).decode("ascii", "replace")
    assert "WIDTH 848\nHEIGHT 480\n" in head and "FIELDS x y z rgb" in head and "DATA binary" in head
    pts, rgb = read_pcd(p)
    assert pts.shape == (480, 848, 3)
    assert np.array_equal(np.isnan(pts), np.isnan(fr.points))
    ok = np.isfinite(pts)
    assert np.array_equal(pts[ok], fr.points[ok]) and np.array_equal(rgb, fr.rgb)
    import open3d as o3d  # an independent reader
    pc = o3d.io.read_point_cloud(p, remove_nan_points=False)
    assert len(pc.points) == 848 * 480
    # ascii variant on a crop
    pa = str(tmp_path / "a.pcd")
    write_pcd(pa, fr.points[:8, :10], fr.rgb[:8, :10], binary=False)
    pts2, rgb2 = read_pcd(pa)
    assert np.allclose(pts2, fr.points[:8, :10], equal_nan=True, atol=1e-6)


def test_write_frame_and_spec_rebuild(tmp_path):
    sc = make_scene(6, size="big", tilt_deg=10, orientation_deg=180)
    fr = render(sc, d435(), seed=0)
    base = write_frame(str(tmp_path), "s", sc, fr)
    for ext in (".pcd", "_color.png", "_depth.png", "_part.png", ".json"):
        assert os.path.exists(base + ext)
    truth = json.load(open(base + ".json"))
    sc2 = build_scene(truth["scene_spec"])
    assert np.array_equal(sc2.V, sc.V) and np.array_equal(sc2.F, sc.F)


def _camera_physics(**spans):
    """physics.yaml with its camera spans replaced by `spans` (the rest as declared)."""
    phys = copy.deepcopy(load_physics())
    phys["camera"].update(spans)
    return phys


def test_a_drawn_dataset_camera_is_camera_pose_sample_pose_on_the_images_stream():
    base = load_extrinsics()["T_base_opt"]
    for i in range(5):
        view, T, pose = image_camera(3, i, np.random.default_rng(0), base, 1.0)
        expected_rng = np.random.default_rng([3, i, POSE_STREAM])
        expected_rng.uniform()                                   # the drawn-or-not draw
        assert view == "drawn" and pose == sample_pose(expected_rng)
        assert np.array_equal(T, optical_pose(**pose))


def test_the_dataset_camera_follows_physics_yaml_spans_not_its_own():
    narrow = _camera_physics(elevation_deg=[55.0, 55.0], distance=[0.7, 0.7], yaw_deg=[200.0, 200.0], look_at_offset=0.0)
    base = load_extrinsics()["T_base_opt"]
    for i in range(4):
        view, T, pose = image_camera(9, i, np.random.default_rng(i), base, 1.0, physics=narrow)
        assert (pose["elevation_deg"], pose["distance"], pose["yaw_deg"]) == (55.0, 0.7, 200.0)
        assert elevation_deg(T) == pytest.approx(55.0, abs=1e-9)
        assert np.linalg.norm(T[:3, 3] - np.array(pose["look_at"])) == pytest.approx(0.7, abs=1e-9)
        assert pose["look_at"] == pytest.approx([WORKSPACE_CENTER[0], WORKSPACE_CENTER[1], 0.0])


def test_drawn_dataset_views_cover_the_declared_spans_and_near_vertical_ones_stay_steep():
    spans, base = load_physics()["camera"], load_extrinsics()["T_base_opt"]
    drawn = [image_camera(1, i, np.random.default_rng(i), base, 1.0)[2] for i in range(150)]
    for key in ("elevation_deg", "distance", "yaw_deg"):
        values = np.array([p[key] for p in drawn])
        lo, hi = spans[key]
        assert values.min() >= lo and values.max() <= hi and values.max() - values.min() > 0.8 * (hi - lo)
    steep = [elevation_deg(image_camera(1, i, np.random.default_rng(i), base, 0.0)[1]) for i in range(150)]
    assert min(steep) > 75.0 and min(p["elevation_deg"] for p in drawn) < 55.0


def test_the_drawn_fraction_changes_only_the_camera_of_the_drawn_images(tmp_path):
    mixed = make_dataset(str(tmp_path / "mixed"), 6, seed=21, width=160, height=96, progress=False, drawn_fraction=0.5)
    plain = make_dataset(str(tmp_path / "plain"), 6, seed=21, width=160, height=96, progress=False)
    views = [im["camera"]["view"] for im in mixed]
    assert set(views) == {"drawn", "near_vertical"}
    assert {im["camera"]["view"] for im in plain} == {"near_vertical"}
    for m, p in zip(mixed, plain):
        assert m["bags"] == p["bags"] and m["location"] == p["location"]
        if m["camera"]["view"] == "near_vertical":
            assert m["boxes"] == p["boxes"] and m["camera"] == p["camera"]
        else:
            assert m["camera"]["pose"]["elevation_deg"] == pytest.approx(m["camera"]["elevation_deg"], abs=1e-9)
    with pytest.raises(ValueError, match="drawn_fraction"):
        make_dataset(str(tmp_path / "bad"), 1, seed=21, progress=False, drawn_fraction=1.5)
