"""The calibrated world: declared ranges, the bellows cup, the compliant flange, ports at
either end, execution error, and the second seal model agreeing with the first on clear cases."""
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from bag_sim.config import declared_ranges, load_calibration, load_physics, with_values, _parse_physics
from bag_sim.execution import executed_pose
from bag_sim.geometry import axis_angle_R
from bag_sim.judge import feedback_outcome, judge
from bag_sim.oracle import GraspResult, bag_surface_point, body_center_local, lip_conformity
from bag_sim.scene import build_scene, make_scene, random_spec

SRC = Path(__file__).resolve().parents[2] / "src" / "bag_sim"


@pytest.fixture(scope="module")
def big0():
    return make_scene(1, size="big", tilt_deg=0, orientation_deg=0)


def centre_grasp(scene):
    xc, yc = body_center_local(scene.bags[0].mesh)
    p, n = bag_surface_point(scene, 0, (xc, yc))
    return p, -n


def test_every_declared_value_lies_in_its_range_and_free_ones_have_ranges():
    declared = declared_ranges()
    free = {k for k, d in declared.items() if d.free}
    # every ranged scalar of the primary judge's sections, and the scene-shaping scalars
    judge_sections = ("cup", "vacuum", "hold", "melt", "execution", "room")
    assert {k for k in declared if k.split(".")[0] in judge_sections} <= free
    assert {"bag.fill_shift", "bag.outline_scale", "bag.flat_underside_fraction", "flange.sag",
            "camera.elevation_floor_raise_deg"} <= free
    # never the other judges' own sections, nor a range each bag draws from
    assert not {k for k in free if k.split(".")[0] in ("lip_model", "lip_hold", "lip_thermal", "dexnet_judge")}
    assert not free & {"bag.small_body_length", "bag.fill_deviation", "tubing.length", "bag.port_count"}
    for d in declared.values():
        assert d.low < d.high and d.low <= d.value <= d.high


def test_a_value_outside_its_range_is_refused(tmp_path):
    bad = tmp_path / "physics.yaml"
    bad.write_text(yaml.safe_dump({"cup": {"radius": {"value": 0.04, "range": [0.02, 0.03], "unit": "m", "source": "x"}}}))
    with pytest.raises(ValueError, match="outside its range"):
        _parse_physics(bad)
    free_without_range = tmp_path / "free.yaml"
    free_without_range.write_text(yaml.safe_dump({"cup": {"radius": {"value": 0.025, "free": True, "unit": "m",
                                                                      "source": "x"}}}))
    with pytest.raises(ValueError, match="needs a range"):
        _parse_physics(free_without_range)


def test_overrides_stay_inside_declared_ranges():
    P = load_physics(calibrated=False)
    assert with_values(P, {"cup.angle_tolerance_deg": 30.0})["cup"]["angle_tolerance_deg"] == 30.0
    with pytest.raises(ValueError, match="outside its declared range"):
        with_values(P, {"cup.angle_tolerance_deg": 50.0})
    with pytest.raises(ValueError, match="no declared range"):
        with_values(P, {"cup.radius": 0.03})


def test_calibration_file_values_are_applied(tmp_path):
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump({"fitted": {"cup.angle_tolerance_deg": {"value": 20.0, "range": [15, 35]}}}))
    assert load_calibration(path) == {"cup.angle_tolerance_deg": 20.0}
    assert load_calibration(tmp_path / "absent.yaml") == {}


def test_bellows_lip_conforms_more_as_it_is_compressed():
    cup = load_physics()["cup"]
    assert lip_conformity(cup, 0.0) == pytest.approx(cup["lip_deflection_rest"])
    assert lip_conformity(cup, cup["bellows_stroke"]) == pytest.approx(cup["lip_conformity_full"])
    assert lip_conformity(cup, 2 * cup["bellows_stroke"]) == pytest.approx(cup["lip_conformity_full"])
    assert lip_conformity(cup, 0.004) < lip_conformity(cup, 0.008)


def test_interior_clearance_is_scaled_to_the_25_mm_rim():
    cup = load_physics()["cup"]
    assert cup["interior_clearance"] == pytest.approx(0.005 * cup["radius"] / 0.010)


