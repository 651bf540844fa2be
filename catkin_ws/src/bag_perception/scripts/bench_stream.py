#!/usr/bin/env python3
"""make bench-stream / make soak: the perception nodelets on a 30 Hz 848x480 stream.

bench: in one run, on the same bag_sim frames (rendered into results/ when missing),
  1. one_manager: CloudReplay + Preprocess (keep 0.25) + Preprocess (keep 1.0) + Grasp
     NE/ZE/ASCC/yolo_box/seal_aware + StreamTracer in one nodelet manager pinned to one
     core; the detector as its own process on the other core;
  2. cross_process: the same, with CloudReplay in its own process (the cloud serialized
     into the manager, as a camera driver outside it would);
  3. anchor: table removal + voxel grid + Euclidean clustering as pcl_ros' nodelets
     chained in one manager, and our Preprocess (keep 1.0: the same stages on the same
     points) in one manager, one after the other;
  then pipeline_bench on the same frames (the core alone, one core) for the ratio
  latency / core time. Writes results/bench/stream.{md,json}.
soak: one_manager for --frames frames with every process's RSS sampled each second;
  writes results/reports/soak/soak.{md,json}.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[4]
STRATEGIES = [("NE", "grasp_ne", "normal_error", "preprocess"), ("ZE", "grasp_ze", "z_error", "preprocess"),
              ("ASCC", "grasp_ascc", "ascc", "preprocess"), ("YG", "grasp_yg", "yolo_box", None),
              ("SA", "grasp_sa", "seal_aware", "preprocess_all")]
SCENES = [(size, tilt, orient) for size in ("small", "big") for tilt in (0, 30) for orient in (0, 90)]
PCL_ROS_LIBS = ("filters", "segmentation")
MANAGER_CPU, OTHER_CPU = "1", "0"


# ---------------------------------------------------------------- frames
def ensure_frames(frames_dir, width, height):
    """bag_sim D435 frames (PCD + colour PNG + JSON) of SCENES; reused when present."""
    frames_dir.mkdir(parents=True, exist_ok=True)
    if len(list(frames_dir.glob("*_color.png"))) >= len(SCENES):
        return
    from bag_sim.camera import d435, render
    from bag_sim.io import write_frame
    from bag_sim.progress import progress
    from bag_sim.scene import make_scene
    cam = d435(width, height)
    for k, (size, tilt, orient) in enumerate(progress(SCENES, desc="bag_sim frames", unit="frame")):
        scene = make_scene(100 + k, size=size, tilt_deg=tilt, orientation_deg=orient)
        write_frame(str(frames_dir), f"{size}_t{tilt:02d}_o{orient:03d}", scene, render(scene, cam, seed=100 + k))


# ---------------------------------------------------------------- processes
def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Processes:
    """roscore plus niced rosrun processes; every one stopped by its own id at the end."""

    def __init__(self, log_dir):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.procs = {}

    def spawn(self, name, argv, cpu=None, env=None):
        prefix = ["nice", "-n", "19"] + (["taskset", "-c", cpu] if cpu else [])
        log = open(self.log_dir / f"{name}.log", "w")
        proc = subprocess.Popen(prefix + argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                                env=env or os.environ)
        self.procs[name] = (proc, log)
        return proc

    def start_master(self):
        port = free_port()
        os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
        os.environ["ROS_HOME"] = str(self.log_dir)
        self.spawn("roscore", ["roscore", "-p", str(port)])
        import rosgraph
        deadline = time.monotonic() + 30
        while not rosgraph.is_master_online():
            if time.monotonic() > deadline:
                raise RuntimeError("roscore did not come up")
            time.sleep(0.2)

    def pids(self):
        return {name: p.pid for name, (p, _) in self.procs.items() if p.poll() is None}

    def dead(self):
        return [name for name, (p, _) in self.procs.items() if p.poll() is not None and name != "load"]

    def stop(self):
        for name, (proc, log) in reversed(list(self.procs.items())):
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
        deadline = time.monotonic() + 10
        for name, (proc, log) in self.procs.items():
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
            log.close()
        self.procs = {}


def load(ps, manager, ntype, name, *args):
    """`rosrun nodelet nodelet load` (the loader process stays alive with its nodelet)."""
    return ps.spawn(f"load_{name}", ["rosrun", "nodelet", "nodelet", "load", ntype, manager, f"__name:={name}", *args])


def wait_for_subscriber(topic, node_substring, timeout=120.0):
    """Waits until a node whose name contains node_substring subscribes to topic."""
    import rosgraph
    master = rosgraph.Master("/bench_stream")
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        _, subs, _ = master.getSystemState()
        for t, nodes in subs:
            if t == topic and any(node_substring in n for n in nodes):
                return
        time.sleep(0.5)
    raise RuntimeError(f"no {node_substring} subscribed to {topic} within {timeout} s")


def pcl_ros_env():
    """Debian's pcl_ros plugin XML names `lib/libpcl_ros_*`, resolved against catkin
    prefixes, but the libraries live in /usr/lib/<triplet>/: a prefix holding links to
    them lets pluginlib find them (without it every pcl/* nodelet fails to load)."""
    prefix = Path(tempfile.mkdtemp(prefix="pcl_ros_prefix_"))
    (prefix / "lib").mkdir()
    (prefix / ".catkin").touch()
    for lib in PCL_ROS_LIBS:
        (prefix / "lib" / f"libpcl_ros_{lib}.so").symlink_to(f"/usr/lib/x86_64-linux-gnu/libpcl_ros_{lib}.so")
    env = dict(os.environ)
    env["CMAKE_PREFIX_PATH"] = f"{prefix}:{env.get('CMAKE_PREFIX_PATH', '')}"
    return env


# ---------------------------------------------------------------- sampling
def proc_cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def proc_rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def sample_until(ps, watched, seconds, rss_log=None):
    """Sleeps `seconds`, sampling RSS of `watched` processes every second."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        if rss_log is not None:
            row = {"t": time.monotonic() - t0}
            for name in watched:
                pid = ps.pids().get(name)
                if pid:
                    row[name] = proc_rss_mb(pid)
            rss_log.append(row)
        time.sleep(1.0)


# ---------------------------------------------------------------- configurations
def perception_nodelets(ps, manager):
    load(ps, manager, "bag_perception/Preprocess", "preprocess")
    load(ps, manager, "bag_perception/Preprocess", "preprocess_all", "_keep_nearest_fraction:=1.0")
    for label, node, strategy, pre in STRATEGIES:
        remap = [f"preprocess/bag_cloud:=/{pre}/bag_cloud", f"preprocess/table:=/{pre}/table"] if pre else []
        load(ps, manager, "bag_perception/Grasp", node, f"_strategy:={strategy}", *remap)


def start_common(ps, report, warmup):
    ps.start_master()
    calib = REPO / "catkin_ws/src/bag_sim/config/camera_extrinsics.yaml"
    ps.spawn("static_tf", ["rosrun", "bag_perception", "static_tf_publisher", f"_calibration:={calib}"])
    ps.spawn("manager", ["rosrun", "nodelet", "nodelet", "manager", "__name:=perception_manager"], cpu=MANAGER_CPU)
    load(ps, "perception_manager", "bag_perception/StreamTracer", "tracer", f"_report:={report}",
         f"_warmup:={warmup}")


def run_config(name, args, out_dir, frames, warmup, rss_log=None):
    """One configuration for `frames` frames at args.rate; returns the tracer summary and
    the CPU seconds per published frame of each process."""
    ps = Processes(out_dir / "logs" / name)
    report = out_dir / f"trace_{name}.json"
    report.unlink(missing_ok=True)
    replay = [f"_frames_dir:={args.frames_dir}", f"_rate:={args.rate}", f"_max_frames:={frames}",
              "_start_delay:=1.0"]
    try:
        if name == "anchor_pcl_ros":
            start_anchor_pcl_ros(ps, report, warmup)
        elif name == "anchor_ours":
            start_common(ps, report, warmup)
            load(ps, "perception_manager", "bag_perception/Preprocess", "preprocess", "_keep_nearest_fraction:=1.0")
        else:
            start_common(ps, report, warmup)
            perception_nodelets(ps, "perception_manager")
            ps.spawn("detector", ["rosrun", "bag_detector_py", "detector_node", "__ns:=bag_detector",
                                  "camera/color/image_raw:=/camera/color/image_raw"], cpu=OTHER_CPU)
            wait_for_subscriber("/camera/color/image_raw", "bag_detector")
        wait_for_subscriber("/perception_trace", "tracer", 60)
        if name == "cross_process":
            ps.spawn("replay", ["rosrun", "nodelet", "nodelet", "standalone", "bag_perception/CloudReplay",
                                "__name:=replay", *replay], cpu=OTHER_CPU)
        else:
            load(ps, "perception_manager", "bag_perception/CloudReplay", "replay", *replay)
        watched = [n for n in ("manager", "detector", "replay") if n in ps.pids()]
        time.sleep(1.0 + warmup)  # start_delay + warm-up, not counted
        cpu0 = {n: proc_cpu_s(ps.pids()[n]) for n in watched}
        t0 = time.monotonic()
        measured = frames / args.rate - warmup
        sample_until(ps, watched, measured, rss_log)
        cpu = {n: proc_cpu_s(ps.pids()[n]) - cpu0[n] for n in watched if n in ps.pids()}
        wall = time.monotonic() - t0
        time.sleep(3.0)  # the last frames settle, the tracer writes
        dead = ps.dead()
        summary = json.loads(report.read_text())
    finally:
        ps.stop()
    published = max(1, summary["published"])
    summary["process_cpu_ms_per_frame"] = {n: 1000.0 * c / (published * wall / max(wall, measured))
                                           for n, c in cpu.items()}
    summary["process_cpu_share"] = {n: c / wall for n, c in cpu.items()}
    summary["dead"] = dead
    return summary


def start_anchor_pcl_ros(ps, report, warmup):
    """PassThrough (NaN removal) -> SACSegmentation (table) -> ExtractIndices (negative)
    -> VoxelGrid 5 mm -> EuclideanClusterExtraction 20 mm, pcl_ros nodelets in one
    manager; the tracer taps the clusters' topic."""
    ps.start_master()
    env = pcl_ros_env()
    ps.spawn("manager", ["rosrun", "nodelet", "nodelet", "manager", "__name:=perception_manager"], cpu=MANAGER_CPU,
             env=env)
    chain = [
        ("pcl/PassThrough", "pt", ["~input:=/camera/depth/color/points", "_filter_field_name:=z",
                                   "_filter_limit_min:=0.0", "_filter_limit_max:=10.0"]),
        ("pcl/SACSegmentation", "sac", ["~input:=/pt/output", "_model_type:=0", "_method_type:=0",
                                        "_distance_threshold:=0.01", "_max_iterations:=200"]),
        ("pcl/ExtractIndices", "ei", ["~input:=/pt/output", "~indices:=/sac/inliers", "_negative:=true"]),
        ("pcl/VoxelGrid", "vg", ["~input:=/ei/output", "_leaf_size:=0.005", "_filter_field_name:=''"]),
        ("pcl/EuclideanClusterExtraction", "ece", ["~input:=/vg/output", "_cluster_tolerance:=0.02",
                                                   "_cluster_min_size:=30", "_cluster_max_size:=1000000"]),
    ]
    for ntype, name, args in chain:
        ps.spawn(f"load_{name}", ["rosrun", "nodelet", "nodelet", "load", ntype, "perception_manager",
                                  f"__name:={name}", *args], env=env)
    load(ps, "perception_manager", "bag_perception/StreamTracer", "tracer", f"_report:={report}",
         f"_warmup:={warmup}", "_taps:=[/ece/output, /vg/output, /ei/output, /sac/model, /pt/output]")


# ---------------------------------------------------------------- core reference
def core_times(args, out_dir):
    """pipeline_bench (the core alone, one core) on the same frames: median ms per
    strategy over the frames (preprocessing + grasp)."""
    pcds = sorted(str(p) for p in Path(args.frames_dir).glob("*.pcd"))[:4]
    out = subprocess.run(["nice", "-n", "19", "taskset", "-c", MANAGER_CPU, args.pipeline_bench, "--repeat", "5",
                          *pcds], check=True, capture_output=True, text=True).stdout
    rows = [r for r in json.loads(out) if r.get("resolution") == f"{args.width}x{args.height}"
            and "total_median_ms" in r]
    (out_dir / "stream_core.json").write_text(json.dumps(rows, indent=1))
    med = {}
    for key in ("normal_error", "z_error", "ascc", "seal_aware"):
        keep = 1.0 if key == "seal_aware" else 0.25
        vals = sorted(r["total_median_ms"] for r in rows if r["strategy"] == key
                      and abs(r.get("keep_nearest_fraction", 0.25) - keep) < 1e-6)
        med[key] = vals[len(vals) // 2] if vals else float("nan")
    return med
