"""make bench-stream's goals table from the deployed runs, without ROS: each goal is met
exactly when its measured figure is on the right side of its bound."""
import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "catkin_ws/src/bag_perception/scripts/bench_stream.py"


def _bench_stream():
    spec = importlib.util.spec_from_file_location("bench_stream", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _stage(rate, dropped, p50, p99):
    return {"answered_rate_hz": rate, "dropped": dropped, "latency_ms_p50": p50, "latency_ms_p99": p99}


def _results(bs, ne_dropped=0, sa_p99=40.0):
    stages = {"NE": _stage(30.0, ne_dropped, 15.0, 20.0), "ZE": _stage(30.0, 0, 15.0, 20.0),
              "ASCC": _stage(30.0, 0, 18.0, 25.0), "YG": _stage(30.0, 0, 28.0, 36.0),
              "SA": _stage(30.0, 0, 22.0, sa_p99)}
    nodes = {s[0]: s[1] for s in bs.STRATEGIES}
    return {bs.deployed_name(k): {"stages": {f"/{nodes[k]}": v}} for k, v in stages.items()}


CORE = {"normal_error": 12.0, "z_error": 12.0, "ascc": 15.0, "seal_aware": 20.0}


def _verdicts(lines):
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines if line.startswith("| ")]
    return {goal: met for goal, _, met in rows[1:]}


def test_each_goal_is_judged_from_its_own_figure():
    bs = _bench_stream()
    verdicts = _verdicts(bs.goal_lines(_results(bs), CORE, chain_ratio=30.0))
    assert verdicts["NE: 30 Hz sustained, zero drops"] == "yes"
    assert verdicts["YG: frame-to-pose p99 < 33 ms"] == "no"  # 36 ms
    assert verdicts["SA: frame-to-pose p99 < 50 ms"] == "yes"  # its own bound
    assert verdicts["NE: p50 ≤ 1.5× the core time"] == "yes"  # 15 / 12 = 1.25
    assert verdicts["end to end ≥ 2× faster than the pcl_ros chain (p50)"] == "yes"


def test_a_drop_a_slow_tail_or_a_slow_anchor_ratio_fails_its_goal():
    bs = _bench_stream()
    verdicts = _verdicts(bs.goal_lines(_results(bs, ne_dropped=1, sa_p99=51.0), {**CORE, "ascc": 11.0},
                                       chain_ratio=1.9))
    assert verdicts["NE: 30 Hz sustained, zero drops"] == "no"
    assert verdicts["SA: frame-to-pose p99 < 50 ms"] == "no"
    assert verdicts["ASCC: p50 ≤ 1.5× the core time"] == "no"  # 18 / 11 = 1.64
    assert verdicts["end to end ≥ 2× faster than the pcl_ros chain (p50)"] == "no"


def test_a_missing_run_is_not_met():
    bs = _bench_stream()
    results = _results(bs)
    del results[bs.deployed_name("ZE")]
    verdicts = _verdicts(bs.goal_lines(results, CORE, chain_ratio=float("nan")))
    assert verdicts["ZE: 30 Hz sustained, zero drops"] == "no"
    assert verdicts["ZE: frame-to-pose p99 < 33 ms"] == "no"
    assert verdicts["ZE: p50 ≤ 1.5× the core time"] == "no"
    assert verdicts["end to end ≥ 2× faster than the pcl_ros chain (p50)"] == "no"


def test_the_paced_core_is_reported_beside_the_back_to_back_reference():
    bs = _bench_stream()
    note = bs.paced_core_note({**CORE, "paced": {"normal_error": 14.0, "z_error": 13.5, "ascc": 17.0,
                                                 "seal_aware": 23.0}})
    assert "NE 14.0 vs 12.0 ms" in note
    assert "ASCC 17.0 vs 15.0 ms" in note
    assert "SA 23.0 vs 20.0 ms" in note
