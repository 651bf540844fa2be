"""The offline sweep's perception cache and cameras: a cached row is reused only if it has the
cache format and the bag shape model of this code (others are perceived again), a cache of
another camera pose model is refused before any unit runs, and a unit perceives and judges
each scene through that scene's own camera. The units' heavy steps (rendering, grasp_cli,
the judge) are replaced by recorders: what is tested is what reaches them."""
import json
from types import SimpleNamespace

import numpy as np
import pytest

from bag_experiment import offline
from bag_experiment.grid import Trial, scene_spec
from bag_experiment.sweep import SerialEngine
from bag_sim.camera_pose import draw_pose, scene_extrinsics
from bag_sim.config import load_extrinsics

METHODS = {"ZE": ("z_error", 1)}
JOBS = [dict(physics={}, models=["ring"])]


def oblique_trials(n):
    """n trials whose drawn camera stands well off the vertical (far from the fixed one)."""
    seeds = [s for s in range(200) if draw_pose(s)["elevation_deg"] < 65][:n]
    assert len(seeds) == n
    return [Trial("big", 90, 30, False, s) for s in seeds]


def cached(trial, **fields):
    row = dict(trial.as_dict(), scene_id=trial.scene_id, format=offline.CACHE_FORMAT, camera_pose_model="fixed",
               bag_shape_model=offline.bag_shape_model(), render_key=offline.current_render_key(),
               perception={"z_error": "cached"})
    row.update(fields)
    return row


def write_cache(path, rows):
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))


@pytest.fixture
def fake_unit(monkeypatch):
    """offline.run_unit replaced: records each unit and perceives (stub rows) what it must."""
    seen = []

    def run_unit(unit):
        seen.append(unit)
        perceived = [dict(e, format=offline.CACHE_FORMAT, camera_pose_model=unit["camera_pose_model"],
                          bag_shape_model=unit["bag_shape_model"], perception={"z_error": "new"},
                          render_key=offline.current_render_key(unit["render"]))
                     for e in unit["scenes"] if "perception" not in e]
        return {"perceived": perceived, "verdicts": [[{}] for _ in unit["scenes"]]}

    monkeypatch.setattr(offline, "run_unit", run_unit)
    return seen


def test_only_rows_of_this_format_and_bag_shape_are_reused(tmp_path, fake_unit):
    current, old_format, other_shape, legacy = oblique_trials(4)
    cache = tmp_path / "perception.jsonl"
    write_cache(cache, [cached(current), cached(old_format, format=offline.CACHE_FORMAT - 1),
                        cached(other_shape, bag_shape_model="not_" + offline.bag_shape_model()),
                        {k: v for k, v in cached(legacy).items() if k not in ("format", "bag_shape_model")}])
    trials = [current, old_format, other_shape, legacy]
    rows, verdicts = offline.offline_sweep(SerialEngine(), trials, cache, METHODS, JOBS, tmp_path / "sweeps",
                                           "test", camera_pose_model="fixed", log=lambda *_: None)
    came_cached = [e["scene_id"] for u in fake_unit for e in u["scenes"] if "perception" in e]
    assert came_cached == [current.scene_id]
    assert [r["perception"] for r in rows] == [{"z_error": x} for x in ("cached", "new", "new", "new")]
    assert len(verdicts) == 4
    assert all(u["camera_pose_model"] == "fixed" and u["bag_shape_model"] == offline.bag_shape_model()
               for u in fake_unit)
    assert len(offline.read_cache(cache)) == 4 + 3  # the new rows appended by the client


def test_a_cache_of_another_camera_pose_model_is_refused(tmp_path, fake_unit):
    trial, = oblique_trials(1)
    cache = tmp_path / "perception.jsonl"
    write_cache(cache, [cached(trial, camera_pose_model="fixed")])
    with pytest.raises(ValueError, match=r"camera pose model \['fixed'\], not drawn"):
        offline.offline_sweep(SerialEngine(), [trial], cache, METHODS, JOBS, tmp_path / "sweeps", "test",
                              log=lambda *_: None)            # physics.yaml's model: drawn
    assert fake_unit == []  # refused before any unit ran
    rows, _ = offline.offline_sweep(SerialEngine(), [trial], cache, METHODS, JOBS, tmp_path / "sweeps", "test",
                                    camera_pose_model="fixed", log=lambda *_: None)
    assert rows[0]["perception"] == {"z_error": "cached"}


