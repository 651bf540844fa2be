#!/usr/bin/env python3
"""Quick sanity check of seal_aware against normal_error on bag_sim scenes (issue 7).

Not the experiment (that is `make experiment`): renders a few synthetic D435 frames with
bag_sim, runs grasp_cli on the written PCDs, and asks bag_sim's oracle about the best
candidate (and, for "+retry3", the first of the top 3 that seals, as the controller's
seal feedback would). With --frames N > 1 each scene is rendered N times with different
noise seeds and seal_aware also runs on the per-pixel median of the N frames.

  seal_aware_check.py --grasp-cli PATH --out DIR [--seeds 0 4] [--frames 1]
"""
import argparse
import collections
import json
import os
import subprocess
import sys

import numpy as np

try:
    import bag_sim  # noqa: F401
except ImportError:  # source checkout without bag_sim in the devel space
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../bag_sim/src"))
from bag_sim.camera import d435, render  # noqa: E402
from bag_sim.io import write_frame  # noqa: E402
from bag_sim.oracle import check_grasp  # noqa: E402
from bag_sim.scene import make_scene  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grasp-cli", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seeds", type=int, nargs=2, default=[0, 4])
    ap.add_argument("--frames", type=int, default=1)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cam = d435(848, 480)
    T = cam.T_base_opt
    runs = {"normal_error": ["--strategy", "normal_error"],
            "seal_aware": ["--strategy", "seal_aware", "--set", "keep_nearest_fraction=1.0"]}
    if a.frames > 1:
        runs["seal_aware+fusion%d" % a.frames] = runs["seal_aware"]
        runs["normal_error+fusion%d" % a.frames] = runs["normal_error"]
    ok = collections.defaultdict(list)
    causes = collections.defaultdict(collections.Counter)
    normal_err = collections.defaultdict(list)
    for seed in range(*a.seeds):
        for size in ("small", "big"):
            for tilt in (0, 30):
                ori = (0, 90, 180, 270)[seed % 4]
                scene = make_scene(seed, size=size, tilt_deg=tilt, orientation_deg=ori)
                name = "s%d_%s_t%02d_o%03d" % (seed, size, tilt, ori)
                paths, normals = [], None
                for k in range(a.frames):
                    frame = render(scene, cam, seed=1000 * seed + k)
                    write_frame(a.out, "%s_f%d" % (name, k), scene, frame)
                    paths.append(os.path.join(a.out, "%s_f%d.pcd" % (name, k)))
                    if k == 0:
                        normals, points = frame.normal, frame.points
                valid = np.isfinite(points[..., 2]) & np.isfinite(normals[..., 2])
                from scipy.spatial import cKDTree
                tree = cKDTree(points[valid])
                row = [name]
                for key, args in runs.items():
                    inputs = paths if "fusion" in key else paths[:1]
                    proc = subprocess.run([a.grasp_cli] + args + ["--candidates"] + inputs,
                                          capture_output=True, text=True)
                    try:
                        out = json.loads(proc.stdout)
                    except ValueError:
                        out = {"error": "grasp_cli exit %d: %s" % (proc.returncode, proc.stderr.strip()[:80])}
                    if "error" in out:
                        for k2 in (key, key + "+retry3"):
                            ok[k2].append(False)
                            causes[k2][out["error"]] += 1
                        row.append("%s:%s" % (key, out["error"]))
                        continue
                    first = final = None
                    for k, c in enumerate(out["candidates"][:3]):
                        p = T[:3, :3] @ np.array(c["position"]) + T[:3, 3]
                        n = T[:3, :3] @ np.array(c["normal"])
                        r = check_grasp(scene, p, -n, 0.01, 5.0, rng=0)
                        if k == 0:
                            first = r
                            n_true = normals[valid][tree.query(np.array(c["position"]))[1]]
                            normal_err[key].append(np.degrees(np.arccos(np.clip(np.dot(c["normal"], n_true), -1, 1))))
                        final = r
                        if r.sealed:
                            break
                    for k2, r in ((key, first), (key + "+retry3", final)):
                        ok[k2].append(bool(r.success))
                        causes[k2][r.cause or "ok"] += 1
                    row.append("%s:%s/%s" % (key, first.cause or "ok", final.cause or "ok"))
                print(" ".join(row), flush=True)
    print("\n| run | success | causes | median normal error (deg) |\n|---|---|---|---|")
    for key in ok:
        base = key.replace("+retry3", "")
        print("| %s | %d/%d | %s | %.1f |" % (key, sum(ok[key]), len(ok[key]), dict(causes[key]),
                                            np.median(normal_err[base])))


if __name__ == "__main__":
    main()
