"""The ROS part of a fault run: a trial driver whose every wait and service call is
bounded and whose failed trials name the dead node that explains them, a graph health
check, and the injector that kills and restarts session nodes on a schedule. The
schedule, the cause naming and the report are in `faults.py` (no rospy)."""
import socket
import threading
import time
from urllib.parse import urlparse

import rosgraph
import rospy

from .causes import ORACLE_UNKNOWN, PICK_CALL_FAILED
from .faults import EXPLAINABLE, name_cause, required_nodes
from .ros_driver import BoundedProxy, CallTimeout, TrialDriver  # noqa: F401 (BoundedProxy: callers import it here)

# Session entries (session.py) that are ROS nodes of their own, by graph name. A nodelet
# entry (a `nodelet load` line) is "up" while its manager publishes the nodelet's topics.
GRAPH_NODES = {"oracle": "/bag_sim_oracle", "detector": "/bag_detector/bag_detector",
               "perception_manager": "/perception_manager", "controller": "/ur5/controller_node"}
MANAGER = "perception_manager"
# s between health checks while a pick runs, and the most the watcher may take to stop after
# it: one check pings at most every watched node at NodeHealth.timeout (0.5 s) each.
HEALTH_PERIOD, HEALTH_JOIN_TIMEOUT = 0.5, 15.0


def _answers(uri, timeout):
    parsed = urlparse(uri)
    try:
        with socket.create_connection((parsed.hostname, parsed.port), timeout=timeout):
            return True
    except OSError:
        return False