def test_rows_of_another_render_key_or_without_the_strategy_are_perceived_again(tmp_path, fake_unit):
    current, other_render, no_strategy, no_key = oblique_trials(4)
    cache = tmp_path / "perception.jsonl"
    shaped = offline.current_render_key({"bag.fill_shift": 0.05})
    write_cache(cache, [cached(current), cached(other_render, render_key=shaped),
                        cached(no_strategy, perception={"ascc": "cached"}),
                        {k: v for k, v in cached(no_key).items() if k != "render_key"}])
    trials = [current, other_render, no_strategy, no_key]
    rows, _ = offline.offline_sweep(SerialEngine(), trials, cache, METHODS, JOBS, tmp_path / "sweeps", "test",
                                    camera_pose_model="fixed", log=lambda *_: None)
    assert [r["perception"] for r in rows] == [{"z_error": x} for x in ("cached", "new", "new", "new")]
    assert all(u["render"] == {} for u in fake_unit)
    # under that render, the row perceived with it is the one reused, and the unit carries it
    fake_unit.clear()
    rows, _ = offline.offline_sweep(SerialEngine(), [other_render, current], cache, METHODS, JOBS,
                                    tmp_path / "sweeps", "test", camera_pose_model="fixed", log=lambda *_: None,
                                    render={"bag.fill_shift": 0.05}, perceptions=["z_error"])
    assert [r["perception"] for r in rows] == [{"z_error": "cached"}, {"z_error": "new"}]
    assert fake_unit and all(u["render"] == {"bag.fill_shift": 0.05} and list(u["perceptions"]) == ["z_error"]
                             for u in fake_unit)
    assert rows[1]["render_key"] == shaped != offline.current_render_key()


def test_a_unit_perceives_and_judges_each_scene_through_its_own_camera(monkeypatch):
    new, old = oblique_trials(2)
    perceived_by, judged_by = [], []

    def perceive_trial(trial, plan, cli, detector, cam, workdir):
        perceived_by.append(cam.T_base_opt)
        return {"z_error": {"error": "not rendered here"}}

    def judge_row(row, physics, methods=None, models=None, cam=None, scene=None):
        judged_by.append(cam.T_base_opt)
        return {}

    monkeypatch.setattr(offline, "_tools", lambda: SimpleNamespace(grasp_cli="grasp_cli", detector=lambda: None))
    monkeypatch.setattr(offline, "perceive_trial", perceive_trial)
    monkeypatch.setattr(offline, "judge_row", judge_row)
    monkeypatch.setattr(offline, "build_scene", lambda spec: SimpleNamespace(spec=spec))
    unit = dict(scenes=[dict(new.as_dict(), scene_id=new.scene_id), cached(old, camera_pose_model="drawn")],
                methods=METHODS, perceptions=offline.perception_plan(METHODS), judge=JOBS, camera_pose_model="drawn", bag_shape_model=offline.bag_shape_model())
    result = offline.run_unit(unit)
    drawn = [scene_extrinsics(scene_spec(t)["seed"], "drawn")["T_base_opt"] for t in (new, old)]
    assert len(perceived_by) == 1 and np.array_equal(perceived_by[0], drawn[0])
    assert len(judged_by) == 2 and all(np.array_equal(a, b) for a, b in zip(judged_by, drawn))
    fixed = load_extrinsics()["T_base_opt"]
    assert not any(np.allclose(T, fixed) for T in judged_by)
    row, = result["perceived"]
    assert (row["format"], row["camera_pose_model"], row["bag_shape_model"]) == \
        (offline.CACHE_FORMAT, "drawn", offline.bag_shape_model())


def test_a_cached_row_without_a_perception_asked_for_is_perceived_again(tmp_path, fake_unit):
    has_it, lacks_it = oblique_trials(2)
    cache = tmp_path / "perception.jsonl"
    write_cache(cache, [cached(has_it), cached(lacks_it, perception={"normal_error": "cached"})])
    rows, _ = offline.offline_sweep(SerialEngine(), [has_it, lacks_it], cache, METHODS, JOBS, tmp_path / "sweeps",
                                    "test", camera_pose_model="fixed", log=lambda *_: None)
    came_cached = [e["scene_id"] for u in fake_unit for e in u["scenes"] if "perception" in e]
    assert came_cached == [has_it.scene_id]
    assert [r["perception"] for r in rows] == [{"z_error": "cached"}, {"z_error": "new"}]
