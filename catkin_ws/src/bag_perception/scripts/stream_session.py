"""The processes of one stream-bench configuration: roscore plus niced, pinned rosrun lines,
each stopped by its own id. The perception nodelets come from bagpick_session's session
description, expanded for the bench's methods (every method on the shared Preprocess, or one
method alone on a Preprocess of its own, as deployed); the bench adds its own CloudReplay,
StreamTracer and the pcl_ros anchor."""
import os
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path
import dataclasses
import sys

from bagpick_session.description import expand
from stream_frames import camera_tf_args

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))  # bag_perception.methods, uninstalled too
from bag_perception.methods import load_methods, perceptions  # noqa: E402


def bench_methods():
    """The methods the bench streams: every perception the session shares (the method files
    with reads: shared), by the method that owns it, in report order."""
    return list(perceptions([m for m in load_methods() if m.reads == "shared"]).values())


PCL_ROS_LIBS = ("filters", "segmentation")
MANAGER_CPU, OTHER_CPU = "1", "0"
MANAGER = "perception_manager"
GRASP, PREPROCESS = "bag_perception/Grasp", "bag_perception/Preprocess"


def perception_nodes(only=None):
    """The perception nodelets of the session: every bench method on the shared Preprocess,
    or (`only`, a label) that method alone on a Preprocess of its preset, as it is deployed."""
    methods = [m if only is None else dataclasses.replace(m, reads="own")
               for m in bench_methods() if only in (None, m.label)]
    return [n for n in expand(methods) if n.manager == MANAGER]


def detector_node():
    """The detector's rosrun line, as the session starts it for a method that takes boxes."""
    return next(n for n in expand(bench_methods()) if n.name == "detector")


def strategies():
    """(label, Grasp node, preset, Preprocess node or None) per bench method, as the shared
    session names them (None: the method reads the camera's organized cloud)."""
    grasps = {n.methods[0]: n for n in perception_nodes() if n.nodelet == GRASP}
    return [(m.label, grasps[m.name].name, m.name, None if grasps[m.name].camera_cloud else grasps[m.name].preprocess)
            for m in bench_methods()]


STRATEGIES = strategies()


def load_nodes(ps, nodes):
    """Loads session nodelets (their rosrun lines) into the bench's manager."""
    for node in nodes:
        ps.spawn(f"load_{node.name}", list(node.argv))


def uses_detector(name):
    return name in ("one_manager", "cross_process", "soak", deployed_name("YG"))


def deployed_name(label):
    return f"deployed_{label}"


DEPLOYED = {deployed_name(s[0]): s[0] for s in STRATEGIES}
CONFIGURATIONS = ("one_manager", *DEPLOYED, "cross_process", "anchor_pcl_ros", "anchor_pcl_classes", "anchor_ours")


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


def start_common(ps, report, warmup, frames_dir):
    """roscore, the camera's static TF, the manager pinned to its core, the tracer."""
    ps.start_master()
    ps.spawn("static_tf", ["rosrun", "bag_perception", "static_tf_publisher", *camera_tf_args(frames_dir)])
    ps.spawn("manager", ["rosrun", "nodelet", "nodelet", "manager", "__name:=perception_manager"], cpu=MANAGER_CPU)
    load(ps, "perception_manager", "bag_perception/StreamTracer", "tracer", f"_report:={report}",
         f"_warmup:={warmup}")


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
