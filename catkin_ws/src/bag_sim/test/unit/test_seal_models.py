"""The bellows contact, the causes decided by where the rim lies, and the independence of
the two seal models (code and physics.yaml sections)."""
import ast
from pathlib import Path

import numpy as np
import pytest
import yaml

from bag_sim.config import load_physics, with_values
from bag_sim.bag import PART_BODY, PART_SEAM, BagMesh
from bag_sim.geometry import axis_angle_R, box_mesh
from bag_sim.judge import judge
from bag_sim.oracle import body_center_local, check_grasp
from bag_sim.scene import LOCATIONS, BagInstance, Scene, SceneObject, _combine, _table_object, make_scene

SRC = Path(__file__).resolve().parents[2] / "src" / "bag_sim"
PHYSICS = Path(__file__).resolve().parents[2] / "config" / "physics.yaml"
RING = ("oracle", "ring_hold", "thermal")
LIP = ("lip_model", "lip_hold", "lip_thermal")
SCENE_INPUTS = ("bag", "conditions", "config", "geometry")  # the world both models are given
# The names of the causes a model gives: bag_msgs/PickCause's, the whole system's vocabulary
# (the controller's too), no physics.
VOCABULARY = ("causes",)
SCENE_SECTIONS = ("room",)  # read by bag_sim.conditions; its names are the conditions' keys


def flat_slab_scene(side=0.30, thickness=0.03):
    """One flat ice slab (all of it sealable body) lying on the table."""
    V, F = box_mesh(side, side, thickness)
    V_world = V + [0.5, 0.0, thickness / 2]
    parts = np.full(len(F), PART_BODY, np.uint8)
    volume = side * side * thickness
    mesh = BagMesh(size="big", colour="red", seed=0, V=V, F=F, parts=parts, tex=V[:, :2].copy(), volume_target=volume,
                   ice_volume=volume, film_volume=0.0, mass=917.0 * volume, com=np.zeros(3), outer=(side, side),
                   body_box=(-side / 2, side / 2, -side / 2, side / 2), label_box=(0, 0, 0, 0), port_tips=np.zeros((0, 3)))
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, thickness / 2]
    slab = SceneObject(kind="bag", V=V_world, F=F, parts=parts, albedo=np.ones(3), tex=V[:, :2].copy(), bag_index=0, T=T)
    bag = BagInstance(mesh=mesh, T=T, com_world=T[:3, 3].copy(), support="table", support_normal=np.array([0, 0, 1.0]),
                      contact_world=np.array([0.5, 0.0, 0.0]), tilt_deg=0.0, orientation_deg=0.0, facing="up",
                      colour="red", object_index=1)
    scene = Scene(spec=dict(seed=0, time_out_of_freezer_s=120.0), objects=[_table_object(LOCATIONS[0]), slab],
                  bags=[bag], location=LOCATIONS[0])
    _combine(scene)
    return scene


def tilted(deg):
    return axis_angle_R(np.array([0.0, 1.0, 0.0]), np.radians(deg)) @ np.array([0.0, 0.0, -1.0])


def test_a_flat_plane_tilted_25_8_deg_seals_without_stretching_the_lip():
    scene = flat_slab_scene()
    top = np.array([0.5, 0.0, 0.03])
    # a bellows limit above the tilt (inside its declared range; not the calibrated value)
    P = with_values(load_physics(), {"cup.angle_tolerance_deg": 30.0})
    r = check_grasp(scene, top, tilted(25.8), 0.01, 5.0, rng=0, physics=P)
    # projected along the axis the rim would stretch 1 / cos(25.8 deg) - 1 = 11 % (limit 10 %)
    assert abs(r.numbers["perimeter_stretch"]) < 1e-3 and r.numbers["rim_deviation"] < 1e-4
    assert r.numbers["rim_tilt_deg"] == pytest.approx(25.8, abs=0.05)
    assert r.sealed and r.success, r.detail


def test_a_tilt_beyond_the_bellows_limit_fails_as_tilt_limit():
    scene = flat_slab_scene()
    top = np.array([0.5, 0.0, 0.03])
    r = check_grasp(scene, top, tilted(36.0), 0.01, 5.0, rng=0)
    assert not r.sealed and r.cause == "tilt_limit" and "bellows limit" in r.detail
    v = judge(scene, top, tilted(40.0), seed=(0, 1))
    assert (v.ring.cause, v.lip.cause) == ("tilt_limit", "tilt_limit")


@pytest.fixture(scope="module")
def big0():
    return make_scene(1, size="big", tilt_deg=0, orientation_deg=0)


