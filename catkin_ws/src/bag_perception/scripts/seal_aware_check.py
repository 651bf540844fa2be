#!/usr/bin/env python3
"""Offline check of seal_aware on the experiment's scenes, without ROS.

Not the experiment (that is `make experiment`, through the real nodes). For each scene
of `make experiment`'s grid (repeat 0 unless --repeat) it renders the D435 frame(s) with
bag_sim, runs grasp_cli (seal_aware, keep 1.0; with --frames N > 1 the N frames are
fused), moves the ranked candidates into base_link and asks bag_sim's oracle about the
first --attempts of them in order, as the controller's seal feedback would (a candidate
that seals ends the pick, whether the hold then succeeds or not). It also compares the
predicted seal terms of every checked candidate with the oracle's numbers on the true
mesh: how well the rim projection predicts what the cup meets.

  seal_aware_check.py --grasp-cli PATH [--size small|big|all] [--frames 5] [--attempts 3]
                      [--every 1] [--set name=value ...] [--out trials.jsonl]
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
for pkg in ("bag_sim", "bag_experiment"):
    try:
        __import__(pkg)
    except ImportError:  # source checkout without the devel space
        sys.path.insert(0, os.path.join(HERE, "../..", pkg, "src"))
from bag_experiment.grid import check_purpose, paper_grid, scene_spec  # noqa: E402
from bag_sim.camera import d435, render  # noqa: E402
from bag_sim.io import write_pcd  # noqa: E402
from bag_sim.judge import SEAL_CAUSES, judge  # noqa: E402
from bag_sim.scene import build_scene  # noqa: E402



def perceive(cli, paths, overrides):
    cmd = [cli, "--strategy", "seal_aware", "--set", "keep_nearest_fraction=1.0", "--candidates"]
    for kv in overrides:
        cmd += ["--set", kv]
    proc = subprocess.run(cmd + paths, capture_output=True, text=True)
    try:
        return json.loads(proc.stdout)
    except ValueError:
        return {"error": "grasp_cli exit %d: %s" % (proc.returncode, proc.stderr.strip()[:120])}


def pick(scene, cam, out, attempts, seed):
    """The controller's seal feedback over the ranked list: (result, attempts used, checks)."""
    R, t = cam.T_base_opt[:3, :3], cam.T_base_opt[:3, 3]
    checks, result = [], None
    for k, (c, terms) in enumerate(list(zip(out["candidates"], out["seal_aware"]))[:attempts]):
        p = R @ np.array(c["position"]) + t
        n = R @ np.array(c["normal"])
        result = judge(scene, p, -n, push_depth=0.01, seed=(seed, k)).ring
        checks.append((terms, result))
        if result.cause not in SEAL_CAUSES:
            break
    return result, checks


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grasp-cli", required=True)
    ap.add_argument("--size", default="all", choices=("small", "big", "all"))
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--attempts", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--every", type=int, default=1, help="every n-th scene of the grid")
    ap.add_argument("--random-only", action="store_true", help="only the random tilts on stones")
    ap.add_argument("--tilt", type=float, help="only the platform scenes of this tilt (deg)")
    ap.add_argument("--set", action="append", default=[], help="grasp_cli parameter override")
    ap.add_argument("--out", help="one JSON line per scene")
    a = ap.parse_args()
    cam = d435(848, 480)
    # dev seeds only: this is a tuning tool, and tuning never sees the report scenes
    trials = [t for t in check_purpose(paper_grid(0, a.repeat), "dev") if a.size in ("all", t.size) and (not a.random_only or t.random)
              and (a.tilt is None or (not t.random and t.tilt_deg == a.tilt))][:: a.every]
    tmp = tempfile.mkdtemp(prefix="seal_check_")
    log = open(a.out, "w") if a.out else None
    ok = collections.Counter()
    n = collections.Counter()
    causes = collections.Counter()
    errors = collections.defaultdict(list)
    for trial in trials:
        scene = build_scene(scene_spec(trial))
        paths = []
        for i in range(a.frames):
            frame = render(scene, cam, seed=trial.seed if i == 0 else trial.seed * 1000 + i)
            paths.append(os.path.join(tmp, "f%d.pcd" % i))
            write_pcd(paths[-1], frame.points, frame.rgb)
        out = perceive(a.grasp_cli, paths, a.set)
        cell = (trial.size, "random" if trial.random else "%d deg" % trial.tilt_deg)
        n[cell] += 1
        if "error" in out:
            causes[out["error"]] += 1
            print(trial.scene_id, "perception:", out["error"], flush=True)
            continue
        result, checks = pick(scene, cam, out, a.attempts, trial.seed)
        ok[cell] += bool(result.success)
        causes[result.cause or "ok"] += 1
        for terms, r in checks:
            if "rim_deviation" in r.numbers:
                errors["rim deviation (mm)"].append(1e3 * (terms["rim_max_deviation"] - r.numbers["rim_deviation"]))
                errors["interior rise (mm)"].append(1e3 * (terms["interior_rise"] - r.numbers["interior_rise"]))
                errors["perimeter stretch (%)"].append(100 * (terms["perimeter_stretch"] - r.numbers["perimeter_stretch"]))
        print(trial.scene_id, result.cause or "ok", "after %d contact(s)" % len(checks), flush=True)
        if log:
            log.write(json.dumps(dict(scene=trial.scene_id, cause=result.cause, success=result.success,
                                      checks=[dict(terms=t, cause=r.cause, oracle=r.numbers) for t, r in checks])) + "\n")
    total_ok, total = sum(ok.values()), sum(n.values())
    print("\nseal_aware, %d frame(s), %d attempt(s): %d/%d = %.1f %%" % (a.frames, a.attempts, total_ok, total,
                                                                         100.0 * total_ok / max(total, 1)))
    print("| cell | success |\n|---|---|")
    for cell in sorted(n):
        print("| %s %s | %d/%d |" % (cell[0], cell[1], ok[cell], n[cell]))
    print("causes:", dict(causes))
    print("predicted - oracle over every checked candidate (median, 90th percentile of |error|):")
    for key, e in errors.items():
        e = np.array(e)
        print("  %s: median %+.2f, |error| p90 %.2f (n = %d)" % (key, np.median(e), np.percentile(np.abs(e), 90), len(e)))


if __name__ == "__main__":
    main()
