#!/usr/bin/env python3
"""make bench: every package's benchmark in one run, reports under results/bench/.

Each entry runs in sequence on the same machine state so ratios printed by one entry
compare like with like; medians come from the entry itself.
"""
import argparse
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DEVEL = Path(os.environ.get("CATKIN_DEVEL", REPO / "catkin_ws" / "devel"))
OUT = REPO / "results" / "bench"
SRC = REPO / "catkin_ws" / "src"


def sim_frames():
    """bag_sim frames of the experiment's scenes for the perception benchmark, written by
    bag_experiment (perception's benchmark only takes cloud paths); their paths."""
    listing = subprocess.run([sys.executable, str(SRC / "bag_experiment/scripts/bench_frames"),
                              "--out", str(OUT / "sim_frames")], check=True, stdout=subprocess.PIPE, text=True).stdout
    return listing.splitlines()


def benches(only=""):
    """(title, command) of every entry whose title contains `only`."""
    perception = "perception: C++ core vs Open3D, per stage"
    if only in perception:  # (its frames are written only when it runs)
        yield (perception, [sys.executable, str(SRC / "bag_perception/scripts/bench_perception.py"),
                            "--bench-bin", str(DEVEL / "lib/bag_perception/pipeline_bench"), "--out", str(OUT),
                            "--clouds", *sim_frames()])
    ik_bench = DEVEL / "lib/ur5_suction_control/ik_bench"
    if ik_bench.exists():
        yield ("ur5_suction_control: IK solve rate and time vs plain KDL",
               [str(ik_bench), "--n", "10000", "--seed", "1", "--json", str(OUT / "ik.json")])
    detector_test = os.environ.get("DETECTOR_TEST", "")
    if detector_test:
        yield ("bag_detector_py: latency per stage and test mAP",
               ["rosrun", "bag_detector_py", "bench", "--test", detector_test, "--threads", "1",
                "--json", str(OUT / "detector.json")])
    yield ("bag_calibration: hand-eye accuracy vs the true transform, 10 runs x 20 poses",
           [sys.executable, str(SRC / "bag_calibration/scripts/bench_handeye.py"), "--runs", "10", "--poses", "20",
            "--json", str(OUT / "handeye.json"), "--report", str(REPO / "results/reports/bench/handeye.md")])
    yield ("bag_experiment: offline sweep (48-scene ensemble) on 1 vs 2 local Dask workers",
           [sys.executable, str(SRC / "bag_experiment/scripts/bench_sweep"), "--scenes", "48", "--rounds", "2",
            "--report", str(REPO / "results/reports/bench/sweep.md")])
    render = SRC / "bag_sim/scripts/bench_render.py"
    if render.exists():
        yield ("bag_sim: 848x480 noisy scene render", [sys.executable, str(render)])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", default="", help="run only the entries whose title contains this (make bench BENCH=...)")
    only = ap.parse_args().only
    OUT.mkdir(parents=True, exist_ok=True)
    failed = []
    for title, cmd in benches(only):
        if only not in title:
            continue
        print(f"\n=== {title}\n$ {' '.join(cmd)}", flush=True)
        if subprocess.run(cmd).returncode != 0:
            failed.append(title)
    if failed:
        sys.exit("bench failed: " + "; ".join(failed))


if __name__ == "__main__":
    main()
