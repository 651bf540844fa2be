"""The trial driver: plays the camera (bag_sim frames on realsense-ros topics, or
`rosbag play` of recorded scenes) and the task sequencer (wait for each strategy's
grasp pose, ask the controller to pick it). Perception, detector, controller and oracle
are the real nodes, connected by ROS topics and services; nothing here grasps."""
import json
import subprocess
import threading
import time

import numpy as np
import rospy
import tf2_ros
from bag_msgs.msg import SceneTruth
from bag_msgs.srv import CheckGrasp, CheckGraspRequest, Pick, PickRanked
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import CameraInfo, Image, PointCloud2
from std_msgs.msg import Empty, String

from bag_sim import ros_io
from bag_sim.camera import d435, render
from bag_sim.camera_pose import scene_camera
from bag_sim.config import load_extrinsics
from bag_sim.scene import build_scene

from .grid import multibag_spec, scene_spec
from .causes import NO_GRASP, NO_SEALABLE_PATCH
from .report import oracle_cause
from .session import CONTROLLER_ORACLE_TIMEOUT, preprocess_node
from .strategy_listener import (FramesRead, NoSealablePatch, StrategyListener, independent_outcome, is_complete,
                                ranked_grasps)

TRUTH_TOPIC = "/scene_truth"
VERDICT_TOPIC = "/bag_sim_oracle/verdicts"
ROSBAG_PLAY_TIMEOUT = 120.0  # s; a recorded scene plays for a few seconds
VIEW_READ_TIMEOUT = 1.0  # s for the fused Preprocess to read a view (~0.1 s; a killed one stays down longer)


class CallTimeout(rospy.ServiceException):
    pass


class BoundedProxy:
    """A rospy ServiceProxy whose call gives up after `timeout` s (rospy has no call timeout)."""

    def __init__(self, proxy, timeout):
        self.proxy, self.timeout = proxy, timeout

    def __call__(self, *args, **kwargs):
        box = {}

        def work():
            try:
                box["value"] = self.proxy(*args, **kwargs)
            except Exception as e:  # handed to the caller below
                box["error"] = e

        worker = threading.Thread(target=work, daemon=True)
        worker.start()
        worker.join(self.timeout)
        if worker.is_alive():
            raise CallTimeout(f"{self.proxy.resolved_name} gave no answer in {self.timeout:g} s")
        if "error" in box:
            raise box["error"]
        return box["value"]


class VerdictLog:
    """The oracle's verdicts of every seal model, in the order the controller asked."""

    def __init__(self):
        self.lock = threading.Lock()
        self.items = []
        rospy.Subscriber(VERDICT_TOPIC, String, self._on_verdict, queue_size=50)

    def _on_verdict(self, msg):
        with self.lock:
            self.items.append(json.loads(msg.data))

    def clear(self):
        with self.lock:
            self.items = []

    def wait(self, count, timeout=2.0):
        end = time.time() + timeout
        while time.time() < end:
            with self.lock:
                if len(self.items) >= count:
                    break
            time.sleep(0.01)
        with self.lock:
            return list(self.items)


