"""make bench-cycle's lower bound (TOPP-RA) against closed-form time-optimal durations."""
import importlib.util
import os

import pytest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "bench_cycle.py")
spec = importlib.util.spec_from_file_location("bench_cycle", SCRIPT)
bench_cycle = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench_cycle)

LIMITS = {"max_velocity": [3.0] * 6, "max_acceleration": [5.0] * 6, "max_jerk": [100.0] * 6,
          "max_tcp_speed": 0.5, "max_tcp_acceleration": 2.25}


def test_joint_move_bound_is_the_velocity_acceleration_trapezoid():
    # 2 rad on joint 1 at 3 rad/s and 5 rad/s^2: d / v + v / a = 0.667 + 0.6 s.
    seg = {"name": "place", "cartesian": False, "path": [[0.0] * 6, [2.0] + [0.0] * 5]}
    assert bench_cycle.lower_bound(seg, LIMITS) == pytest.approx(2.0 / 3.0 + 3.0 / 5.0, rel=0.01)


def test_line_bound_keeps_the_slow_speed_near_the_bag():
    # 0.11 m of TCP line (joints nearly still), the last 0.02 m at 0.05 m/s: at least 0.4 s
    # there, and the 0.09 m before it at 2.25 m/s^2 from rest to 0.05 m/s: 0.379 s.
    path = [[0.0, 0.001 * k, 0.0, 0.0, 0.0, 0.0] for k in range(28)]
    seg = {"name": "approach", "cartesian": True, "path": path, "length": 0.11, "slow_length": 0.02,
           "slow_speed": 0.05, "slow_at_end": True}
    t = bench_cycle.lower_bound(seg, LIMITS)
    assert 0.02 / 0.05 + 0.37 < t < 0.02 / 0.05 + 0.45


def test_a_segment_at_rest_is_counted_apart_not_compared():
    # The return after a place at the home pose moves nothing: it has no lower bound, so it
    # is counted as "no move" and kept out of the ratios; a real move is compared.
    rest = {"name": "home", "cartesian": False, "duration": 0.008, "path": [[1.0] * 6, [1.0] * 6]}
    move = {"name": "place", "cartesian": False, "duration": 1.3, "path": [[0.0] * 6, [2.0] + [0.0] * 5]}
    data = {"limits": LIMITS, "grasps": [{"segments": [move, rest]}, {"segments": [move, rest]}]}
    rows, resting = bench_cycle.segment_rows(data)
    assert resting == {"home": 2}
    assert list(rows) == ["place"] and len(rows["place"]) == 2
    assert rows["place"][0][0] / rows["place"][0][1] == pytest.approx(1.3 / (2.0 / 3.0 + 0.6), rel=0.01)
