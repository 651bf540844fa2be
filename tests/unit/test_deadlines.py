"""Every call and wait in the controller (ur5_suction_control: core, backends, node) and in
the experiment session (bag_experiment: session, trial drivers) has a deadline and a named
cause. The call sites are scanned from the sources: one that is not in REVIEWED fails
here until it is reviewed with its deadline, and each reviewed one must still find its
deadline in the source (one test per call site). Fixed sleeps (`time.sleep(0.05)`) are
bounded by their argument and not listed. Behaviour: a service that never answers gives
a named error within its deadline (the controller's own: test_deadlines.cpp and the
controller_sim rostest)."""
import re
import threading
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "catkin_ws" / "src"
UR = "ur5_suction_control/src/"
EXP = "bag_experiment/src/bag_experiment/"
CPP_FILES = [UR + f for f in ("pick_run.cpp", "pick_sequence.cpp", "sim_backend.cpp", "vacuum_switch.cpp",
                              "urscript_backend.cpp", "ros/controller_node.cpp", "ros/oracle_client.cpp",
                              "ros/sim_pacing.cpp", "ros/pick_service.cpp", "ros/state_publisher.cpp",
                              "ros/node_params.cpp")]
PY_FILES = [EXP + f for f in ("session.py", "ros_driver.py", "strategy_listener.py", "fault_driver.py", "multibag.py")]
CPP_WAIT = re.compile(r"waitFor\w*\(|\.call\(|\bsleep\(|sleep_for\(|wait_for\(|\.wait\(|::recv\(|::poll\(|"
                      r"::connect\(|::send\(|\.join\(|waitForShutdown|lookupTransform\(|^\s*while \(")
PY_WAIT = re.compile(r"wait_for_service\(|wait_for_message\(|\.wait\(|subprocess\.\w+\(|\.communicate\(|"
                     r"(?<!['\"])(?<!pathsep)\.join\(|ServiceProxy\(|\.acquire\(|^\s*while ")

