import json
import os
import xml.etree.ElementTree as ET

import numpy as np

from bag_sim.camera import d435, render
from bag_sim.dataset import make_dataset, image_spec
from bag_sim.io import write_pcd, read_pcd, write_frame
from bag_sim.scene import make_scene, build_scene, BAG_COLOURS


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