def test_flange_is_not_a_flat_plate():
    scene = make_scene(4, size="big", tilt_deg=0)
    bm = scene.bags[0].mesh
    nx, ny = bm.extra["nx"], bm.extra["ny"]
    top = bm.V[:nx * ny]
    flange = top[np.abs(top[:, 2]) < 0.006]
    assert np.ptp(flange[:, 2]) > 0.002          # droops, waves and wrinkles by a few mm
    assert flange[:, 2].min() > -0.008            # ... not more than a few


def test_ports_face_either_end_about_half_the_time():
    ends = [random_spec(s, tilt_deg=20)["bags"][0]["ports_at_raised_end"] for s in range(60)]
    assert 0.3 < np.mean(ends) < 0.7
    raised = next(s for s in range(60) if random_spec(s, tilt_deg=20)["bags"][0]["ports_at_raised_end"])
    hinge = next(s for s in range(60) if not random_spec(s, tilt_deg=20)["bags"][0]["ports_at_raised_end"])
    # orientation 0: the raised end is towards base_link +x
    tips = [build_scene(random_spec(s, tilt_deg=20)).bags[0] for s in (raised, hinge)]
    x_ports = [(b.T[:3, :3] @ b.mesh.port_tips.mean(0))[0] for b in tips]
    assert x_ports[0] > 0.05 and x_ports[1] < -0.05


def test_execution_error_has_the_declared_size_and_is_shared_per_scene():
    P = load_physics()
    E = P["execution"]
    c, a = np.array([0.5, 0.0, 0.05]), np.array([0.0, 0.0, -1.0])
    errs = np.array([executed_pose(c, a, seed, np.random.default_rng(seed), P)[0] - c for seed in range(400)])
    assert np.std(errs, axis=0) == pytest.approx([E["hand_eye_translation_sigma"]] * 3, rel=0.15)
    same_scene = [executed_pose(c, a, 7, np.random.default_rng(k), P)[0] for k in range(5)]
    assert np.ptp(np.array(same_scene), axis=0).max() <= 2 * E["robot_repeatability"] + 1e-12
    tilts = [np.degrees(np.arccos(-executed_pose(c, a, s, np.random.default_rng(s), P)[1][2])) for s in range(400)]
    assert 0.5 < np.median(tilts) < 1.5


def test_both_models_seal_a_central_patch_and_refuse_a_40_deg_approach(big0):
    p, a = centre_grasp(big0)
    v = judge(big0, p, a, seed=(0, 1))
    assert v.ring.success and v.lip.success
    a40 = axis_angle_R(np.cross(a, [0, 1.0, 0]), np.radians(40)) @ a
    v = judge(big0, p, a40, seed=(0, 1))
    assert not v.ring.sealed and not v.lip.sealed
    assert v.ring.cause == "tilt_limit" and v.lip.cause == "tilt_limit"


def test_judging_is_repeatable(big0):
    p, a = centre_grasp(big0)
    v1, v2 = judge(big0, p, a, seed=(3, 9)), judge(big0, p, a, seed=(3, 9))
    assert v1.ring.detail == v2.ring.detail and v1.lip.detail == v2.lip.detail
    assert np.allclose(v1.executed_center, v2.executed_center)


def test_feedback_ends_at_the_first_attempt_that_builds_vacuum():
    r = lambda ok, cause: GraspResult(sealed=ok, vacuum_pressure=0.0, success=ok, cause=cause, detail="",
                                      seal_lost_after=-1.0)
    assert feedback_outcome([r(False, "off_body"), r(True, ""), r(False, "straddles_edge")]) == (True, "", 2)
    assert feedback_outcome([r(False, "tilt_limit"), r(False, "slip")]) == (False, "slip", 2)
    assert feedback_outcome([r(False, "no_seal")]) == (False, "no_seal", 1)


def test_no_success_rate_target_in_the_physics_code():
    paper_numbers = re.compile(r"\b(85\.2|80\.1|91\.7|83\.3|66\.7|58\.3)\b|TABLE2|success_target")
    for path in SRC.glob("*.py"):
        assert not paper_numbers.search(path.read_text()), path.name


