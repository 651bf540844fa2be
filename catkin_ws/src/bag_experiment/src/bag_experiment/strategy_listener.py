"""What the trial driver reads from the perception nodes and the oracle: each Grasp
nodelet's poses, candidates and seal terms keyed by the cloud's stamp, the controller's
ranked poses, and a pick's outcome under an independent seal model."""
import threading
import time
from types import SimpleNamespace

import rospy
from bag_msgs.msg import GraspCandidates, SealAwareCandidates, StageTrace
from geometry_msgs.msg import PoseStamped

from bag_sim.judge import feedback_outcome

from .presets import predicts_seal


def independent_outcome(verdicts, result, model="lip"):
    """(success, cause) of the pick under an independent model ("lip" or "dexnet"). The
    controller's feedback followed the primary model; under the other model the pick ends at
    the first attempt that is not a seal-stage failure. Without a verdict (the pick failed
    before the seal, e.g. unplannable) every model shares the controller's outcome."""
    judged = [SimpleNamespace(**v[model]) for v in verdicts]
    if not judged:
        return bool(result.success), result.cause
    success, cause, _ = feedback_outcome(judged)
    return success, cause


def is_complete(pose, candidates):
    """Whether a frame's answer is whole: pose and candidates travel on two topics, so both;
    a frame where seal_aware predicts no seal has no pose to wait for."""
    return pose is not None and (candidates is not None or isinstance(pose, NoSealablePatch))


class NoSealablePatch:
    """A frame's answer from a strategy that predicts the seal and predicts that no candidate
    seals: its candidates and their reasons, and no pose."""

    def __init__(self, candidates, terms, latency):
        self.candidates, self.terms, self.latency = candidates, terms, latency

    @property
    def detail(self):
        return "no pose: " + (self.terms.candidates[0].reasons if self.terms.candidates else "no candidates")


def only_valid(candidates, terms):
    """The GraspCandidates of a frame without the candidates their seal terms reject."""
    kept = [c for c, t in zip(candidates.candidates, terms.candidates) if t.valid]
    return GraspCandidates(header=candidates.header, strategy=candidates.strategy, candidates=kept)


class StrategyListener:
    """Poses, candidates and (for a strategy that predicts the seal) seal terms of one Grasp
    nodelet, keyed by the cloud's stamp."""

    def __init__(self, strategy, node):
        self.strategy, self.node = strategy, node
        self.seal = predicts_seal(strategy)
        self.poses, self.candidates, self.terms, self.arrival = {}, {}, {}, {}
        self.lock = threading.Lock()
        rospy.Subscriber(f"/{node}/grasp_pose", PoseStamped, self._on_pose, queue_size=10)
        rospy.Subscriber(f"/{node}/candidates", GraspCandidates, self._on_candidates, queue_size=10)
        if self.seal:
            rospy.Subscriber(f"/{node}/seal_terms", SealAwareCandidates, self._on_terms, queue_size=10)

    def _on_pose(self, msg):
        with self.lock:
            key = msg.header.stamp.to_nsec()
            self.poses[key], self.arrival[key] = msg, time.monotonic()

    def _on_candidates(self, msg):
        with self.lock:
            key = msg.header.stamp.to_nsec()
            self.candidates[key] = msg
            self.arrival.setdefault(key, time.monotonic())

    def _on_terms(self, msg):
        with self.lock:
            self.terms[msg.header.stamp.to_nsec()] = msg

    def get(self, key):
        """(pose, candidates, arrival); for a strategy that predicts the seal the candidates
        are the valid ones, and wait for their terms. pose is a NoSealablePatch when the
        terms reject every candidate (then no pose comes)."""
        with self.lock:
            pose, cands, arrival = self.poses.get(key), self.candidates.get(key), self.arrival.get(key)
            if not self.seal or cands is None:
                return pose, cands, arrival
            terms = self.terms.get(key)
            if terms is None:
                return pose, None, arrival
            if not any(t.valid for t in terms.candidates):
                return NoSealablePatch(cands, terms, None), None, arrival
            return pose, only_valid(cands, terms), arrival

    def answered(self, key):
        """Whether frame `key` has its whole answer here (is_complete)."""
        return is_complete(*self.get(key)[:2])

    def forget_before(self, key):
        with self.lock:
            for d in (self.poses, self.candidates, self.terms, self.arrival):
                for k in [k for k in d if k < key]:
                    del d[k]


class FramesRead:
    """Which node read which frame: bag_perception's nodelets trace every frame they read on
    /perception_trace (stage = node name, stamp = the frame's), whatever the outcome."""

    def __init__(self):
        self.lock, self.seen = threading.Lock(), set()
        rospy.Subscriber("/perception_trace", StageTrace, self._on_trace, queue_size=100)

    def _on_trace(self, msg):
        with self.lock:
            self.seen.add((msg.stage.lstrip("/"), msg.header.stamp.to_nsec()))

    def read(self, node, key):
        with self.lock:
            return (node, key) in self.seen

    def clear(self):
        with self.lock:
            self.seen = set()


def ranked_grasps(candidates):
    """The controller's poses for a ranked GraspCandidates array: each candidate's
    tool_pose (made by bag_perception's approachPose) with the array's header."""
    return [PoseStamped(header=candidates.header, pose=c.tool_pose) for c in candidates.candidates]