# (file, the call site (regex on its line), its deadline (regex on the file), the named
# cause or error when the deadline passes).
REVIEWED = [
    # -- the controller's core
    (UR + "pick_run.cpp", r"while \(!isTerminal\(s\)\)", r"out_\.seal_attempts < max_contacts_",
     "every state is bounded; the only cycle (retry) is bounded by max_seal_attempts"),
    (UR + "pick_run.cpp", r"while \(pressure_ < pc_\.seal_pressure_threshold", r"b_\.now\(\) - tw < pc_\.seal_timeout",
     "pick.seal_timeout: no_seal / timeout"),
    (UR + "pick_run.cpp", r"b_\.wait\(std::min\(b_\.pollPeriod\(\), pc_\.seal_timeout",
     r"pc_\.seal_timeout - \(b_\.now\(\) - tw\)", "one poll period, within pick.seal_timeout"),
    (UR + "pick_run.cpp", r"while \(cup_pressure >= pc_\.release_pressure", r"b_\.now\(\) - t0 < pc_\.release_time",
     "pick.release_time: vacuum_fault, the arm stays over the bin"),
    (UR + "pick_run.cpp", r"b_\.wait\(std::min\(b_\.pollPeriod\(\), pc_\.release_time",
     r"pc_\.release_time - \(b_\.now\(\) - t0\)", "one poll period, within pick.release_time"),
    (UR + "sim_backend.cpp", r"while \(left > 1e-12\)", r"left -= dt", "simulated seconds asked for"),
    (UR + "vacuum_switch.cpp", r"Status VacuumSwitch::send", r"b\.setVacuum\(on\)",
     "not a wait: the backend's setVacuum (sim: the oracle's deadline in the node)"),
    # -- the URScript backend
    (UR + "urscript_backend.cpp", r"::connect\(fd", r"::poll\(&pf, 1, static_cast<int>\(timeout_s \* 1000\)\)",
     "non-blocking connect, polled for timeout_s: link down (backend_error)"),
    (UR + "urscript_backend.cpp", r"::poll\(&pf, 1", r"timeout_s \* 1000", "connect timeout_s"),
    (UR + "urscript_backend.cpp", r"while \(got < n\)", r"> idle_s\) return false",
     "SO_RCVTIMEO 0.2 s per recv, state_timeout without data: link down, reconnect"),
    (UR + "urscript_backend.cpp", r"::recv\(fd", r"SO_RCVTIMEO", "SO_RCVTIMEO 0.2 s"),
    (UR + "urscript_backend.cpp", r"::send\(script_fd_", r"SO_SNDTIMEO, &send_tv",
     "SO_SNDTIMEO 1 s: backend_error"),
    (UR + "urscript_backend.cpp", r"rt_thread_\.join\(\)", r"stop_ = true",
     "the state thread polls stop_ between recvs of 0.2 s"),
    (UR + "urscript_backend.cpp", r"while \(!stop_\) \{", r"stop_ = true", "until the backend is destroyed"),
    (UR + "urscript_backend.cpp", r"while \(!stop_ && std::chrono::steady_clock::now\(\) < end\)",
     r"now\(\) < end", "the back-off interval"),
    (UR + "urscript_backend.cpp", r"sleep_for\(std::chrono::milliseconds\(10\)\)", r"now\(\) < end",
     "a step of the back-off wait"),
    (UR + "urscript_backend.cpp", r"while \(std::chrono::steady_clock::now\(\) < end\) \{", r"timeout_s",
     "waitForState(timeout_s): false (the node: robot_host unreachable)"),
    (UR + "urscript_backend.cpp", r"bool UrScriptBackend::waitForState\(double timeout_s\)", r"timeout_s",
     "the definition of waitForState (its loop is below)"),
    (UR + "urscript_backend.cpp", r"sleep_for\(std::chrono::milliseconds\(5\)\)", r"waitForState\(double timeout_s\)",
     "a step of waitForState"),
    (UR + "urscript_backend.cpp", r"while \(true\) \{", r"clock\.progress > timeout",
     "motion timeout in scaled time (wall time at most timeout / min_speed_scaling): timeout; "
     "scaling stalled: speed_scaling_stalled; stale state: state_lost"),
    (UR + "urscript_backend.cpp", r"sleep_for\(std::chrono::milliseconds\(4\)\)", r"clock\.progress > timeout",
     "a step of the motion wait"),
    (UR + "urscript_backend.cpp", r"sleep_for\(std::chrono::duration<double>\(seconds\)\)",
     r"void UrScriptBackend::wait\(double seconds\)", "the seconds asked for (poll period, release_time)"),
    # -- the controller node
    (UR + "ros/controller_node.cpp", r"ur->waitForState\(5\.0\)", r"within 5 s", "~robot_host unreachable: exit"),
    (UR + "ros/oracle_client.cpp", r"oracle_calls_\.call\(", r"\},\s*timeout, reply\)",
     "~oracle_timeout: oracle_timeout (DeadlineCaller)"),
    (UR + "ros/oracle_client.cpp", r"client\.waitForExistence\(ros::Duration\(timeout\)\)", r"oracle_calls_\.call\(",
     "on the DeadlineCaller's worker: ~oracle_timeout"),
    (UR + "ros/oracle_client.cpp", r"client\.call\(srv\)", r"oracle_calls_\.call\(",
     "on the DeadlineCaller's worker: ~oracle_timeout"),
    (UR + "ros/sim_pacing.cpp", r"\(target - now\)\.sleep\(\)", r"\(s\.t - sim_t0_\) / time_scale_",
     "one sim step paced to wall time (dt / ~time_scale)"),
    (UR + "ros/pick_service.cpp", r"tf_buffer_\.lookupTransform\(", r"ros::Duration\(tf_timeout_\)",
     "~tf_timeout: invalid_input"),
    (UR + "ros/controller_node.cpp", r"ros::waitForShutdown\(\)", r"AsyncSpinner",
     "the node's life, not a wait for an answer"),
    # -- the experiment session
    (EXP + "session.py", r"proc\.wait\(timeout=EXIT_TIMEOUT\)", r"EXIT_TIMEOUT = ", "RuntimeError naming the node"),
    (EXP + "session.py", r"proc\.wait\(timeout=10\.0\)", r"except subprocess\.TimeoutExpired",
     "SIGKILL, then EXIT_TIMEOUT: RuntimeError naming the node"),
    (EXP + "session.py", r"proc\.wait\(timeout=max\(0\.1, deadline", r"deadline = time\.monotonic\(\) \+ 10\.0",
     "10 s for all, then SIGKILL and EXIT_TIMEOUT: RuntimeError naming the nodes"),
    (EXP + "session.py", r"while time\.monotonic\(\) < deadline:", r"roscore did not come up", "RuntimeError"),
    (EXP + "session.py", r"subprocess\.Popen\(", r"subprocess\.Popen\(argv", "not a wait: starts a node"),
    (EXP + "session.py", r"subprocess\.TimeoutExpired", r"TimeoutExpired", "the deadline's exception, not a call"),
    (EXP + "ros_driver.py", r"worker\.join\(self\.timeout\)", r"raise CallTimeout",
     "BoundedProxy: CallTimeout naming the service"),
    (EXP + "ros_driver.py", r"while time\.time\(\) < end:", r"def wait\(self, count, timeout=2\.0\)",
     "VerdictLog.wait: the verdicts that came (fewer)"),
    (EXP + "ros_driver.py", r"while True:", r"raise RuntimeError\(f\"oracle never learned scene",
     "wait_for_oracle_scene: RuntimeError"),
    (EXP + "ros_driver.py", r"while time\.monotonic\(\) < deadline and not rospy\.is_shutdown\(\):",
     r"deadline = time\.monotonic\(\) \+ (timeout|self\.pose_timeout)",
     "wait_for_subscribers: False; collect_poses: None (no_grasp); wait_answered: False (the next view "
     "goes frame_gap s after its render)"),
    (EXP + "ros_driver.py", r"while any\(p\.get_num_connections\(\) == 0", r"does not subscribe to its exclusion topics",
     "RuntimeError after 10 s"),
    (EXP + "ros_driver.py", r"rospy\.wait_for_service\((pick|oracle)_service, timeout=60\.0\)", r"timeout=60\.0",
     "rospy.ROSException naming the service"),
    (EXP + "ros_driver.py", r"BoundedProxy\(rospy\.ServiceProxy\(", r"class BoundedProxy",
     "pick_timeout / oracle_call_timeout: CallTimeout"),
    (EXP + "ros_driver.py", r"self\.verdict_log\.wait\(", r"def wait\(self, count, timeout=2\.0\)", "2 s"),
    (EXP + "ros_driver.py", r"subprocess\.run\(\[\"rosbag\", \"play\"", r"check=True, timeout=ROSBAG_PLAY_TIMEOUT\)",
     "subprocess.TimeoutExpired naming the command"),
    (EXP + "multibag.py", r"subprocess\.Popen\(argv", r"def start_part", "not a wait: starts a part"),
    (EXP + "multibag.py", r"subprocess\.TimeoutExpired", r"TimeoutExpired", "the deadline's exception, not a call"),
    (EXP + "multibag.py", r"proc\.wait\(timeout=STOP_TIMEOUT\)", r"STOP_TIMEOUT = ", "SIGKILL after STOP_TIMEOUT"),
    (EXP + "multibag.py", r"while waiting or running:", r"time\.monotonic\(\) - started > timeout",
     "each part's PART_TIMEOUT: the others stopped, RuntimeError naming its log"),
    (EXP + "multibag.py", r"while waiting and len\(running\) < jobs:", r"waiting\.pop\(0\)",
     "not a wait: starts the next parts"),
    (EXP + "fault_driver.py", r"while time\.monotonic\(\) < deadline and not rospy\.is_shutdown\(\):",
     r"deadline = time\.monotonic\(\) \+ timeout", "NodeHealth.wait_up: False"),
    (EXP + "fault_driver.py", r"self\.join\(self\.ready_timeout\)", r"ready_timeout=120\.0", "the injector's ready_timeout"),
    (EXP + "fault_driver.py", r"thread\.join\(max\(0\.0, deadline", r"deadline = time\.monotonic\(\) \+ timeout",
     "FaultInjector.join(timeout)"),
    (EXP + "fault_driver.py", r"while not stop\.wait\(HEALTH_PERIOD\):", r"HEALTH_PERIOD, HEALTH_JOIN_TIMEOUT = 0\.5",
     "the pick's end (stop.set)"),
    (EXP + "fault_driver.py", r"watcher\.join\(HEALTH_JOIN_TIMEOUT\)", r"HEALTH_JOIN_TIMEOUT = 0\.5, 15\.0",
     "HEALTH_JOIN_TIMEOUT: the daemon watcher is left behind"),
]