def test_a_push_near_the_curved_end_of_a_small_bag_slips_it_but_not_at_the_centre():
    from bag_sim.ring_hold import _push_off
    P = load_physics()
    scene = make_scene(2, size="small", tilt_deg=0, support="table")
    bag = scene.bags[0]
    x0 = bag.mesh.body_box[0]
    xc, yc = body_center_local(bag.mesh)
    weight = bag.mesh.mass * P["hold"]["gravity"]
    ok = {}
    for name, lx in (("centre", xc), ("end", x0 + 0.015)):
        p, n = bag_surface_point(scene, 0, (lx, yc))
        ok[name] = _push_off(scene, bag, p, -n, 6.0, weight, P, 25.0)
    assert ok["centre"][0]
    assert not ok["end"][0] and "slides the bag" in ok["end"][1]


def _tubing_past_the_platform():
    """A small bag on a 30 deg platform whose tubing drapes past the board's edge: physics,
    scene, bag, support normal, the bag object's tubing vertex indices."""
    from bag_sim.bag import PART_TUBE
    scene = make_scene(3, size="small", tilt_deg=30)
    bag = scene.bags[0]
    obj = scene.objects[bag.object_index]
    n_s = bag.support_normal / np.linalg.norm(bag.support_normal)
    return load_physics(), scene, bag, n_s, np.unique(obj.F[obj.parts == PART_TUBE])


def test_the_push_rocks_a_bag_on_its_body_not_on_tubing_draped_past_the_platform():
    # On a 30 deg platform this bag's tubing drapes past the board's edge, below the support
    # plane: the lowest point along the support normal is tubing, which bends and holds
    # nothing up. The rocking contact is on the body, so a 7 N push at the body's centre
    # along the surface normal has a moment arm within the body and does not tip the bag.
    from bag_sim.ring_hold import _push_off
    P, scene, bag, n_s, tube = _tubing_past_the_platform()
    assert np.argmin(scene.objects[bag.object_index].V @ n_s) in set(tube)
    p, n = bag_surface_point(scene, 0, body_center_local(bag.mesh))
    ok, why, nums = _push_off(scene, bag, p, -n, 7.0, bag.mesh.mass * P["hold"]["gravity"], P, 25.0)
    assert ok, why
    x0, x1, _, _ = bag.mesh.body_box
    assert nums["push_moment"] / 7.0 < 0.5 * (x1 - x0)


def test_the_lip_models_support_patch_leaves_out_tubing_hanging_past_the_platform():
    # The same scene under the lip model: the patch the bag rests on is body and seams on the
    # board (within 2 mm of its plane), not the tubing hanging below the board's edge.
    from bag_sim.lip_hold import support_patch
    P, scene, bag, n_s, tube_index = _tubing_past_the_platform()
    gap = P["lip_hold"]["support_patch_gap"]
    tube = scene.objects[bag.object_index].V[tube_index]
    assert ((tube - bag.contact_world) @ n_s < -0.01).sum() > 100   # tubing hangs past the board
    patch = support_patch(scene, bag, gap)
    assert len(patch) > 1000
    assert np.all(np.abs((patch - bag.contact_world) @ n_s) < gap)
    tube_set = {tuple(v) for v in np.round(tube, 9)}
    assert not any(tuple(v) in tube_set for v in np.round(patch, 9))


def test_scene_shaping_overrides_reach_the_bag_and_its_render_key():
    from bag_sim.bag import make_bag
    from bag_sim.config import physics_overrides, render_key
    nominal = make_bag("small", "red", seed=3)
    with physics_overrides({"bag.fill_shift": 0.0, "bag.outline_scale": 1.0}):
        same = make_bag("small", "red", seed=3)
        key_same = render_key(load_physics())
    assert np.array_equal(nominal.V, same.V) and key_same == render_key(load_physics())
    with physics_overrides({"bag.fill_shift": 0.05, "bag.outline_scale": 1.05}):
        bigger = make_bag("small", "red", seed=3)
        shaped = render_key(load_physics())
    assert bigger.extra["liquid_volume"] == pytest.approx(nominal.extra["liquid_volume"] + 0.05 * 5.0e-4)
    assert bigger.extra["flat_outline"]["half_length"] == pytest.approx(1.05 * nominal.extra["flat_outline"]["half_length"])
    assert shaped != key_same
    with physics_overrides({"cup.angle_tolerance_deg": 30.0}):  # a judge parameter shapes nothing
        assert render_key(load_physics()) == key_same and load_physics()["cup"]["angle_tolerance_deg"] == 30.0
    assert load_physics()["bag"]["fill_shift"] == 0.0  # the override ends with its block
