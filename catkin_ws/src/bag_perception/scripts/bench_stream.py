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
"""
import argparse
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[4]
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
from bag_perception.methods import load_methods, perceptions  # noqa: E402

# The strategy that reads the camera's organized cloud and the detector's boxes, no Preprocess.
BOX_STRATEGY = "yolo_box"


def stream_methods():
    """(label, Grasp node, method, the Preprocess output it reads) of every perception the
    session shares (method files with reads: shared): none for the box strategy, an extra
    output of the one Preprocess for a method that keeps another nearest fraction."""
    out = []
    for name, m in perceptions([m for m in load_methods() if m.reads == "shared"]).items():
        pre = None if m.strategy == BOX_STRATEGY else (f"preprocess/{name}" if "keep_nearest_fraction" in m.parameters
                                                        else "preprocess")
        out.append((m.label, "grasp_" + m.label.lower(), name, pre))
    return out


STRATEGIES = stream_methods()
SCENES = [(size, tilt, orient) for size in ("small", "big") for tilt in (0, 30) for orient in (0, 90)]
PCL_ROS_LIBS = ("filters", "segmentation")
MANAGER_CPU, OTHER_CPU = "1", "0"
CORE_REPEAT = 15  # pipeline_bench repeats per frame for the core reference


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


def sample_until(ps, watched, seconds, rss_log=None, published=None):
    """Sleeps `seconds`, sampling RSS of `watched` processes (and the frames published so
    far) every second; t counts from the first sample of the log."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        if rss_log is not None:
            if not rss_log:
                rss_log.append({"start": time.monotonic()})
            row = {"t": time.monotonic() - rss_log[0]["start"], "published": published() if published else 0}
            for name in watched:
                pid = ps.pids().get(name)
                if pid:
                    row[name] = proc_rss_mb(pid)
            rss_log.append(row)
        time.sleep(1.0)


# ---------------------------------------------------------------- configurations
def perception_nodelets(ps, manager, only=None):
    """Every method on one shared Preprocess; or (`only`, a label) that method alone with a
    Preprocess of its preset, as it is deployed."""
    chosen = [s for s in STRATEGIES if only in (None, s[0])]
    if only is None:
        extra = [s[2] for s in STRATEGIES if s[3] and s[3] != "preprocess"]
        load(ps, manager, "bag_perception/Preprocess", "preprocess", f"_extra_outputs:=[{','.join(extra)}]")
    elif chosen[0][3]:
        load(ps, manager, "bag_perception/Preprocess", "preprocess", f"_preset:={chosen[0][2]}")
    for label, node, strategy, pre in chosen:
        if only is not None and pre:
            pre = "preprocess"
        remap = [f"preprocess/bag_cloud:=/{pre}/bag_cloud", f"preprocess/table:=/{pre}/table"] if pre else []
        load(ps, manager, "bag_perception/Grasp", node, f"_preset:={strategy}", *remap)


def uses_detector(name):
    return name in ("one_manager", "cross_process", "soak", deployed_name("YG"))


def deployed_name(label):
    return f"deployed_{label}"


DEPLOYED = {deployed_name(s[0]): s[0] for s in STRATEGIES}
CONFIGURATIONS = ("one_manager", *DEPLOYED, "cross_process", "anchor_pcl_ros", "anchor_pcl_classes", "anchor_ours")