def _code(path):
    text = (SRC / path).read_text()
    if path.endswith(".py"):
        return text, [re.sub(r"#.*", "", line) for line in text.splitlines()]
    return text, [re.sub(r"//.*", "", line) for line in text.splitlines()]


def call_sites():
    """(file, line number, line) of every call or wait the scanners find."""
    found = []
    for path in CPP_FILES + PY_FILES:
        pattern = PY_WAIT if path.endswith(".py") else CPP_WAIT
        for i, line in enumerate(_code(path)[1], 1):
            if pattern.search(line):
                found.append((path, i, line.strip()))
    return found


def test_the_scanner_finds_the_calls_that_matter():
    lines = [line for _, _, line in call_sites()]
    assert any("client.call(srv)" in line for line in lines)
    assert any("rospy.wait_for_service(pick_service" in line for line in lines)
    assert len(lines) >= 40


def test_every_call_site_is_reviewed():
    unreviewed = [f"{path}:{n}: {line}" for path, n, line in call_sites()
                  if not any(p == path and re.search(call, line) for p, call, _, _ in REVIEWED)]
    assert unreviewed == [], "a call or wait without a reviewed deadline"


@pytest.mark.parametrize("path,call,deadline,cause", REVIEWED, ids=[f"{p.split('/')[-1]}:{c}" for p, c, _, _ in REVIEWED])
def test_call_site_keeps_its_deadline(path, call, deadline, cause):
    text, lines = _code(path)
    assert any(re.search(call, line) for line in lines), f"no call site {call!r} in {path} any more: review REVIEWED"
    assert re.search(deadline, text, flags=re.S), f"{path}: the deadline of {call!r} ({cause}) is gone"
    assert cause


