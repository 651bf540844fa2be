#!/usr/bin/env python3
"""make bench-stream / make soak: the perception nodelets on a 30 Hz 848x480 stream.

bench: in one run, on the same bag_sim frames (rendered into results/ when missing),
  1. one_manager: CloudReplay + Preprocess (keep 0.25, and keep 1.0 as an extra output) + Grasp
     NE/ZE/ASCC/yolo_box/seal_aware + StreamTracer in one nodelet manager pinned to one
     core; the detector as its own process on the other core;
  2. deployed_<method>: each method alone (its Preprocess and Grasp; the detector for
     yolo_box) in one manager on one core, as a robot runs it;
  3. cross_process: the same as 1, with CloudReplay in its own process (the cloud serialized
     into the manager, as a camera driver outside it would);
  4. anchor: table removal + voxel grid + Euclidean clustering as pcl_ros' nodelets
     chained in one manager, and our Preprocess (keep 1.0: the same stages on the same
     points) in one manager, one after the other;
  then pipeline_bench on the same frames (the core alone, one core) for the ratio
  latency / core time. Writes results/bench/stream.{md,json}.
soak: one_manager for --frames frames with every process's RSS sampled each second;
  writes results/reports/soak/soak.{md,json}.

The bench's parts: stream_session (processes, the session description's nodelets),
stream_frames (the frames and their camera), stream_measure (CPU, RSS, the core alone),
stream_report (the reports).
"""
import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # the bench's modules beside it

from stream_frames import ensure_frames, replay_args  # noqa: E402
from stream_measure import conversion_times, core_times, proc_cpu_s, sample_until  # noqa: E402
from stream_report import write_bench_report, write_soak_report  # noqa: E402
from stream_session import (CONFIGURATIONS, DEPLOYED, GRASP, OTHER_CPU, Processes, detector_node,  # noqa: E402
                            load, load_nodes, perception_nodes, start_anchor_pcl_ros, start_common, uses_detector,
                            wait_for_subscriber)

REPO = Path(__file__).resolve().parents[4]


def run_config(name, args, out_dir, frames, warmup, rss_log=None):
    """One configuration for `frames` frames at args.rate; returns the tracer summary and
    the CPU seconds per published frame of each process."""
    ps = Processes(out_dir / "logs" / name)
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    report = out_dir / f"trace_{name}.json"
    report.unlink(missing_ok=True)
    replay = replay_args(args.frames_dir, args.rate, frames, whole_microsecond_stamps=name.startswith("anchor_"))
    preprocess_of = {}
    try:
        if name == "anchor_pcl_ros":
            start_anchor_pcl_ros(ps, report, warmup)
        elif name == "anchor_pcl_classes":
            start_common(ps, report, warmup, args.frames_dir)
            load(ps, "perception_manager", "bag_perception/PclReference", "pcl_reference")
        elif name == "anchor_ours":
            start_common(ps, report, warmup, args.frames_dir)
            load(ps, "perception_manager", "bag_perception/Preprocess", "preprocess", "_keep_nearest_fraction:=1.0")
        else:
            start_common(ps, report, warmup, args.frames_dir)
            nodes = perception_nodes(DEPLOYED.get(name))
            load_nodes(ps, nodes)
            preprocess_of = {n.name: n.preprocess for n in nodes if n.nodelet == GRASP and not n.camera_cloud}
        if uses_detector(name):
            ps.spawn("detector", list(detector_node().argv), cpu=OTHER_CPU)
            wait_for_subscriber("/camera/color/image_raw", "bag_detector")
        wait_for_subscriber("/perception_trace", "perception_manager", 60)
        if name == "cross_process":
            ps.spawn("replay", ["rosrun", "nodelet", "nodelet", "standalone", "bag_perception/CloudReplay",
                                "__name:=replay", *replay], cpu=OTHER_CPU)
        else:
            load(ps, "perception_manager", "bag_perception/CloudReplay", "replay", *replay)
        watched = [n for n in ("manager", "detector", "replay") if n in ps.pids()]
        published = lambda: json.loads(report.read_text())["published"] if report.exists() else 0  # noqa: E731
        deadline = time.monotonic() + 120
        while published() == 0 and time.monotonic() < deadline:  # loading, start delay, warm-up
            time.sleep(0.5)
        cpu0, n0, t0 = {n: proc_cpu_s(ps.pids()[n]) for n in watched}, published(), time.monotonic()
        sample_until(ps, watched, max(1.0, (frames - n0) / args.rate - 1.5 - (warmup if n0 == 0 else 0)), rss_log,
                     published)
        # A starved core makes the replay skip ticks: sample until it has published them all.
        last, deadline = -1, time.monotonic() + 600
        while published() != last and time.monotonic() < deadline:
            last = published()
            sample_until(ps, watched, 2.5, rss_log, published)
        cpu = {n: proc_cpu_s(ps.pids()[n]) - cpu0[n] for n in watched if n in ps.pids()}
        measured_frames = max(1, published() - n0)
        time.sleep(3.0)  # the last frames settle, the tracer writes
        dead = ps.dead()
        summary = json.loads(report.read_text())
    finally:
        ps.stop()
    # CPU over the frames the tracer counted while it was measured (its file is written each second).
    summary["process_cpu_ms_per_frame"] = {n: 1000.0 * c / measured_frames for n, c in cpu.items()}
    summary["process_cpu_share"] = {n: c / (measured_frames / args.rate) for n, c in cpu.items()}
    summary["dead"] = dead
    summary["preprocess_of"] = preprocess_of
    summary["started"] = started
    summary["load_average"] = os.getloadavg()
    return summary



def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=("bench", "soak"))
    ap.add_argument("--out", type=Path, default=REPO / "results/bench")
    ap.add_argument("--report-dir", type=Path, default=REPO / "results/reports/soak")
    ap.add_argument("--frames-dir", type=Path, default=REPO / "results/bench/stream_frames")
    ap.add_argument("--pipeline-bench", default="")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--warmup", type=float, default=3.0)
    ap.add_argument("--rate", type=float, default=30.0)
    ap.add_argument("--frames", type=int, default=10000, help="soak: frames to publish")
    ap.add_argument("--width", type=int, default=848)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--only", nargs="*", default=None, help="bench: run only these configurations")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    ensure_frames(args.frames_dir, args.width, args.height)
    if args.mode == "soak":
        rss = []
        summary = run_config("soak", args, args.out, args.frames, 0.0, rss)
        write_soak_report(args.report_dir, summary, rss, args)
        return
    frames = int(round(args.rate * (args.duration + args.warmup)))
    results, core = {}, {}
    previous = args.out / "stream.json"
    if args.only and previous.exists():  # re-run some configurations into the last report
        old = json.loads(previous.read_text())
        results, core = old["results"], old["core_ms"]
    for name in args.only or CONFIGURATIONS:
        print(f"=== {name}", flush=True)
        results[name] = run_config(name, args, args.out, frames, args.warmup)
    if args.pipeline_bench:
        core = core_times(args, args.out)
        core["conversion"] = conversion_times(args)
    if any(n not in results for n in CONFIGURATIONS):
        print(json.dumps(results, indent=1))
        return
    write_bench_report(args.out, results, core, args)


if __name__ == "__main__":
    sys.exit(main())