def camera_tf_args(frames_dir):
    """`x y z qx qy qz qw parent child` of base_link -> optical frame, from a frame's JSON
    (the pose bag_sim rendered the frames with)."""
    import numpy as np
    cam = json.loads(next(Path(frames_dir).glob("*.json")).read_text())["camera"]
    T = np.array(cam["T_base_optical"])
    R, t = T[:3, :3], T[:3, 3]
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    if w > 1e-6:
        q = [(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w]
    else:  # a half turn: the axis from the largest diagonal entry
        i = int(np.argmax(np.diag(R)))
        axis = np.sqrt(np.maximum(0.0, (np.diag(R) + 1.0) / 2.0)) * np.sign(R[i] + (np.arange(3) == i))
        q = [*axis, 0.0]
    return [f"{v:.9f}" for v in (*t, *q)] + ["base_link", cam["frame_id"]]


def start_common(ps, report, warmup, frames_dir):
    ps.start_master()
    ps.spawn("static_tf", ["rosrun", "bag_perception", "static_tf_publisher", *camera_tf_args(frames_dir)])
    ps.spawn("manager", ["rosrun", "nodelet", "nodelet", "manager", "__name:=perception_manager"], cpu=MANAGER_CPU)
    load(ps, "perception_manager", "bag_perception/StreamTracer", "tracer", f"_report:={report}",
         f"_warmup:={warmup}")


def run_config(name, args, out_dir, frames, warmup, rss_log=None):
    """One configuration for `frames` frames at args.rate; returns the tracer summary and
    the CPU seconds per published frame of each process."""
    ps = Processes(out_dir / "logs" / name)
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    report = out_dir / f"trace_{name}.json"
    report.unlink(missing_ok=True)
    replay = [f"_frames_dir:={args.frames_dir}", f"_rate:={args.rate}", f"_max_frames:={frames}",
              "_start_delay:=1.0"]
    if name.startswith("anchor_"):  # the same frames for all three; pcl_ros' clusters keep the stamp
        replay.append("_whole_microsecond_stamps:=true")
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
            perception_nodelets(ps, "perception_manager", DEPLOYED.get(name))
        if uses_detector(name):
            ps.spawn("detector", ["rosrun", "bag_detector_py", "detector_node", "__ns:=bag_detector",
                                  "camera/color/image_raw:=/camera/color/image_raw"], cpu=OTHER_CPU)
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
    summary["started"] = started
    summary["load_average"] = os.getloadavg()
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
        # SACSegmentation takes its input as pcl::PointCloud, whose stamp is in microseconds:
        # its inliers lose the stamp's nanoseconds (perception_pcl#115), so ExtractIndices'
        # default exact-time pairing of cloud and inliers never fires; pcl_ros' own
        # approximate_sync does. The queue outlasts the RANSAC.
        ("pcl/ExtractIndices", "ei", ["~input:=/pt/output", "~indices:=/sac/inliers", "_negative:=true",
                                      "_use_indices:=true", "_approximate_sync:=true", "_max_queue_size:=30"]),
        ("pcl/VoxelGrid", "vg", ["~input:=/ei/output", "_leaf_size:=0.005", "_filter_field_name:=z",
                                 "_filter_limit_min:=-100.0", "_filter_limit_max:=100.0"]),
        ("pcl/EuclideanClusterExtraction", "ece", ["~input:=/vg/output", "_cluster_tolerance:=0.02",
                                                   "_cluster_min_size:=30", "_cluster_max_size:=1000000",
                                                   "_spatial_locator:=0"]),
    ]
    for ntype, name, args in chain:
        ps.spawn(f"load_{name}", ["rosrun", "nodelet", "nodelet", "load", ntype, "perception_manager",
                                  f"__name:={name}", *args], env=env)
    # A list parameter: `_name:=[...]` on a rosrun line is read as one string by roscpp.
    import rosgraph
    rosgraph.Master("/bench_stream").setParam("/tracer/taps", ["/ece/output", "/vg/output", "/ei/output",
                                                              "/pt/output"])
    load(ps, "perception_manager", "bag_perception/StreamTracer", "tracer", f"_report:={report}",
         f"_warmup:={warmup}")


# ---------------------------------------------------------------- core reference
CORE_STRATEGIES = ("normal_error", "z_error", "ascc", "seal_aware")


def pipeline_bench_rows(args, *extra):
    """pipeline_bench pinned to the manager's core on every frame the stream loops: its
    rows at the stream's resolution."""
    pcds = sorted(str(p) for p in Path(args.frames_dir).glob("*.pcd"))
    out = subprocess.run(["nice", "-n", "19", "taskset", "-c", MANAGER_CPU, args.pipeline_bench,
                          "--repeat", str(CORE_REPEAT), *extra, *pcds], check=True, capture_output=True,
                         text=True).stdout
    return [r for r in json.loads(out) if r.get("resolution") == f"{args.width}x{args.height}"
            and "total_median_ms" in r]


def median_over_frames(rows, key):
    """The median over the frames of one strategy's per-frame medians (seal_aware on its
    own preset, keep 1.0; the others on the paper's, keep 0.25)."""
    keep = 1.0 if key == "seal_aware" else 0.25
    vals = [r["total_median_ms"] for r in rows if r["strategy"] == key
            and abs(r.get("keep_nearest_fraction", 0.25) - keep) < 1e-6]
    return statistics.median(vals) if vals else float("nan")