class _NeverAnswers:
    resolved_name = "/never"

    def __init__(self):
        self.release = threading.Event()

    def __call__(self, *args, **kwargs):
        self.release.wait()


def test_a_pick_service_that_never_answers_is_a_named_timeout():
    from bag_experiment.ros_driver import BoundedProxy, CallTimeout
    proxy = _NeverAnswers()
    t0 = time.monotonic()
    with pytest.raises(CallTimeout, match="/never gave no answer in 0.3 s"):
        BoundedProxy(proxy, 0.3)(grasp=None)
    assert 0.3 <= time.monotonic() - t0 < 1.0
    proxy.release.set()


def test_the_trial_driver_bounds_every_proxy_it_calls():
    """TrialDriver's pick, pick_ranked and oracle are BoundedProxy, with a pick deadline
    above every contact's oracle deadline in the controller."""
    import bag_experiment.ros_driver as rd
    from bag_experiment.session import CONTROLLER_ORACLE_TIMEOUT, session_commands
    src = (SRC / EXP / "ros_driver.py").read_text()
    init = src[src.index("class TrialDriver"):src.index("def wait_for_oracle_scene")]
    assert re.findall(r"self\.(\w+) = BoundedProxy\(", init) == ["pick", "pick_ranked", "oracle"]
    assert "rospy.ServiceProxy(" not in init.replace("BoundedProxy(rospy.ServiceProxy(", "")
    controller = dict(session_commands(["ascc"], 20.0))["controller"]
    assert f"_oracle_timeout:={CONTROLLER_ORACLE_TIMEOUT}" in controller
    driver = rd.TrialDriver.__new__(rd.TrialDriver)
    with pytest.raises(ValueError, match="must exceed 3 contacts"):
        rd.TrialDriver.__init__(driver, {}, {"m": ("ascc", 3)}, pick_timeout=3 * CONTROLLER_ORACLE_TIMEOUT)