class NodeHealth:
    """Which session entries are down, from the master's graph. A SIGKILLed node stays
    registered, so a node counts as up only if its XML-RPC port still accepts a connection."""

    def __init__(self, entries, caller="/trial_driver_health", timeout=0.5):
        self.entries, self.timeout = list(entries), timeout
        self.master = rosgraph.Master(caller)

    def _node_up(self, name):
        try:
            return _answers(self.master.lookupNode(name), self.timeout)
        except (rosgraph.MasterError, OSError):
            return False

    def down(self, entries=None):
        entries = self.entries if entries is None else entries
        manager_up = self._node_up(GRAPH_NODES[MANAGER])
        published = set()
        if manager_up and any(e not in GRAPH_NODES for e in entries):
            pubs, _, _ = self.master.getSystemState()
            published = {topic for topic, nodes in pubs if GRAPH_NODES[MANAGER] in nodes}
        dead = set()
        for entry in entries:
            if entry in GRAPH_NODES:
                up = manager_up if entry == MANAGER else self._node_up(GRAPH_NODES[entry])
            else:
                up = manager_up and any(t.startswith(f"/{entry}/") for t in published)
            if not up:
                dead.add(entry)
        return dead

    def wait_up(self, entries, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if not self.down(entries):
                return True
            time.sleep(0.2)
        return False


def watched_entries(strategies):
    """Session entries the trials of `strategies` depend on (the oracle for every pick)."""
    return sorted(set().union(*(required_nodes(s) for s in strategies)) | {"oracle"})


class FaultTolerantDriver(TrialDriver):
    """TrialDriver that never waits unbounded and loses no row: a trial whose node is down
    gets one row per method with a named cause (faults.name_cause), and the next trial
    runs as soon as the node is back. Times in rows are s since `t0` (time.monotonic)."""

    def __init__(self, strategies, methods=None, pick_timeout=120.0, oracle_wait=10.0, t0=None, **kw):
        super().__init__(strategies, methods, pick_timeout=pick_timeout, **kw)
        self.health = NodeHealth(watched_entries(strategies))
        self.oracle_wait, self.t0 = oracle_wait, time.monotonic() if t0 is None else t0
        self._dead, self._oracle_unknown = set(), None
        self.before_pick = None  # called with the pick's index in its trial (the injector's hook)

    def now(self):
        return round(time.monotonic() - self.t0, 2)

    def wait_for_oracle_scene(self, scene_id, timeout=None):
        try:
            super().wait_for_oracle_scene(scene_id, timeout=self.oracle_wait if timeout is None else timeout)
            self._oracle_unknown = None
        except RuntimeError:
            self._oracle_unknown = scene_id
            self._dead |= self.health.down(["oracle"])

    def _oracle_back(self):
        try:
            super().wait_for_oracle_scene(self._oracle_unknown, timeout=0.0)
        except RuntimeError:
            return False
        self._oracle_unknown = None
        return True

    def collect_poses(self, keys, t_sent, use_arrival=False, keys_for=None):
        answers = super().collect_poses(keys, t_sent, use_arrival=use_arrival, keys_for=keys_for)
        if any(a is None for a in answers.values()):
            self._dead |= self.health.down()
        return answers

    def _watching_health(self, pick):
        """pick() while a thread adds every session entry seen down every HEALTH_PERIOD s: a node
        killed and restarted while the controller waits for it (up to its oracle deadline) still
        explains the pick's failure, which a check after the pick alone would miss."""
        stop = threading.Event()

        def watch():
            while not stop.wait(HEALTH_PERIOD):
                self._dead |= self.health.down()

        watcher = threading.Thread(target=watch, daemon=True)
        watcher.start()
        try:
            return pick()
        finally:
            stop.set()
            watcher.join(HEALTH_JOIN_TIMEOUT)

    def _failed_row(self, row_base, method, cause, detail):
        return dict(row_base, strategy=method, success=False, cause=cause, oracle_cause=cause, lip_success=False,
                    lip_cause=cause, dexnet_success=False, dexnet_cause=cause, detail=detail, attempts=0)

    def pick_each(self, answers, row_base, only=None):
        rows = []
        for method, (strategy, _) in self.methods.items():
            if only is not None and method != only:
                continue
            if self.before_pick is not None:
                self.before_pick(len(rows))
            if answers.get(strategy) is not None and self._oracle_unknown is not None and not self._oracle_back():
                rows.append(self._failed_row(row_base, method, ORACLE_UNKNOWN,
                                             f"the oracle did not learn scene {self._oracle_unknown} in "
                                             f"{self.oracle_wait:g} s; no pick"))
            else:
                try:
                    rows += self._watching_health(lambda: super(FaultTolerantDriver, self).pick_each(
                        answers, row_base, only=method))
                except rospy.ServiceException as e:  # CallTimeout included
                    rows.append(self._failed_row(row_base, method, PICK_CALL_FAILED, f"{type(e).__name__}: {e}"))
            rows[-1]["t_end_s"] = self.now()
            if not rows[-1]["success"] and rows[-1]["cause"] in EXPLAINABLE:
                self._dead |= self.health.down()  # now, while the node that failed it may still be down
        return rows

    def run_trial(self, trial):
        t_start = self.now()
        self._dead, self._oracle_unknown = self.health.down(), None
        try:
            rows, extra = super().run_trial(trial)
        except Exception as e:  # unforeseen: still one row per method, with the error named
            rospy.logerr("trial %s: %s: %s", trial.scene_id, type(e).__name__, e)
            base = dict(trial.as_dict(), scene_id=trial.scene_id)
            rows = [dict(self._failed_row(base, m, "trial_error", f"{type(e).__name__}: {e}"), t_end_s=self.now())
                    for m in self.methods]
            extra = {}
        return self.name_rows(rows, t_start), extra

    def name_rows(self, rows, t_start):
        if any(not r["success"] for r in rows):
            self._dead |= self.health.down()
        for row in rows:
            row.update(t_start_s=t_start, dead_nodes=";".join(sorted(self._dead)))
            if not row["success"]:
                row["cause"], row["detail"] = name_cause(row["cause"], row.get("detail", ""),
                                                         self.methods[row["strategy"]][0], self._dead)
        return rows


class FaultInjector:
    """Kills session nodes (SIGKILL) at their scheduled trial and restarts them with the same
    rosrun line after `down_s`, one thread per fault. events: one dict per fault with
    t_kill, t_restart, t_ready (s since t0; None if it did not happen) and what was restarted."""

    def __init__(self, session, schedule, strategies, t0, ready_timeout=120.0):
        self.session, self.schedule, self.t0 = session, list(schedule), t0
        self.health = NodeHealth(watched_entries(strategies), caller="/fault_injector_health")
        self.ready_timeout = ready_timeout
        self.events, self.threads = [], []
        self._at_pick = []  # (fault, event) waiting for their trial's second pick

    def now(self):
        return round(time.monotonic() - self.t0, 2)

    def before_trial(self, index, scene_id):
        for fault in (f for f in self.schedule if f.trial == index):
            self.join(self.ready_timeout)
            event = dict(fault.as_dict(), scene_id=scene_id, t_kill=None, t_restart=None, t_ready=None,
                         restarted=[], error="")
            self.events.append(event)
            if fault.when == "pick":
                self._at_pick.append((fault, event))
            else:
                self._start(fault, event)

    def before_pick(self, index):
        """The driver's hook: a `when="pick"` fault of this trial starts at its second pick."""
        if index == 1:
            for fault, event in self._at_pick:
                self._start(fault, event)
            self._at_pick = []

    def _start(self, fault, event):
        if fault.delay_s <= 0:
            self._kill(event)
        thread = threading.Thread(target=self._run, args=(fault, event), daemon=True)
        thread.start()
        self.threads.append(thread)

    def _kill(self, event):
        event["t_kill"] = self.now()
        rospy.logwarn("fault run: SIGKILL %s", event["node"])
        self.session.kill(event["node"])

    def _run(self, fault, event):
        try:
            if event["t_kill"] is None:
                time.sleep(fault.delay_s)
                self._kill(event)
            time.sleep(fault.down_s)
            event["t_restart"] = self.now()
            rospy.logwarn("fault run: restarting %s", fault.node)
            event["restarted"] = self.session.restart(
                fault.node, manager_ready=lambda: self.health.wait_up([fault.node], 30.0))
            if self.health.wait_up(event["restarted"], self.ready_timeout):
                event["t_ready"] = self.now()
        except Exception as e:  # reported in the event, the run goes on
            event["error"] = f"{type(e).__name__}: {e}"

    def join(self, timeout):
        deadline = time.monotonic() + timeout
        for thread in self.threads:
            thread.join(max(0.0, deadline - time.monotonic()))
        return not any(t.is_alive() for t in self.threads)