class TrialDriver:
    def __init__(self, strategies, methods=None, pick_service="/ur5/pick", oracle_service="/check_grasp",
                 pose_timeout=10.0, width=848, height=480, fused=(), fusion_frames=1, frame_gap=0.3,
                 pick_timeout=120.0, oracle_call_timeout=2.0, camera_pose_model=None):
        """strategies: {perception strategy: Grasp nodelet name}; methods: {method:
        (perception strategy, seal attempts)}, default one attempt per strategy. Strategies
        in `fused` answer the last of `fusion_frames` frames sent `frame_gap` s apart.
        Every service call has a deadline (BoundedProxy): a pick `pick_timeout` s, which
        must exceed each contact's oracle deadline in the controller; an oracle probe
        `oracle_call_timeout` s. camera_pose_model: bag_sim's fixed or drawn camera (default
        physics.yaml's)."""
        self.listeners = {s: StrategyListener(s, n) for s, n in strategies.items()}
        self.methods = methods or {s: (s, 1) for s in strategies}
        most = max(a for _, a in self.methods.values())
        if not pick_timeout > most * CONTROLLER_ORACLE_TIMEOUT:
            raise ValueError(f"pick_timeout {pick_timeout:g} s must exceed {most} contacts x the controller's "
                             f"oracle_timeout {CONTROLLER_ORACLE_TIMEOUT:g} s")
        self.fused, self.fusion_frames, self.frame_gap = set(fused), fusion_frames, frame_gap
        self.fused_inputs, self.reads = {preprocess_node(s) for s in self.fused}, FramesRead()
        self.sent_at = {}
        self._exclusion_pubs = {}
        self.pose_timeout = pose_timeout
        self.width, self.height, self.camera_pose_model = width, height, camera_pose_model
        self.cam = scene_camera(0, width, height, model=camera_pose_model)
        self.pubs = {topic: rospy.Publisher(topic, PointCloud2 if topic == ros_io.TOPICS["points"] else
                                            (Image if "image" in topic else CameraInfo),
                                            queue_size=2)
                     for topic in (ros_io.TOPICS["color"], ros_io.TOPICS["info"], ros_io.TOPICS["points"],
                                   ros_io.TOPICS["depth"], ros_io.TOPICS["depth_info"])}
        self.truth_pub = rospy.Publisher(TRUTH_TOPIC, SceneTruth, queue_size=1, latch=True)
        self.static_tf = tf2_ros.StaticTransformBroadcaster()
        self.static_tf.sendTransform(ros_io.tf_static_msg(self.cam, rospy.Time.now().to_sec()).transforms)
        rospy.wait_for_service(pick_service, timeout=60.0)
        rospy.wait_for_service(oracle_service, timeout=60.0)
        self.pick = BoundedProxy(rospy.ServiceProxy(pick_service, Pick), pick_timeout)
        ranked = pick_service.rsplit("/", 1)[0] + "/pick_ranked"
        self.pick_ranked = BoundedProxy(rospy.ServiceProxy(ranked, PickRanked), pick_timeout) if most > 1 else None
        self.oracle = BoundedProxy(rospy.ServiceProxy(oracle_service, CheckGrasp), oracle_call_timeout)
        self.verdict_log = VerdictLog()

    def wait_for_oracle_scene(self, scene_id, timeout=30.0):
        """The oracle rebuilds meshes from the truth message (seconds on its first one);
        a pick must not reach it before. A probe far above the table asks nothing of the
        bag and fails only while the scene is unknown (or the probe gets no answer)."""
        probe = CheckGraspRequest(scene_id=scene_id, push_depth=0.0, transport_time=0.0)
        probe.cup_center.z, probe.approach.z = 5.0, 1.0
        deadline = time.monotonic() + timeout
        while True:
            try:
                self.oracle(probe)
                return
            except rospy.ServiceException:  # CallTimeout included
                if time.monotonic() > deadline or rospy.is_shutdown():
                    raise RuntimeError(f"oracle never learned scene {scene_id} within {timeout:g} s")
                time.sleep(0.05)

    def wait_for_subscribers(self, timeout=60.0, colour=True):
        """The camera topics need their consumers before the first frame is worth sending.
        colour: a node reads the colour image (the detector); without one only the cloud's."""
        deadline = time.monotonic() + timeout
        points = self.pubs[ros_io.TOPICS["points"]]
        color = self.pubs[ros_io.TOPICS["color"]]
        while time.monotonic() < deadline and not rospy.is_shutdown():
            # One connection per subscribing process: the nodelet manager, the detector.
            if points.get_num_connections() >= 1 and (color.get_num_connections() >= 1 or not colour):
                return True
            time.sleep(0.2)
        return False

    # -- one scene --------------------------------------------------------------
    def use_scene_camera(self, scene):
        """The camera of `scene` (camera_pose.scene_camera of its seed); a camera that moved
        is announced on /tf_static before the scene's truth, so perception transforms the
        scene's frames with it (the oracle's scene rebuild gives the tf time to arrive)."""
        cam = scene_camera(scene.spec["seed"], self.width, self.height, model=self.camera_pose_model)
        if not (cam.T_base_link == self.cam.T_base_link).all():
            self.static_tf.sendTransform(ros_io.tf_static_msg(cam, rospy.Time.now().to_sec()).transforms)
        self.cam = cam
        return cam

    def use_recorded_camera(self, tf_message):
        """The camera a rosbag recorded on /tf_static; this driver's own latched /tf_static is
        set to the same transforms, so perception sees one camera whichever message it keeps."""
        ex = ros_io.extrinsics_from_tf(tf_message.transforms, load_extrinsics())
        if not np.allclose(ex["T_base_link"], self.cam.T_base_link, atol=1e-9):
            self.static_tf.sendTransform(tf_message.transforms)
            self.cam = d435(self.width, self.height, extrinsics=ex)
        return self.cam

    def publish_scene(self, scene_id, scene, seed):
        """Announces the scene (camera, truth), renders its first frame while the oracle rebuilds
        the scene, publishes it once the oracle knows it. Returns (frame, (stamp, t_sent))."""
        cam = self.use_scene_camera(scene)
        self.truth_pub.publish(ros_io.truth_msg(scene, scene_id, rospy.Time.now().to_sec()))
        frame = render(scene, cam, seed=seed)
        self.wait_for_oracle_scene(scene_id)
        return frame, self.publish_frame(frame)

    def send_frames(self, scene_id, scene, seed, fused):
        """The scene's first frame and, when `fused`, its further noisy views. Each further
        view is rendered, then sent once every strategy answered the first frame and the
        fused ones the view before (or frame_gap s after the render), and once the fused
        Preprocess read the view before (or VIEW_READ_TIMEOUT s): none is lost in its queue.
        Returns (first frame, stamps sent, t_sent of the first)."""
        self.reads.clear()
        frame, (key, t_sent) = self.publish_scene(scene_id, scene, seed)
        keys = [key]
        for i in range(1, self.fusion_frames if fused else 1):
            view = render(scene, self.cam, seed=seed * 1000 + i)
            needed = {s: keys[-1] if s in self.fused else key for s in self.listeners}
            self.wait_until(lambda: all(self.listeners[s].answered(k) for s, k in needed.items()), self.frame_gap)
            # The fused Preprocess holds one waiting frame: it must have read the view before
            # (it traces every frame it read, whatever the outcome), or that view is lost.
            last = keys[-1]
            self.wait_until(lambda: all(self.reads.read(node, last) for node in self.fused_inputs), VIEW_READ_TIMEOUT)
            keys.append(self.publish_frame(view)[0])
        return frame, keys, t_sent

    def wait_until(self, ready, timeout):
        """True once ready(); False after `timeout` s."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if ready():
                return True
            time.sleep(0.005)
        return False
    def publish_frame(self, frame):
        stamp = rospy.Time.now()
        msgs = ros_io.frame_msgs(frame, stamp.to_sec())
        t_sent = time.monotonic()
        for topic, msg in msgs.items():
            self.pubs[topic].publish(msg)
        self.sent_at[stamp.to_nsec()] = t_sent
        return stamp.to_nsec(), t_sent

    def collect_poses(self, keys, t_sent, use_arrival=False, keys_for=None):
        """Waits until every strategy answered one of the frame stamps `keys` (or timeout).
        Returns {strategy: (pose, candidates, latency_ms)} with None for no answer.
        Latency runs from t_sent, just before this driver published the frame; for
        replayed bags (rosbag play sends them) it is not known and left None."""
        deadline = time.monotonic() + self.pose_timeout
        results, pose_only = {}, {}
        while time.monotonic() < deadline and not rospy.is_shutdown():
            for s, listener in self.listeners.items():
                if s in results:
                    continue
                for key in (keys_for or {}).get(s, keys):
                    pose, cands, arrival = listener.get(key)
                    if pose is None:
                        continue
                    latency = None if use_arrival else 1000.0 * (arrival - self.sent_at.get(key, t_sent))
                    if is_complete(pose, cands):
                        results[s] = (pose, cands, latency)
                    else:
                        pose_only[s] = (pose, None, latency)
                    break
            if len(results) == len(self.listeners):
                break
            time.sleep(0.01)
        for s, answer in pose_only.items():
            results.setdefault(s, answer)
        return {s: results.get(s) for s in self.listeners}

    def pick_each(self, answers, row_base, only=None):
        rows = []
        for method, (strategy, attempts) in self.methods.items():
            if only is not None and method != only:
                continue
            answer = answers.get(strategy)
            row = dict(row_base, strategy=method)
            if answer is None or isinstance(answer[0], NoSealablePatch):
                cause = NO_GRASP if answer is None else NO_SEALABLE_PATCH
                row.update(success=False, cause=cause, oracle_cause=cause, lip_success=False, lip_cause=cause,
                           dexnet_success=False, dexnet_cause=cause,
                           detail="no grasp pose from perception in time" if answer is None else answer[0].detail,
                           attempts=0, perception_latency_ms=None if answer is None or answer[2] is None
                           else round(answer[2], 1))
                rows.append(row)
                continue
            pose, cands, latency = answer
            self.verdict_log.clear()
            # perception's estimate of the bag's mass sizes the carry (0: none, the controller's worst case)
            mass = float(cands.bag_mass) if cands is not None else 0.0
            if attempts > 1 and cands is not None and cands.candidates:
                result = self.pick_ranked(grasps=ranked_grasps(cands), max_seal_attempts=attempts, bag_mass=mass).result
            else:
                result = self.pick(grasp=pose, fallbacks=[], bag_mass=mass).result
            p, q = pose.pose.position, pose.pose.orientation
            verdicts = self.verdict_log.wait(int(result.attempts)) if result.attempts > 0 else []
            for model in ("lip", "dexnet"):
                ok, why = independent_outcome(verdicts, result, model)
                row.update({model + "_success": ok, model + "_cause": "" if ok else why})
            row.update(success=result.success, cause=result.cause, detail=result.detail,
                       oracle_cause=oracle_cause(result),
                       x=p.x, y=p.y, z=p.z, qx=q.x, qy=q.y, qz=q.z, qw=q.w,
                       perception_latency_ms=None if latency is None else round(latency, 1),
                       cycle_time_s=round(result.cycle_time, 2), attempts=result.attempts,
                       bag_mass_estimate=round(mass, 3), carry_speed_scale=result.carry_speed_scale)
            rows.append(row)
        return rows

    def run_trial(self, trial):
        spec = scene_spec(trial)
        scene = build_scene(spec)
        # Fused strategies need several noisy views of the same static scene.
        frame, keys, t_sent = self.send_frames(trial.scene_id, scene, trial.seed, bool(self.fused))
        key = keys[0]
        keys_for = {s: [keys[-1]] if s in self.fused else [key] for s in self.listeners}
        answers = self.collect_poses([key], t_sent, keys_for=keys_for)
        for listener in self.listeners.values():
            listener.forget_before(keys[-1] + 1)
        self.sent_at.clear()
        rows = self.pick_each(answers, dict(trial.as_dict(), scene_id=trial.scene_id))
        return rows, dict(frame=frame, scene=scene, answers=answers)

    def perceive(self, scene_id, scene, strategy, seed):
        """One perception of `scene` by `strategy` (its fused frames included)."""
        _, keys, t_sent = self.send_frames(scene_id, scene, seed, strategy in self.fused)
        key = keys[0]
        answer = self.collect_poses([key], t_sent, keys_for={s: [keys[-1]] for s in self.listeners})[strategy] \
            if strategy in self.fused else self.collect_poses([key], t_sent)[strategy]
        for listener in self.listeners.values():
            listener.forget_before(keys[-1] + 1)
        self.sent_at.clear()
        return answer

    def exclusion_publishers(self, strategy):
        """(exclude, clear_exclusions) publishers of the Preprocess nodelet feeding `strategy`."""
        node = preprocess_node(strategy)
        if node not in self._exclusion_pubs:
            self._exclusion_pubs[node] = (rospy.Publisher(f"/{node}/exclude", PointStamped, queue_size=10),
                                          rospy.Publisher(f"/{node}/clear_exclusions", Empty, queue_size=1))
            deadline = time.monotonic() + 10.0
            while any(p.get_num_connections() == 0 for p in self._exclusion_pubs[node]):
                if time.monotonic() > deadline:
                    raise RuntimeError(f"/{node} does not subscribe to its exclusion topics")
                time.sleep(0.05)
        return self._exclusion_pubs[node]

    def clear_table(self, trial, method, max_picks_per_bag=2):
        """Picks the bags of a multi-bag scene one after another with `method`, perceiving
        anew after each pick, until the table is empty or perception finds no bag left.
        A picked bag leaves the scene (the one whose centre of mass is nearest the grasp);
        a failed pick leaves it as it was, and after max_picks_per_bag failed picks on one
        bag the task passes over it: its grasp point goes to the Preprocess nodelet's
        `~exclude`, so the next perception takes the largest other bag."""
        import numpy as np
        strategy, attempts = self.methods[method]
        exclude, clear = self.exclusion_publishers(strategy)

        def tell_perception(publisher, msg):
            publisher.publish(msg)
            time.sleep(0.1)  # another topic than the frames: let it arrive before the next frame

        tell_perception(clear, Empty())
        spec = multibag_spec(trial)
        picks, failures = [], {}
        for k in range(max_picks_per_bag * trial.n_bags):
            if not spec["bags"]:
                break
            scene = build_scene(spec)
            scene_id = f"{trial.scene_id}_k{k}"
            answer = self.perceive(scene_id, scene, strategy, seed=trial.seed * 10 + k)
            if answer is None:
                break
            row = self.pick_each({strategy: answer}, dict(scene_id=scene_id), only=method)[0]
            row.update(n_bags=trial.n_bags, bags_left=len(spec["bags"]), pick=k)
            picks.append(row)
            if row.get("x") is None or row.get("y") is None:
                continue
            grasp = np.array([row["x"], row["y"]])
            nearest = int(np.argmin([np.linalg.norm(b.com_world[:2] - grasp) for b in scene.bags]))
            if row["success"]:
                spec = dict(spec, bags=[b for i, b in enumerate(spec["bags"]) if i != nearest])
                continue
            bag_id = spec["bags"][nearest]["seed"]
            failures[bag_id] = failures.get(bag_id, 0) + 1
            if failures[bag_id] >= max_picks_per_bag:
                point = PointStamped()
                point.header.frame_id = answer[0].header.frame_id
                point.header.stamp = rospy.Time(0)
                point.point.x, point.point.y, point.point.z = row["x"], row["y"], row["z"]
                tell_perception(exclude, point)
                row["passed_over"] = True
        clear.publish(Empty())
        return picks, len(spec["bags"])

    def run_rosbag(self, bag_path, rosbag_args=()):
        """Replays one recorded scene with `rosbag play` and picks it with every strategy."""
        import rosbag
        with rosbag.Bag(bag_path) as bag:
            keys = [m.header.stamp.to_nsec() for _, m, _ in bag.read_messages(topics=[ros_io.TOPICS["points"]])]
            truth = next(m for _, m, _ in bag.read_messages(topics=[ros_io.TOPICS["truth"]]))
            colour = {m.header.stamp.to_nsec(): m for _, m, _ in bag.read_messages(topics=[ros_io.TOPICS["color"]])}
            tf = next(m for _, m, _ in bag.read_messages(topics=[ros_io.TOPICS["tf_static"]]))
        self.use_recorded_camera(tf)
        t_sent = time.monotonic()
        # -d: rosbag play advertises anew each time; give subscribers time to connect.
        subprocess.run(["rosbag", "play", "-q", "-d", "1.5", bag_path, f"{ros_io.TOPICS['truth']}:={TRUTH_TOPIC}",
                        *rosbag_args], check=True, timeout=ROSBAG_PLAY_TIMEOUT)
        self.wait_for_oracle_scene(truth.scene_id)
        answers = self.collect_poses(keys, t_sent, use_arrival=True)
        spec = json.loads(truth.spec_json)
        row_base = dict(scene_id=truth.scene_id, seed=spec.get("seed", ""), bag=bag_path)
        rows = self.pick_each(answers, row_base)
        return rows, dict(scene=build_scene(spec), colour=colour, answers=answers, camera=self.cam)
