#!/usr/bin/env python3
"""make demo: the main job on built-in defaults.

1. Pick and place, end to end: a handful of bag_sim scenes (small and big bag, several
   tilts) are written as rosbags, the system is started as a plain rosrun session
   (roscore, nodelets, detector, controller on the sim backend, oracle), each bag is
   replayed with `rosbag play` and picked with every strategy. Writes results/demo/
   report.md, one PNG per pick and trials.csv, and prints the summary table.
2. Perception on real sensor data: for each capture in $BAGPICK_REAL_DATA, grasp_cli
   (the same core the nodelets run) with normal_error, z_error and ascc, and yolo_box
   with a box drawn around the chosen cluster's pixels (the captures show a mug and
   cartons, not bags, so the bag detector does not apply; the box stands in for one).
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "results" / "demo"
# (size, tilt deg, orientation deg, seed): both sizes, flat to steep.
DEMO_SCENES = [("small", 0, 0, 11), ("big", 10, 90, 12), ("small", 20, 180, 13), ("big", 30, 270, 14)]


def pick_and_place_demo():
    bags = OUT / "bags"
    bags.mkdir(parents=True, exist_ok=True)
    for size, tilt, orientation, seed in DEMO_SCENES:
        path = bags / f"{size}_t{tilt:02d}_o{orientation:03d}.bag"
        if not path.exists():
            subprocess.run(["rosrun", "bag_sim", "write_rosbag", "--out", str(path), "--size", size, "--tilt",
                            str(tilt), "--orientation", str(orientation), "--seed", str(seed), "--frames", "2"],
                           check=True)
    subprocess.run(["rosrun", "bag_experiment", "run_session", "demo", "--bags", str(bags), "--out", str(OUT)],
                   check=True)


def grasp_cli(*args):
    proc = subprocess.run(["rosrun", "bag_perception", "grasp_cli", *args], capture_output=True, text=True)
    if proc.returncode not in (0, 1):
        sys.exit(f"grasp_cli failed: {proc.stderr}")
    return json.loads(proc.stdout)


def cluster_box(capture, bag_pcd):
    """Pixel box of the organized points within 5 mm of the cluster's voxel centroids."""
    organized = np.asarray(o3d.io.read_point_cloud(str(capture), remove_nan_points=False).points)
    bag = np.asarray(o3d.io.read_point_cloud(str(bag_pcd)).points)
    valid = np.isfinite(organized).all(axis=1)
    dist, _ = cKDTree(bag).query(np.where(valid[:, None], organized, 1e6), distance_upper_bound=0.005)
    rows, cols = np.divmod(np.flatnonzero(np.isfinite(dist)), 640)
    return f"{cols.min()},{rows.min()},{cols.max()},{rows.max()}"


def describe(result):
    if "error" in result:
        return f"no grasp ({result['error']}: {result['message']})"
    g = result["grasp"]
    p, n, q = g["position"], g["normal"], g["quaternion_eq6"]
    return (f"p = ({p[0]:+.3f}, {p[1]:+.3f}, {p[2]:+.3f}) m  n = ({n[0]:+.2f}, {n[1]:+.2f}, {n[2]:+.2f})  "
            f"q_eq6 = (w {q['w']:+.3f}, x {q['x']:+.3f}, y {q['y']:+.3f}, z {q['z']:+.3f})  "
            f"score {g['score']:.4f}  k {g['neighbours']}  {sum(result['timings_ms'].values()):.1f} ms")


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    pick_and_place_demo()
    real_capture_demo()


def real_capture_demo():
    data = Path(os.environ.get("BAGPICK_REAL_DATA", REPO.parent / "shared" / "data" / "real"))
    captures = sorted(data.glob("*.pcd"))
    if not captures:
        # A user's clone has no ../shared beside it: the pick-and-place part above is the
        # main job, the real captures are an extra that ships beside the project.
        print(f"\ndemo: left out the real-capture step: no *.pcd in {data}. To run it, point "
              f"BAGPICK_REAL_DATA at a folder of organized PCD captures (e.g. PCL's test data) and "
              f"run `make demo` again.")
        return
    report, lines = {}, ["# make demo: grasp poses on the real captures (camera frame)", ""]
    for capture in captures:
        print(f"\n{capture.name}")
        lines += [f"## {capture.name}", "", "| strategy | grasp |", "|---|---|"]
        bag_pcd = OUT / f"{capture.stem}_bag.pcd"
        report[capture.name] = {}
        for strategy in ("normal_error", "z_error", "ascc", "yolo_box"):
            if strategy == "yolo_box":
                box = cluster_box(capture, bag_pcd)
                result = grasp_cli("--strategy", strategy, "--box", box, str(capture))
                result["box"] = box
            else:
                result = grasp_cli("--strategy", strategy, "--save-bag", str(bag_pcd), str(capture))
            report[capture.name][strategy] = result
            text = describe(result)
            print(f"  {strategy:13s} {text}")
            lines.append(f"| {strategy} | {text} |")
        lines.append("")
    (OUT / "grasps.json").write_text(json.dumps(report, indent=2))
    (OUT / "real_captures.md").write_text("\n".join(lines))
    print(f"\nwrote {OUT / 'real_captures.md'} and grasps.json")


if __name__ == "__main__":
    main()
