#!/usr/bin/env python3
"""make bench-cycle: the pick cycle's time per phase and every planned segment's duration
against its time-optimal lower bound.

The grasps are the successful grasp poses of the committed experiment
(results/reports/experiment/trials.csv). cycle_bench (C++, the controller's own planner and
sim backend) plans and runs each pick and writes the segments' joint paths; here TOPP-RA
parameterizes the same path (the natural cubic spline through the same knots) under the
same joint velocity / acceleration limits and TCP speed limits (slow section included), but
without a jerk limit, so its duration is a lower bound of any jerk-limited profile.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint

PHASES = ["approach", "push", "seal", "lift", "carry", "release", "return"]


def read_grasps(trials_csv, count):
    """Every `step`-th successful grasp of the experiment (deterministic), as x y z qx qy qz qw."""
    with open(trials_csv) as f:
        rows = [r for r in csv.DictReader(f) if r["success"] == "True"]
    step = max(1, len(rows) // count)
    picked = rows[::step][:count]
    return [[float(r[k]) for k in ("x", "y", "z", "qx", "qy", "qz", "qw")] for r in picked]


def lower_bound(seg, limits, gridpoints=400):
    """TOPP-RA duration of the segment's path under the velocity / acceleration limits and,
    on a line, the TCP speed and acceleration (a 7th path coordinate: the TCP's distance
    along the line, s * length, whose speed limit is the slow speed in the slow section)."""
    knots = np.array(seg["path"], dtype=float)
    ss = np.linspace(0.0, 1.0, len(knots))
    vmax = np.array(limits["max_velocity"], dtype=float)
    amax = np.array(limits["max_acceleration"], dtype=float)
    if seg["cartesian"]:
        length = seg["length"]
        knots = np.hstack([knots, (ss * length)[:, None]])
        amax = np.append(amax, limits["max_tcp_acceleration"])
        slow = seg["slow_length"] / length
        fast_v, slow_v = limits["max_tcp_speed"], min(seg["slow_speed"], limits["max_tcp_speed"])

        def vlim(s):
            near_bag = (s >= 1.0 - slow) if seg["slow_at_end"] else (s <= slow)
            v = np.append(vmax, slow_v if (slow > 0 and near_bag) else fast_v)
            return np.vstack([-v, v]).T.astype(float)

        vel = constraint.JointVelocityConstraintVarying(vlim)
    else:
        vel = constraint.JointVelocityConstraint(vmax)
    path = toppra.SplineInterpolator(ss, knots, bc_type="natural")
    acc = constraint.JointAccelerationConstraint(amax)
    inst = algo.TOPPRA([vel, acc], path, gridpoints=np.linspace(0, 1, gridpoints), parametrizer="ParametrizeConstAccel")
    traj = inst.compute_trajectory(0.0, 0.0)
    if traj is None:
        raise RuntimeError("TOPP-RA found no parameterization for segment " + seg["name"])
    return float(traj.duration)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycle-bench", required=True, help="the built cycle_bench binary")
    ap.add_argument("--trials", required=True, help="results/reports/experiment/trials.csv")
    ap.add_argument("--count", type=int, default=100, help="grasps to bench")
    ap.add_argument("--out", required=True, help="markdown report")
    ap.add_argument("--work", required=True, help="folder for the grasp list and cycle_bench's JSON")
    ap.add_argument("--config", help="controller YAML (default: the package's config/controller.yaml)")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    grasp_file = os.path.join(args.work, "grasps.txt")
    with open(grasp_file, "w") as f:
        for g in read_grasps(args.trials, args.count):
            f.write(" ".join(repr(v) for v in g) + "\n")
    json_file = os.path.join(args.work, "cycle.json")
    cmd = [args.cycle_bench, "--grasps", grasp_file, "--json", json_file]
    subprocess.run(cmd + (["--config", args.config] if args.config else []), check=True)
    with open(json_file) as f:
        data = json.load(f)
    write_report(data, args)


def is_move(seg):
    """False for a resting segment (the arm is already at its goal, e.g. home after a place
    at the home pose): it moves nothing and has no lower bound to compare with."""
    knots = np.array(seg["path"], dtype=float)
    return float(np.abs(knots - knots[0]).max()) > 1e-9


def segment_rows(data):
    """Per segment name: (duration, lower bound) over every planned grasp that moves, and
    per name how many planned grasps it did not move in."""
    rows, resting = {}, {}
    for g in data["grasps"]:
        if "segments" not in g:
            continue
        for seg in g["segments"]:
            if not is_move(seg):
                resting[seg["name"]] = resting.get(seg["name"], 0) + 1
                continue
            lb = lower_bound(seg, data["limits"])
            rows.setdefault(seg["name"], []).append((seg["duration"], lb))
    return rows, resting


def fmt_q(values, q):
    return "%.3f" % float(np.percentile(values, q))


def write_report(data, args):
    planned = [g for g in data["grasps"] if "segments" in g]
    ok = [g for g in planned if g["ok"]]
    cycles = [g["cycle"] for g in ok]
    seg, resting = segment_rows(data)
    lim = data["limits"]
    lines = ["# make bench-cycle: pick cycle time and time-optimal lower bounds", "",
             "Written by `make bench-cycle`.", "",
             "- grasps: %d successful grasp poses of `results/reports/experiment/trials.csv`; planned %d, picked %d "
             "(sim backend, an oracle that seals at 52 kPa)" % (len(data["grasps"]), len(planned), len(ok)),
             "- limits: joint velocity %s rad/s, acceleration %s rad/s^2, jerk %s rad/s^3; TCP %s m/s, %s m/s^2; "
             "near the bag %s m/s" % (lim["max_velocity"][0], lim["max_acceleration"][0], lim["max_jerk"][0],
                                      lim["max_tcp_speed"], lim["max_tcp_acceleration"], planned[0]["segments"][1]["slow_speed"]),
             "- pick cycle (simulated s): median %s, p10 %s, p90 %s, max %s" % (
                 fmt_q(cycles, 50), fmt_q(cycles, 10), fmt_q(cycles, 90), "%.3f" % max(cycles)), "",
             "## Phases (simulated s)", "", "| phase | median | p90 | max |", "|---|---:|---:|---:|"]
    for p in PHASES:
        v = [g["phases"][p] for g in ok]
        lines.append("| %s | %s | %s | %.3f |" % (p, fmt_q(v, 50), fmt_q(v, 90), max(v)))
    scales = sorted({g.get("carry_speed_scale") for g in ok})
    lines += ["", "seal: vacuum on until the lift starts (the pressure's first-order rise, "
              "`sim.vacuum_rise_time_constant`, to the seal threshold); release: vacuum off until the arm leaves "
              "(the pressure's decay, `sim.vacuum_decay_time_constant`, below `pick.release_pressure`). Carry: "
              "the speed scale the hold check chose for a bag of unknown mass (`hold.max_bag_mass`): "
              + ", ".join("%g" % k for k in scales) + ". approach: the joint move to the "
              "pre-grasp pose and the line's fast section; push: its slow section (the last "
              "`pick.contact_slow_distance` + `pick.push_depth`).", "",
              "## Segments against TOPP-RA (same path and limits, no jerk limit)", "",
              "| segment | median s | median bound s | ratio median | ratio max |", "|---|---:|---:|---:|---:|"]
    worst = 0.0
    for name, vals in seg.items():
        d = [a for a, _ in vals]
        b = [lb for _, lb in vals]
        r = [a / lb for a, lb in vals]
        worst = max(worst, max(r))
        lines.append("| %s | %s | %s | %.3f | %.3f |" % (name, fmt_q(d, 50), fmt_q(b, 50), float(np.median(r)), max(r)))
    for name, n in sorted(resting.items()):
        lines.append("| %s | no move in %d of %d picks (the arm is already there) | | | |" % (name, n, len(planned)))
    lines += ["", "Every segment that moves within %.3fx of its lower bound (goal: 1.2x); retreat runs only after a "
              "failed seal." % worst, ""]
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
