"""Starts the system exactly as the README's rosrun session does (roscore, then one
`rosrun` per node, no roslaunch), and stops every process it started."""
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from bagpick_session.description import expand

from .methods import experiment_methods
from .presets import scene_parameters

# s the controller may wait for the oracle (its service and its answer) per contact; the
# trial driver's pick deadline must exceed it for every contact a method makes.
CONTROLLER_ORACLE_TIMEOUT = 30.0
EXIT_TIMEOUT = 5.0  # s for a node to exit after SIGKILL
GRASP_NODELET, MANAGER = "bag_perception/Grasp", "perception_manager"


def perception_methods(strategies):
    """The method files that own these perceptions (bag_perception.methods), as the session
    description expands them: one Grasp nodelet per distinct perception."""
    owners = {m.name: m for m in experiment_methods() if m.perception == m.name}
    unknown = [s for s in strategies if s not in owners]
    if unknown:
        raise ValueError(f"no method file owns the perception {unknown}; known: {sorted(owners)}")
    return [owners[s] for s in strategies]


def session_nodes(strategies, time_scale):
    """The session's nodes (bagpick_session's description) for these perception strategies."""
    return expand(perception_methods(strategies), time_scale=time_scale,
                  oracle_timeout=CONTROLLER_ORACLE_TIMEOUT, scene_parameters=scene_parameters)


def session_commands(strategies, time_scale):
    """(name, argv) of every node, in start order. The same lines are in the README."""
    return [(n.name, list(n.argv)) for n in session_nodes(strategies, time_scale)]


def grasp_nodes(strategies):
    """{strategy: the Grasp nodelet that serves it}."""
    return {m: n.name for n in session_nodes(strategies, 1) if n.nodelet == GRASP_NODELET for m in n.methods}


def preprocess_node(strategy):
    """Name of the Preprocess nodelet that feeds `strategy`'s Grasp nodelet."""
    return next(n.preprocess for n in session_nodes([strategy], 1) if n.nodelet == GRASP_NODELET)


ALL_STRATEGIES = list(dict.fromkeys(m.perception for m in experiment_methods()))
STRATEGY_NODES = grasp_nodes(ALL_STRATEGIES)
FUSION_FRAMES = max(m.fusion_frames for m in experiment_methods())


def _reaped(proc):
    """True once `proc` exited (bounded: EXIT_TIMEOUT s)."""
    try:
        proc.wait(timeout=EXIT_TIMEOUT)
        return True
    except subprocess.TimeoutExpired:
        return False


def free_port():
    return free_ports(1)[0]


def free_ports(count):
    """`count` distinct free ports: all held open together while the kernel picks them."""
    socks = [socket.socket() for _ in range(count)]
    try:
        for s in socks:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in socks]
    finally:
        for s in socks:
            s.close()


def reads_colour(strategies):
    """Whether a node of these strategies' session subscribes to the camera's colour image (the
    detector does, for a strategy that takes its boxes)."""
    return any(to.endswith("/color/image_raw") for n in session_nodes(strategies, 1) for _, to in n.remaps)


class Session:
    def __init__(self, log_dir, strategies, time_scale=20.0):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.strategies, self.time_scale = strategies, time_scale
        self.procs = []

    def _spawn(self, name, argv, mode="w"):
        log = open(self.log_dir / f"{name}.log", mode)
        proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append((name, proc, log))
        return proc

    def start(self, own_master=True, port=0):
        """own_master: start roscore on `port` (0: a free one; False: use $ROS_MASTER_URI's, as in a rostest)."""
        os.environ["ROS_HOME"] = str(self.log_dir)
        # Python nodes run `env python3`: the interpreter running this (the venv, which
        # sees Debian's rospy through --system-site-packages) must come first on PATH.
        os.environ["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), "/usr/bin", os.environ["PATH"]])
        if own_master:
            port = port or free_port()
            os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
            self._spawn("roscore", ["roscore", "-p", str(port)])
            self._wait_for_master()
        for name, argv in session_commands(self.strategies, self.time_scale):
            self._spawn(name, argv)
        return self

    # -- faults: kill one node, restart it with the same rosrun line ---------------
    def _entry(self, name):
        for i, (n, proc, log) in enumerate(self.procs):
            if n == name:
                return i, proc, log
        raise KeyError(f"no session node {name!r}; nodes: {[n for n, _, _ in self.procs]}")

    def kill(self, name, sig=signal.SIGKILL):
        """Sends `sig` to the process group of session node `name` and reaps it (bounded)."""
        _, proc, _ = self._entry(name)
        if proc.poll() is None:
            os.killpg(proc.pid, sig)
        try:
            proc.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            if not _reaped(proc):
                raise RuntimeError(f"session node {name} did not exit within {EXIT_TIMEOUT:g} s of SIGKILL")

    def nodelets_of(self, manager):
        """Session nodes that load a nodelet into `manager`, in start order."""
        return [n.name for n in session_nodes(self.strategies, self.time_scale) if n.manager == manager]

    def restart(self, name, manager_ready=None):
        """Starts session node `name` again with its rosrun line (log appended). A nodelet
        manager gets its nodelets loaded anew once `manager_ready()` (if given) is true; a
        loader still running from before is stopped first. Returns the names started."""
        argv = dict(session_commands(self.strategies, self.time_scale))[name]
        started = [name]
        self._replace(name, argv)
        nodelets = self.nodelets_of(name)
        if nodelets and manager_ready is not None and not manager_ready():
            raise RuntimeError(f"restarted nodelet manager {name} did not come up; see {self.log_dir / (name + '.log')}")
        for nodelet in nodelets:
            self.kill(nodelet, signal.SIGINT)
            self._replace(nodelet, dict(session_commands(self.strategies, self.time_scale))[nodelet])
            started.append(nodelet)
        return started

    def _replace(self, name, argv):
        i, proc, log = self._entry(name)
        if proc.poll() is None:
            raise RuntimeError(f"session node {name} is still running; kill it first")
        log.close()
        del self.procs[i]
        proc = self._spawn(name, argv, mode="a")
        self.procs.insert(i, self.procs.pop())
        return proc

    def _wait_for_master(self, timeout=30.0):
        import rosgraph
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if rosgraph.is_master_online():
                return
            time.sleep(0.2)
        raise RuntimeError("roscore did not come up; see " + str(self.log_dir / "roscore.log"))

    def dead_nodes(self):
        return [name for name, proc, _ in self.procs if proc.poll() is not None]

    def stop(self):
        for name, proc, log in reversed(self.procs):
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
        deadline = time.monotonic() + 10.0
        stuck = []
        for name, proc, log in reversed(self.procs):
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                if not _reaped(proc):
                    stuck.append(name)
            log.close()
        self.procs = []
        if stuck:
            raise RuntimeError(f"session nodes {stuck} did not exit within {EXIT_TIMEOUT:g} s of SIGKILL")

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