def core_times(args, out_dir):
    """The core alone on the same frames and core, median ms per strategy (preprocessing +
    grasp): back to back (the reference of the goals), and each strategy alone paced at
    the stream's rate, idle between frames as a deployed nodelet is."""
    rows = pipeline_bench_rows(args)
    paced = {key: pipeline_bench_rows(args, "--only", key, "--pace-hz", str(args.rate)) for key in CORE_STRATEGIES}
    (out_dir / "stream_core.json").write_text(json.dumps({"back_to_back": rows, "paced": paced}, indent=1))
    med = {key: median_over_frames(rows, key) for key in CORE_STRATEGIES}
    med["paced"] = {key: median_over_frames(paced[key], key) for key in CORE_STRATEGIES}
    return med


def conversion_times(args):
    """conversion_bench (beside pipeline_bench) on one frame: fromROSMsg vs toCloud vs a box window."""
    exe = Path(args.pipeline_bench).with_name("conversion_bench")
    pcd = sorted(Path(args.frames_dir).glob("big_t00*.pcd"))[0]
    out = subprocess.run(["nice", "-n", "19", "taskset", "-c", MANAGER_CPU, str(exe), str(pcd)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


# ---------------------------------------------------------------- reports
def fmt(v, digits=1):
    return "–" if v is None or v != v else f"{v:.{digits}f}"


def strategy_rows(summary, core, labels=None):
    rows = []
    stages = summary.get("stages", {})
    settled = summary.get("settled", 0)
    for label, node, strategy, pre in STRATEGIES:
        if labels is not None and label not in labels:
            continue
        s = stages.get(f"/{node}")
        if not s:
            rows.append(f"| {label} | 0 | {settled} | – | – | – | – | – |")
            continue
        pre_s = stages.get("/" + pre.split("/")[0], {}) if pre else {}  # the nodelet of the output
        cpu = (s.get("cpu_ms_mean") or 0) + (pre_s.get("cpu_ms_mean") or 0)
        ref = core.get(strategy, float("nan"))
        ratio = s["latency_ms_p50"] / ref if s.get("latency_ms_p50") and ref == ref else float("nan")
        errs = ", ".join(f"{k} {v}" for k, v in s["errors"].items()) or "–"
        rows.append(f"| {label} | {fmt(s['answered_rate_hz'])} | {s['dropped']} of {settled} | "
                    f"{fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} | {fmt(ref)} / {fmt(ratio, 2)} | "
                    f"{fmt(cpu)} | {s['outputs']} poses; {errs} |")
    return rows


def stage_rows(summary):
    rows = []
    for name, s in sorted(summary.get("stages", {}).items()):
        rows.append(f"| `{name}` | {s['answered']} | {s['dropped']} | {fmt(s['wait_ms_p50'])} | "
                    f"{fmt(s['work_ms_p50'])} | {fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} | "
                    f"{fmt(s['cpu_ms_mean'])} | "
                    + ", ".join(f"{k} {fmt(v)}" for k, v in s.get("steps_ms_p50", {}).items()) + " |")
    return rows


def machine_note():
    load1, load5, _ = os.getloadavg()
    return (f"Machine: {os.cpu_count()} cores shared with other work; load average {load1:.2f} (1 min), "
            f"{load5:.2f} (5 min) at the end of the run. Every process ran with `nice -n 19`; the perception "
            f"manager pinned to CPU {MANAGER_CPU}, the detector and a standalone replay to CPU {OTHER_CPU}.")


# Frame-to-pose p99 goal per method (ms): one frame at 30 Hz; seal_aware 50.
P99_GOAL_MS = {"NE": 33.0, "ZE": 33.0, "ASCC": 33.0, "YG": 33.0, "SA": 50.0}
ZERO_DROP_LABELS = ("NE", "ZE", "ASCC")
P50_RATIO_GOAL, ANCHOR_RATIO_GOAL = 1.5, 2.0


def deployed_section(results, core, head):
    """Each method alone in a manager on one core (its Preprocess, its Grasp; the detector
    as its own process for yolo_box): what a robot runs."""
    lines = ["## One method per manager (as deployed)", "",
             "Each method alone: CloudReplay + Preprocess (the method's preset) + its Grasp + StreamTracer in one "
             "manager pinned to one core; yolo_box reads the organized cloud and the detector's boxes (the "
             "detector as its own process on the other core), so it has no Preprocess.", ""] + head
    for name, label in DEPLOYED.items():
        if name in results:
            lines += strategy_rows(results[name], core, [label])
    lines += ["", "Where the p50 goes (step p50s of the trace, ms): the message → core cloud conversion, the "
              "core's own stages as they ran in the stream (`core.*`, the names `pipeline_bench` times), the rest "
              "(hand-over between the nodelets, TF and publishing; medians do not add exactly, so the rest can be "
              "slightly negative):", ""]
    for name, label in DEPLOYED.items():
        if name in results:
            lines.append("- " + latency_split(results[name], label))
    lines += ["", paced_core_note(core), ""] if core.get("paced") else []
    lines += ["", "Process CPU per published frame: " + "; ".join(
        f"{label}: " + ", ".join(f"{n} {fmt(v)} ms" for n, v in results[name]["process_cpu_ms_per_frame"].items())
        for name, label in DEPLOYED.items() if name in results), ""]
    return lines


def paced_core_note(core):
    """The core alone paced at the stream's rate beside back to back: what the core's
    stages cost when frames come with idle time between them."""
    keys = {s[2]: s[0] for s in STRATEGIES}
    pairs = ", ".join(f"{keys[k]} {fmt(core['paced'].get(k))} vs {fmt(core.get(k))} ms" for k in CORE_STRATEGIES)
    return ("The core alone on the same frames and core, each strategy paced at the stream's rate (`pipeline_bench "
            "--only S --pace-hz RATE`, idle between frames as in the stream) vs back to back (the goals' reference), "
            f"medians: {pairs}.")


def latency_split(summary, label):
    """One method's p50 latency split into conversion, core stages and the rest."""
    stages = summary.get("stages", {})
    node = next(s[1] for s in STRATEGIES if s[0] == label)
    own = [stages.get(f"/{node}", {})] + ([stages["/preprocess"]] if "/preprocess" in stages else [])
    steps = [st.get("steps_ms_p50", {}) for st in own]
    convert = sum(v for st in steps for k, v in st.items() if k == "to_cloud")
    core_ms = sum(v for st in steps for k, v in st.items() if k.startswith("core."))
    total = own[0].get("latency_ms_p50") or float("nan")
    rest = " (the detector, in its own process)" if label == "YG" else ""
    return (f"{label}: {fmt(total)} = to_cloud {fmt(convert)} + core stages {fmt(core_ms)} + rest "
            f"{fmt(total - convert - core_ms)}{rest}")


def goal_lines(results, core, chain_ratio):
    """Each goal of the stream benchmark, met or not, from the deployed runs of this report."""
    keys = {s[0]: s[2] for s in STRATEGIES}
    lines = ["## Goals (this run)", "", "| goal | measured | met |", "|---|---|---|"]

    def stage(label):
        node = next(s[1] for s in STRATEGIES if s[0] == label)
        return results.get(deployed_name(label), {}).get("stages", {}).get(f"/{node}", {})

    for label in ZERO_DROP_LABELS:
        st = stage(label)
        ok = st.get("dropped") == 0 and (st.get("answered_rate_hz") or 0) >= 29.5
        lines.append(f"| {label}: 30 Hz sustained, zero drops | {fmt(st.get('answered_rate_hz'))} Hz, "
                     f"{st.get('dropped', '–')} dropped | {'yes' if ok else 'no'} |")
    for label, goal in P99_GOAL_MS.items():
        p99 = stage(label).get("latency_ms_p99")
        lines.append(f"| {label}: frame-to-pose p99 < {goal:.0f} ms | {fmt(p99)} ms | "
                     f"{'yes' if p99 is not None and p99 < goal else 'no'} |")
    for label in ("NE", "ZE", "ASCC", "SA"):
        p50, ref = stage(label).get("latency_ms_p50"), core.get(keys[label], float("nan"))
        ratio = p50 / ref if p50 and ref == ref else float("nan")
        lines.append(f"| {label}: p50 ≤ {P50_RATIO_GOAL}× the core time | {fmt(p50)} / {fmt(ref)} ms = "
                     f"{fmt(ratio, 2)}× | {'yes' if ratio <= P50_RATIO_GOAL else 'no'} |")
    lines += [f"| end to end ≥ {ANCHOR_RATIO_GOAL:.0f}× faster than the pcl_ros chain (p50) | {fmt(chain_ratio, 2)}× | "
              f"{'yes' if chain_ratio >= ANCHOR_RATIO_GOAL else 'no'} |", ""]
    return lines


def write_bench_report(out_dir, results, core, args):
    lines = ["# Perception on a 30 Hz stream (`make bench-stream`)", "",
             f"{args.duration:.0f} s at {args.rate:.0f} Hz of {args.width}x{args.height} bag_sim D435 frames "
             f"({len(SCENES)} scenes, looped) per configuration, one run, the configurations one after the "
             f"other on the same frames; the first {args.warmup:.0f} s of each are warm-up. Latency = pose "
             "(or output) time − the frame's header stamp (set by CloudReplay when it publishes).", "",
             machine_note(), "",
             "Started: " + ", ".join(f"{n} {r.get('started', '?')} (load {fmt(r.get('load_average', [float('nan')])[0], 2)})"
                                     for n, r in results.items()), ""]
    head = ["| strategy | sustained Hz | dropped | p50 ms | p99 ms | core ms / p50 ratio | CPU ms/frame | answers |",
            "|---|---:|---:|---:|---:|---:|---:|---|"]
    for name, title in (("one_manager", "One manager (zero-copy)"),
                        ("cross_process", "Cloud crossing processes (CloudReplay standalone)")):
        r = results[name]
        lines += [f"## {title}", "", f"published {r['published']} frames at {fmt(r['published_rate_hz'])} Hz; "
                  f"dead processes: {r['dead'] or 'none'}", ""] + head + strategy_rows(r, core) + [""]
        lines += ["Process CPU per published frame: " + ", ".join(
            f"{n} {fmt(v)} ms ({100 * r['process_cpu_share'][n]:.0f} % of a core)"
            for n, v in r["process_cpu_ms_per_frame"].items()), ""]
        lines += ["| stage | answered | dropped | wait p50 | work p50 | latency p50 | p99 | CPU ms | steps p50 (ms) |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---|"] + stage_rows(r) + [""]
    lines += deployed_section(results, core, head)
    a, c, o = results["anchor_pcl_ros"], results["anchor_pcl_classes"], results["anchor_ours"]
    ece = a.get("stages", {}).get("/ece/output", {})
    cls = c.get("stages", {}).get("/pcl_reference", {})
    ours = o.get("stages", {}).get("/preprocess", {})

    def row(label, run, s):
        return (f"| {label} | {fmt(s.get('answered_rate_hz'))} | {s.get('dropped', '–')} of {run.get('settled')} | "
                f"{fmt(s.get('latency_ms_p50'))} | {fmt(s.get('latency_ms_p99'))} | "
                f"{fmt(run.get('process_cpu_ms_per_frame', {}).get('manager'))} | "
                + ", ".join(f"{k} {fmt(v)}" for k, v in s.get("steps_ms_p50", {}).items()) + " |")

    ratio = (cls.get("latency_ms_p50") or float("nan")) / (ours.get("latency_ms_p50") or float("nan"))
    chain_ratio = (ece.get("latency_ms_p50") or float("nan")) / (ours.get("latency_ms_p50") or float("nan"))
    lines += ["## Anchor: pcl_ros nodelet chain, the same PCL classes in one nodelet, our Preprocess", "",
              "pcl_ros (Debian's 1.7.5 nodelets): PassThrough z (NaN removal) → SACSegmentation plane 10 mm, "
              "200 iterations → ExtractIndices negative → VoxelGrid 5 mm → EuclideanClusterExtraction 20 mm, "
              "in one manager. `bag_perception/PclReference`: the same PCL classes and parameters in one nodelet "
              "(fromROSMsg as pcl_ros does). Ours: Preprocess with keep_nearest_fraction 1.0 (the same stages; "
              "it also removes what lies below the table). Debian ships pcl_ros' plugin descriptions but their "
              "library path (`lib/libpcl_ros_*`) does not resolve (`Could not find library corresponding to "
              "plugin pcl/VoxelGrid`); the bench gives that manager a catkin prefix linking those names to "
              "`/usr/lib/x86_64-linux-gnu/`.", "",
              "| chain | sustained Hz | dropped | p50 ms | p99 ms | manager CPU ms/frame | steps p50 (ms) |",
              "|---|---:|---:|---:|---:|---:|---|",
              row("pcl_ros nodelets (end: /ece/output)", a, ece),
              row("PCL classes in one nodelet", c, cls), row("ours (Preprocess, keep 1.0)", o, ours), "",
              f"p50 ratio pcl_ros chain / ours: **{fmt(chain_ratio, 2)}×**; PCL classes in one nodelet / ours: "
              f"**{fmt(ratio, 2)}×**. pcl_ros per tapped stage (output time − stamp):",
              "", "| tap | answered | p50 ms | p99 ms |", "|---|---:|---:|---:|"]
    lines += [f"| `{n}` | {s['answered']} | {fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} |"
              for n, s in sorted(a.get("stages", {}).items())]
    conv = core.get("conversion", {})
    lines += ["", f"Core reference: `pipeline_bench --repeat {CORE_REPEAT}` on the same 8 frames, pinned to the manager's "
              "core, in this run (median over the frames of the per-frame medians, preprocessing + grasp): "
              + ", ".join(f"{k} {fmt(v)} ms" for k, v in core.items() if k not in ("conversion", "paced")), "",
              "## Message → core cloud (`conversion_bench`, one frame, median of 31, alternating, this run)", "",
              "| pcl::fromROSMsg (before) | toCloud (x/y/z from the buffer) | toCloud into a reused buffer "
              "(Preprocess) | 110×110 box window (yolo_box) |", "|---:|---:|---:|---:|",
              f"| {fmt(conv.get('fromROSMsg_ms'), 2)} ms | {fmt(conv.get('toCloud_ms'), 2)} ms | "
              f"{fmt(conv.get('toCloud_reused_buffer_ms'), 2)} ms | {fmt(conv.get('toCloudRegion_110x110_ms'), 3)} ms |",
              ""]
    lines += goal_lines(results, core, chain_ratio)
    (out_dir / "stream.md").write_text("\n".join(lines))
    (out_dir / "stream.json").write_text(json.dumps({"results": results, "core_ms": core}, indent=1))
    print("\n".join(lines))


def write_soak_report(report_dir, summary, rss, args):
    rss = [r for r in rss if "t" in r]
    # The end of the stream: the first sample that saw every frame published (later ones
    # are the idle processes after it).
    total = max((r["published"] for r in rss), default=0)
    end_at = next((i for i, r in enumerate(rss) if r["published"] >= total), len(rss) - 1)
    rss = rss[:end_at + 1]
    names = [k for k in rss[0] if k not in ("t", "published")] if rss else []
    lines = ["# Soak (`make soak`)", "",
             f"{summary['published']} frames published at {args.rate:.0f} Hz ({args.frames} requested) by "
             "CloudReplay into one manager with Preprocess (keep 0.25, keep 1.0 as an extra output), every Grasp strategy and the "
             "StreamTracer; the detector as its own process. RSS sampled every second.", "", machine_note(), "",
             "| process | RSS at 60 s (MB) | RSS at the last frame (MB) | growth (MB) | max (MB) | RSS of the last 60 s: min – max |",
             "|---|---:|---:|---:|---:|---|"]
    growth = {}
    for n in names:
        series = [(r["t"], r[n]) for r in rss if n in r]
        at60 = next((v for t, v in series if t >= 60.0), series[0][1])
        end = series[-1][1]
        growth[n] = end - at60
        tail = [v for t, v in series if t >= series[-1][0] - 60]
        lines.append(f"| {n} | {at60:.1f} | {end:.1f} | {end - at60:+.1f} | {max(v for _, v in series):.1f} | "
                     f"{min(tail):.1f} – {max(tail):.1f} |")
    lines += ["", f"Goal: growth < 5 MB per process: **{'met' if all(g < 5 for g in growth.values()) else 'NOT met'}**.",
              "", "| strategy | answered (pose or named error) | poses | named errors | dropped |",
              "|---|---:|---:|---|---:|"]
    for label, node, _, _ in STRATEGIES:
        s = summary["stages"].get(f"/{node}", {"answered": 0, "outputs": 0, "errors": {}, "dropped": summary["settled"]})
        errs = ", ".join(f"{k} {v}" for k, v in s["errors"].items()) or "–"
        lines.append(f"| {label} | {s['answered']} of {summary['settled']} | {s['outputs']} | {errs} | {s['dropped']} |")
    lines += ["", "Dropped = published but never reached the strategy: the subscriber queue (1, as for a camera) "
              "held a newer frame when the nodelet was free again, or (yolo_box) the detector had no box for it.", ""]
    report_dir.mkdir(parents=True, exist_ok=True)
    (report_dir / "soak.md").write_text("\n".join(lines))
    (report_dir / "soak.json").write_text(json.dumps({"summary": summary, "rss_mb": rss}, indent=1))
    print("\n".join(lines))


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