def _part_below(scene, point):
    import open3d as o3d
    ans = scene.raycaster().cast_rays(o3d.core.Tensor(np.hstack([point + [0, 0, 0.3], [0, 0, -1.0]])[None].astype(np.float32)))
    return int(scene.face_part[int(ans["primitive_ids"].numpy()[0])]), point + [0, 0, 0.3 - float(ans["t_hit"].numpy()[0])]


def weld_line(scene, bag_index=0):
    """Bag-local y where the body ends and the flange begins, at the body's mid-length (+y
    side), found from the scene's part labels; with the world point there and the bag's up."""
    b = scene.bags[bag_index]
    xc, yc = body_center_local(b.mesh)
    to_world = lambda y: b.T[:3, :3] @ np.array([xc, y, 0.0]) + b.T[:3, 3]
    for y in np.arange(yc, b.mesh.outer[1] / 2, 0.0005):
        part, _ = _part_below(scene, to_world(y))
        if part == PART_SEAM:
            return y, to_world
    raise AssertionError("no flange found beside the body")


def test_a_grasp_28_mm_outside_the_weld_line_is_off_body(big0):
    y_weld, to_world = weld_line(big0)
    _, c = _part_below(big0, to_world(y_weld + 0.028))
    v = judge(big0, c, [0, 0, -1.0], seed=(0, 1))
    assert v.ring.cause == "off_body" and v.ring.numbers["body_rim_samples"] == 0, v.ring.detail
    assert v.lip.cause == "no_contact"  # its axis meets the table: the lip model has no lip to lay


def test_a_grasp_centred_on_the_flange_beside_the_weld_line_straddles_the_edge(big0):
    y_weld, to_world = weld_line(big0)
    part, c = _part_below(big0, to_world(y_weld + 0.004))
    assert part == PART_SEAM
    v = judge(big0, c, [0, 0, -1.0], seed=(0, 1))
    assert v.ring.cause == "straddles_edge" and v.lip.cause == "straddles_edge"


def test_a_rim_across_the_body_outline_straddles_the_edge(big0):
    y_weld, to_world = weld_line(big0)
    _, c = _part_below(big0, to_world(y_weld - 0.002))
    v = judge(big0, c, [0, 0, -1.0], seed=(0, 1))
    assert (v.ring.cause, v.lip.cause) == ("straddles_edge", "straddles_edge")
    assert v.ring.numbers["body_rim_samples"] > 0 and v.ring.numbers["flange_rim_samples"] > 0


def test_a_centred_flat_grasp_seals_under_both_models(big0):
    xc, yc = body_center_local(big0.bags[0].mesh)
    b = big0.bags[0]
    _, c = _part_below(big0, b.T[:3, :3] @ np.array([xc, yc, 0.0]) + b.T[:3, 3])
    v = judge(big0, c, [0, 0, -1.0], seed=(0, 1))
    assert v.ring.success and v.lip.success and v.ring.cause == v.lip.cause == ""


def _module_facts(name):
    """(bag_sim modules it imports, string constants) of one module's source."""
    tree = ast.parse((SRC / (name + ".py")).read_text())
    imports, strings = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            imports.add((node.module or "").split(".")[0])
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("bag_sim"):
            imports.add(node.module.split(".")[1] if "." in node.module else "")
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            strings.add(node.value)
    return imports, strings


def test_the_two_models_share_no_code_and_read_disjoint_physics_sections():
    sections = yaml.safe_load(PHYSICS.read_text())
    facts = {m: _module_facts(m) for m in RING + LIP}
    ring_imports = set().union(*(facts[m][0] for m in RING))
    lip_imports = set().union(*(facts[m][0] for m in LIP))
    assert not ring_imports & set(LIP) and not lip_imports & set(RING)
    shared = set(SCENE_INPUTS) | set(VOCABULARY)
    assert lip_imports <= set(LIP) | shared and ring_imports <= set(RING) | shared
    ring_sections = set().union(*(facts[m][1] for m in RING)) & set(sections)
    lip_sections = set().union(*(facts[m][1] for m in LIP)) & set(sections)
    assert ring_sections == {"cup", "vacuum", "hold", "melt"} and lip_sections == {"lip_model", "lip_hold", "lip_thermal"}
    # every parameter name a model's code spells belongs to one of its own sections
    for group, own in ((RING, tuple(ring_sections)), (LIP, tuple(lip_sections))):
        names = set().union(*(facts[m][1] for m in group))
        own_keys = set().union(*(sections[s] for s in own))
        foreign = set().union(*(sections[s] for s in sections if s not in own + SCENE_SECTIONS)) - own_keys
        assert not names & foreign, (group, names & foreign)
