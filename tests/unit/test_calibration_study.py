"""make calibrate's optimizer and procedure (bag_experiment.study, calibration_run) with a fake
world: the study is deterministic for a seed, never proposes outside the declared ranges, the
held-out cells never enter the objective, and the report carries the prediction before the fit."""
from types import SimpleNamespace

import pytest

from bag_experiment import calibration_run
from bag_experiment.calibration import is_held_out, log_likelihood, parameter_space
from bag_experiment.paper import COLUMNS
from bag_experiment.study import BatchStudy, optimise
from bag_sim.config import declared_ranges, load_physics

METHODS = ("yolo_box", "normal_error", "z_error", "ascc")


def param(key, low, high, section="cup"):
    return SimpleNamespace(key=key, low=low, high=high, section=section, name=key.split(".")[-1],
                           value=(low + high) / 2, free=True)


def bowl(values):
    """A smooth score with its optimum at a corner of the box (the edges attract proposals)."""
    return -sum((v - 10.0) ** 2 for v in values.values())


def run_study(seed, params, trials=20, batch=4):
    study = optimise(lambda sets: [bowl(v) for v in sets], params, {p.key: p.low for p in params}, trials, batch,
                     seed, lambda score: score, log=lambda *_: None)
    return study


def test_the_study_is_deterministic_for_a_seed():
    params = [param("cup.a", 0.0, 1.0), param("cup.b", -3.0, 2.0), param("hold.c", 5.0, 6.0, "hold")]
    first, again, other = run_study(7, params), run_study(7, params), run_study(8, params)
    assert [h["values"] for h in first.history] == [h["values"] for h in again.history]
    assert first.best[0] == again.best[0]
    assert [h["values"] for h in first.history] != [h["values"] for h in other.history]
    assert first.history[0]["values"] == {"cup.a": 0.0, "cup.b": -3.0, "hold.c": 5.0}  # the start comes first


def test_the_study_never_proposes_outside_the_declared_ranges():
    declared = {k: d for k, d in declared_ranges().items() if d.free}
    params = list(declared.values())
    start = {d.key: d.value for d in params}
    study = optimise(lambda sets: [bowl(v) for v in sets], params, start, 40, 8, 3, lambda s: s, log=lambda *_: None)
    assert len(study.history) == 40
    for h in study.history:
        for key, v in h["values"].items():
            assert declared[key].low <= v <= declared[key].high, key
    # the optimum lies past every range's high end: the best stays inside, near the high ends
    assert all(study.best[2][d.key] <= d.high for d in params)


def test_a_batch_is_asked_together_and_told_in_order():
    study = BatchStudy([param("cup.a", 0.0, 1.0)], {"cup.a": 0.25}, seed=0)
    batch = study.ask(3)
    assert len(batch) == 3 and batch[0] == {"cup.a": 0.25}
    with pytest.raises(ValueError, match="told 2 scores for 3"):
        study.tell([(0.0, None), (1.0, None)])


def cells_for(values, held_out_effect):
    """Fit cells at the paper's counts whatever the values; held-out cells move with them."""
    from bag_experiment.calibration import paper_count
    out = {}
    for m in METHODS:
        for c in COLUMNS:
            k, n = paper_count(m, c)
            if is_held_out(m, c):
                k = int(round(n * min(1.0, max(0.0, held_out_effect(values)))))
            out[(m, c)] = [k, n]
    return out


def fake_world(held_out_effect):
    calls = []

    def evaluate(render, judge_sets, scope):
        calls.append((dict(render), len(judge_sets), scope))
        return [cells_for(dict(render, **j), held_out_effect) for j in judge_sets]
    return evaluate, calls


def small_space():
    return dict(render=[param("bag.fill_shift", -0.05, 0.05, "bag")],
                judge=[param("cup.angle_tolerance_deg", 15.0, 35.0), param("hold.friction", 0.3, 0.9, "hold")],
                skipped={"lip_model.noise_cone": "not free"}, sources={"cup.angle_tolerance_deg": "catalogues"})


START = {"bag.fill_shift": 0.0, "cup.angle_tolerance_deg": 25.0, "hold.friction": 0.5}
BUDGET = calibration_run.Budget(judge_trials=6, judge_batch=3, render_trials=3, render_batch=2, final_trials=3, seed=1)


def test_held_out_cells_never_enter_the_objective(tmp_path):
    evaluate, _ = fake_world(lambda v: v["cup.angle_tolerance_deg"] / 35.0 + 3 * v["bag.fill_shift"])
    state = calibration_run.run(evaluate, small_space(), START, BUDGET, tmp_path / "c.md", ["# t"], log=lambda *_: None)
    objectives = {h["objective"] for st in state["stages"].values() for h in st.history}
    assert len(objectives) == 1  # held-out cells differ between trials; the score does not
    a, b = cells_for(START, lambda v: 0.0), cells_for(START, lambda v: 1.0)
    assert a != b and calibration_run.fit_objective(a) == calibration_run.fit_objective(b)
    assert log_likelihood(a, True) != log_likelihood(b, True)


def test_the_report_carries_the_prediction_before_the_fit(tmp_path, monkeypatch):
    report = tmp_path / "calibration.md"
    seen = []
    real = calibration_run.optimise

    def watched(*args, **kw):
        seen.append(report.read_text() if report.exists() else None)
        return real(*args, **kw)

    monkeypatch.setattr(calibration_run, "optimise", watched)
    evaluate, calls = fake_world(lambda v: 0.5 + v["bag.fill_shift"])
    calibration_run.run(evaluate, small_space(), START, BUDGET, report, ["# t"], log=lambda *_: None)
    before = seen[0]
    assert before is not None and "## Prediction (written by make calibrate before the fit)" in before
    assert "(fit not yet run)" in before and "## Fit" not in before
    assert "| `cup.angle_tolerance_deg` | all | [15, 35] | 25 |" in before
    after = report.read_text()
    assert "## Fit" in after and "(fit not yet run)" not in after and "## Goals" in after
    # sensitivity: one sweep of 1 + 2 x 2 judge sets on every scene, the render ends on the subset
    assert calls[0] == ({"bag.fill_shift": 0.0}, 5, "all")
    assert [c[0]["bag.fill_shift"] for c in calls[1:4]] == [0.0, -0.05, 0.05] and {c[2] for c in calls[1:4]} == {"subset"}


def test_scene_shaping_and_judge_parameters_are_split_and_camera_waits_for_a_drawn_pose():
    declared, physics = declared_ranges(), load_physics(calibrated=False)
    space = parameter_space(declared, physics)
    render, judge = {d.key for d in space["render"]}, {d.key for d in space["judge"]}
    assert {"bag.fill_shift", "bag.outline_scale", "bag.flat_underside_fraction", "flange.sag"} <= render
    assert {"cup.angle_tolerance_deg", "execution.hand_eye_translation_sigma", "melt.reference_hazard"} <= judge
    assert not render & judge and all(not k.startswith(("lip_", "dexnet")) for k in render | judge)
    physics["camera"]["pose_model"] = "fixed"
    assert "camera.elevation_floor_raise_deg" in parameter_space(declared, physics)["skipped"]
    physics["camera"]["pose_model"] = "drawn"
    assert "camera.elevation_floor_raise_deg" in {d.key for d in parameter_space(declared, physics)["render"]}
