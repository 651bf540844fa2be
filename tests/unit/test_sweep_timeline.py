"""The sweep engine's bookkeeping of where time and memory go: units run longest first, every
run recorded and summarised, the client holding nothing of a finished chunk, and a LocalCluster
whose workers close at once however slow their interpreter's teardown."""
import sys
import time

import pytest

from bag_experiment.sweep import LOCAL_CLUSTER_CONFIG, DaskEngine, SerialEngine, Timed, run_sweep, timeline_summary

QUIET = dict(log=lambda *_: None)


def test_units_run_longest_first_and_results_stay_in_unit_order(tmp_path):
    units = [{"k": k, "scenes": s} for k, s in enumerate([1, 3, 2, 3, 1])]
    ran = []

    def fn(unit):
        ran.append(unit["k"])
        return unit["k"] * 10

    engine = SerialEngine()
    results = run_sweep(engine, fn, units, tmp_path, "t", cost=lambda u: u["scenes"], **QUIET)
    assert ran == [1, 3, 2, 0, 4]  # decreasing cost, ties in unit order
    assert results == [0, 10, 20, 30, 40]
    assert [r["chunk"] for r in engine.timeline] == ran
    assert engine.sweeps[-1]["units"] == 5


def test_a_timed_call_records_its_thread_and_subprocess_cpu():
    import subprocess
    result, record = Timed(lambda n: subprocess.run([sys.executable, "-c", "sum(range(%d))" % n]).returncode)(3000000)
    assert result == 0
    assert record["cpu_children"] > 0.02  # the child's CPU, not this thread's
    assert record["stop"] - record["start"] >= record["cpu"]


def test_the_summary_splits_the_wall_time_of_two_workers():
    # Worker 1: 0.5 s idle, units of 3 s and 4 s with 0.5 s between; worker 2: one 6 s unit, then idle to 9 s.
    timeline = [dict(pid=1, start=100.5, stop=103.5, cpu=2.0, cpu_children=1.0, received=103.6),
                dict(pid=1, start=104.0, stop=108.0, cpu=3.0, cpu_children=0.0, received=108.2),
                dict(pid=2, start=100.0, stop=106.0, cpu=6.0, cpu_children=0.0, received=106.3)]
    s = timeline_summary(timeline, dict(start=100.0, stop=109.0, client_cpu=0.4))
    assert (s["wall"], s["workers"], s["units"], s["busy"], s["task_cpu"]) == (9.0, 2, 3, 13.0, 12.0)
    assert s["worker_busy_share"] == pytest.approx(13.0 / 18.0)
    assert s["idle_before_first"] == pytest.approx(0.25) and s["idle_between"] == pytest.approx(0.25)
    assert s["idle_after_last"] == pytest.approx((1.0 + 3.0) / 2)
    assert s["result_wait"] == pytest.approx(0.2) and s["longest_unit"] == 6.0
    assert s["cpu_per_task_wall"] == pytest.approx(12.0 / 13.0) and s["client_cpu"] == 0.4


def payload(unit):
    """A 1 MB result after a short wait (so that several units are in flight at once)."""
    time.sleep(0.2)
    return unit["k"], "x" * (1 << 20)


def slow_teardown():
    """An object whose destructor, run by the interpreter's teardown, takes 30 s."""
    class SlowToDie:
        def __del__(self):
            time.sleep(30)
    sys.modules["__main__"].slow_to_die = SlowToDie()


@pytest.fixture(scope="module")
def engine():
    e = DaskEngine(workers=2, **QUIET)
    yield e
    e.close()


def test_the_client_holds_only_unfinished_chunks(engine, tmp_path):
    units = [{"k": k} for k in range(8)]
    held = []

    def after_each_chunk(result):
        """How many futures the client holds once this chunk's release has reached it (the client
        drops a released key on its event loop, a moment after the release)."""
        deadline = time.time() + 5
        while len(engine.client.futures) > 7 - len(held) and time.time() < deadline:
            time.sleep(0.01)
        held.append(len(engine.client.futures))

    results = run_sweep(engine, payload, units, tmp_path, "t", on_result=after_each_chunk, **QUIET)
    # The k-th finished chunk leaves 8 - k futures (none of the finished ones) on the client.
    assert held == list(range(7, -1, -1))
    assert [r[0] for r in results] == list(range(8))
    deadline = time.time() + 10
    while engine.scheduler_tasks() and time.time() < deadline:  # the scheduler forgets released tasks
        time.sleep(0.1)
    assert engine.scheduler_tasks() == 0


def worker_config():
    import dask
    return {k: dask.config.get(k) for k in LOCAL_CLUSTER_CONFIG}


def test_the_dashboard_is_named_and_workers_keep_one_thread_and_slow_ticks(engine):
    assert engine.dashboard().startswith("http://127.0.0.1:")
    assert list(engine.client.run(worker_config).values()) == [LOCAL_CLUSTER_CONFIG] * 2
    assert len(engine.threads) == 2
    assert all(set(t.values()) == {"1"} and len(t) == 3 for t in engine.threads.values())


def test_a_local_cluster_closes_without_waiting_for_the_workers_teardown():
    e = DaskEngine(workers=2, **QUIET)
    e.client.run(slow_teardown)
    t0 = time.time()
    e.close()
    assert time.time() - t0 < 3.0  # the nanny would wait 4 s, then kill each worker
