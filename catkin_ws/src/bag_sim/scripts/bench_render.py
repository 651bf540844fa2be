#!/usr/bin/env python3
"""Benchmark: median wall time of a full 848x480 noisy D435 frame (colour, depth, cloud,
ground truth) of a one-bag scene, after one warm-up frame. Prints one line per size."""
import argparse
import sys
import time

import numpy as np

from bag_sim.camera import d435, render
from bag_sim.scene import make_scene


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--width", type=int, default=848)
    ap.add_argument("--height", type=int, default=480)
    a = ap.parse_args(argv)
    cam = d435(a.width, a.height)
    render(make_scene(99), cam)  # warm-up: imports, caches
    for size, tilt in (("big", 0), ("small", 30)):
        cold, warm, build = [], [], []
        for i in range(a.repeats):
            t0 = time.perf_counter()
            sc = make_scene(i, size=size, tilt_deg=tilt)
            t1 = time.perf_counter()
            render(sc, cam, seed=i)       # full frame of a new scene: ray cast + shading + noise
            t2 = time.perf_counter()
            render(sc, cam, seed=i + 1)   # next frame of the same static scene: new noise only
            t3 = time.perf_counter()
            build.append(t1 - t0)
            cold.append(t2 - t1)
            warm.append(t3 - t2)
        print("%dx%d %s bag tilt %d: full noisy frame of a new scene median %.1f ms (min %.1f, max %.1f); "
              "next frame of the same scene %.1f ms; scene build %.1f ms; n=%d"
              % (a.width, a.height, size, tilt, 1e3 * np.median(cold), 1e3 * min(cold), 1e3 * max(cold),
                 1e3 * np.median(warm), 1e3 * np.median(build), a.repeats))


if __name__ == "__main__":
    sys.exit(main())
