"""The parallel multi-bag run's plan and merge (bag_experiment.multibag): parts joined in
method order give the very bytes one session writes running the methods in turn, and a
part that fails stops the others with its log named."""
import sys
import time
from types import SimpleNamespace

import pytest

from bag_experiment.multibag import PICKS_CSV, SCENES_CSV, join_parts, part_dirs, run_parts, scene_row, write_scenes
from bag_experiment.report import write_trials

METHODS = ["seal_aware+fusion+feedback", "suctionnet", "planarity_centroid"]


def _tables(method):
    """Two tables' picks and scene rows of one method (values differ per method)."""
    picks, scenes = [], []
    for k, n_bags in enumerate((2, 3)):
        trial = SimpleNamespace(scene_id=f"multi{n_bags}_s{k}", n_bags=n_bags)
        rows = [dict(strategy=method, scene_id=f"{trial.scene_id}_k{j}", success=j % 2 == 0, cause="" if j % 2 == 0
                     else "no_seal", detail=f"grasp, {method}\n2nd line", x=0.1 * j, attempts=1 + j % 2,
                     cycle_time_s=5.5 + j, passed_over=j == 2 or "", n_bags=n_bags, pick=j)
                for j in range(n_bags + len(method) % 2)]
        picks += rows
        scenes.append(scene_row(method, trial, rows, left=len(method) % 2))
    return picks, scenes


def test_parts_join_to_the_bytes_of_one_session_in_method_order(tmp_path):
    dirs = part_dirs(tmp_path, METHODS)
    assert [d.name for d in dirs] == ["0_seal_aware+fusion+feedback", "1_suctionnet", "2_planarity_centroid"]
    all_picks, all_scenes = [], []
    for method, d in zip(METHODS, dirs):
        picks, scenes = _tables(method)
        d.mkdir(parents=True)
        write_trials(d / PICKS_CSV, picks)
        write_scenes(d / SCENES_CSV, scenes)
        all_picks, all_scenes = all_picks + picks, all_scenes + scenes
    (tmp_path / "out").mkdir()
    joined = join_parts(tmp_path / "out", dirs)
    write_trials(tmp_path / "one_session_picks.csv", all_picks)
    write_scenes(tmp_path / "one_session_scenes.csv", all_scenes)
    assert (tmp_path / "out" / PICKS_CSV).read_bytes() == (tmp_path / "one_session_picks.csv").read_bytes()
    assert (tmp_path / "out" / SCENES_CSV).read_bytes() == (tmp_path / "one_session_scenes.csv").read_bytes()
    assert joined == all_scenes
    assert [s["method"] for s in joined] == [m for m in METHODS for _ in range(2)]
    assert isinstance(joined[0]["sim_time_s"], float) and isinstance(joined[0]["cleared"], int)


def test_scene_row_counts_picks_contacts_and_passed_over():
    trial = SimpleNamespace(scene_id="multi3_s1", n_bags=3)
    picks = [dict(attempts=1, cycle_time_s=5.25), dict(attempts=2, cycle_time_s=6.0, passed_over=True),
             dict(attempts=0, cycle_time_s=None)]
    assert scene_row("suctionnet", trial, picks, left=1) == dict(
        method="suctionnet", scene_id="multi3_s1", n_bags=3, cleared=2, picks=3, contacts=3, passed_over=1,
        sim_time_s=11.25)


def test_a_part_with_other_columns_is_refused(tmp_path):
    dirs = part_dirs(tmp_path, METHODS[:2])
    for d in dirs:
        d.mkdir(parents=True)
        write_scenes(d / SCENES_CSV, _tables(METHODS[0])[1])
    write_trials(dirs[0] / PICKS_CSV, [])
    write_trials(dirs[1] / PICKS_CSV, [], fields=["strategy", "scene_id"])
    with pytest.raises(ValueError, match="differ from the first part"):
        join_parts(tmp_path, dirs)


def _part(code, tmp_path, name):
    return [sys.executable, "-c", code], tmp_path / f"{name}.log"


def test_run_parts_runs_each_part_at_most_jobs_at_once(tmp_path):
    code = (f"import os, time; p = r'{tmp_path}'; n = len(os.listdir(p + '/running')); open(p + '/running/' + str(os.getpid()), 'w').close(); "
            "time.sleep(0.6); print(n); os.remove(p + '/running/' + str(os.getpid()))")
    (tmp_path / "running").mkdir()
    done = []
    run_parts([_part(code, tmp_path, f"p{i}") for i in range(4)], jobs=2, on_done=done.append)
    assert sorted(done) == [0, 1, 2, 3]
    assert max(int((tmp_path / f"p{i}.log").read_text()) for i in range(4)) <= 1  # never a third beside two


def test_a_failing_part_stops_the_others_and_names_its_log(tmp_path):
    t0 = time.monotonic()
    with pytest.raises(RuntimeError, match=r"multibag part 1 .* exited 3; see .*p1\.log"):
        run_parts([_part("import time; time.sleep(60)", tmp_path, "p0"),
                   _part("import sys; sys.exit(3)", tmp_path, "p1")], jobs=2)
    assert time.monotonic() - t0 < 10.0  # the sleeping part was stopped, not waited for


def test_a_part_past_its_deadline_is_stopped(tmp_path):
    t0 = time.monotonic()
    with pytest.raises(RuntimeError, match=r"multibag part 0 .* ran past 1 s; see .*p0\.log"):
        run_parts([_part("import time; time.sleep(60)", tmp_path, "p0")], jobs=1, timeout=1.0)
    assert time.monotonic() - t0 < 10.0


def test_a_part_started_with_sigint_ignored_still_stops(tmp_path):
    # As under a shell's background job (`make experiment &`), which starts commands with
    # SIGINT ignored: the part inherits SIGINT at its default and stops when asked.
    import signal
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        t0 = time.monotonic()
        with pytest.raises(RuntimeError, match=r"ran past 1 s"):
            run_parts([_part("import time; time.sleep(60)", tmp_path, "p0")], jobs=1, timeout=1.0)
        assert time.monotonic() - t0 < 10.0
    finally:
        signal.signal(signal.SIGINT, previous)
