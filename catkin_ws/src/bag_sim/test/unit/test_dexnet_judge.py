"""The Dex-Net 3.0 judge on hand-computed cases, and its independence from the other judges."""
import ast
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from bag_sim import scene as scene_module
from bag_sim.bag import PART_BODY, PART_TABLE
from bag_sim.config import load_physics
from bag_sim import causes
from bag_sim.dexnet_judge import CAUSES, SECTION, check_dexnet
from bag_sim.judge import SEAL_CAUSES
from bag_sim.geometry import axis_angle_R, box_mesh, ellipsoid_mesh
from bag_sim.judge import judge
from bag_sim.oracle import bag_surface_point, body_center_local
from bag_sim.scene import BagInstance, Scene, SceneObject, make_scene

DOWN = np.array([0.0, 0.0, -1.0])
PHYSICS = load_physics()
D = PHYSICS[SECTION]
V = D["vacuum_pressure"] * np.pi * D["radius"] ** 2                 # 102.1 N
LOAD = D["gravity"] + D["transport_acceleration"]                    # 11.01 m/s^2
BEND_CAP = np.pi * D["radius"] * D["elastic_limit"] / np.sqrt(2)    # 0.900 N m
ONLY_OWN = {SECTION: D}                                               # the judge must need nothing else


def one_body_scene(V_body, F_body, mass, com, table=True):
    """A scene of one rigid 'bag' body (part body) on a table top at z = 0."""
    objs = []
    if table:
        Vt, Ft = box_mesh(1.0, 1.0, 0.02)
        objs.append(SceneObject("table", Vt - [0, 0, 0.01], Ft, np.full(len(Ft), PART_TABLE, np.uint8),
                                np.ones(3), np.zeros((len(Vt), 2))))
    objs.append(SceneObject("bag", V_body, F_body, np.full(len(F_body), PART_BODY, np.uint8), np.ones(3),
                            np.zeros((len(V_body), 2)), bag_index=0))
    bag = BagInstance(mesh=SimpleNamespace(mass=mass), T=np.eye(4), com_world=np.asarray(com, float), support="table",
                      support_normal=np.array([0, 0, 1.0]), contact_world=np.zeros(3), tilt_deg=0.0,
                      orientation_deg=0.0, facing="up", colour="red", object_index=len(objs) - 1)
    scene = Scene(spec={}, objects=objs, bags=[bag], location={})
    scene_module._combine(scene)
    return scene


def plate(mass=0.5, com=(0.0, 0.0, 0.01), steps=()):
    """A 0.2 x 0.2 x 0.02 m plate on the table; `steps`: (x0, height) blocks on it from x0 on."""
    Vb, Fb = box_mesh(0.2, 0.2, 0.02)
    Vs, Fs = [Vb + [0, 0, 0.01]], [Fb]
    for x0, h in steps:
        Vx, Fx = box_mesh(0.1 - x0, 0.2, h)
        Vs.append(Vx + [(x0 + 0.1) / 2, 0, 0.02 + h / 2])
        Fs.append(Fx + sum(len(v) for v in Vs[:-1]))
    return one_body_scene(np.vstack(Vs), np.vstack(Fs), mass, com)


def test_flat_plate_seals_and_holds_a_light_load():
    r = check_dexnet(plate(), [0, 0, 0.02], DOWN, push_depth=0.01, rng=0, physics=ONLY_OWN)
    assert r.success and r.sealed and r.cause == "" and r.vacuum_pressure == pytest.approx(52000.0)
    n = r.numbers
    assert n["seal_fraction"] == 1.0 and n["success_fraction"] == 1.0
    assert n["perimeter_strain"] < 1e-6 and n["flexion_strain"] < 1e-6 and n["cone_strain"] < 1e-4
    assert n["apex_depth"] == pytest.approx(-D["cone_height"], abs=1e-4)   # free apex: at rest behind the rim
    assert n["normal_force"] == pytest.approx(V - 0.5 * LOAD, rel=1e-6)    # 96.6 N
    assert n["tangential"] == pytest.approx(0.0, abs=1e-9) and n["bending"] == pytest.approx(0.0, abs=1e-9)


def test_rim_over_the_plate_edge_is_a_hole_edge():
    r = check_dexnet(plate(), [0.09, 0, 0.02], DOWN, 0.01, 0, ONLY_OWN)   # 15 mm of the rim past the edge
    assert not r.success and not r.sealed and r.cause == "straddles_edge" and "hole on the contact ring" in r.detail
    assert "table" in r.detail and r.seal_lost_after == -1.0


def test_step_under_the_rim_strains_the_perimeter_springs():
    # a 20 mm step 5 mm beside the axis: the chord from the vertex at 45 deg (high side) to the
    # one at 90 deg (low side) rises 20 mm: sqrt(l0^2 + 0.02^2) / l0 - 1 with l0 = 2 r sin(pi / 8)
    l0 = 2 * D["radius"] * np.sin(np.pi / 8)
    r = check_dexnet(plate(steps=[(0.005, 0.02)]), [0, 0, 0.02], DOWN, 0.01, 0, ONLY_OWN)
    assert not r.success and not r.sealed and r.cause == "no_seal"
    assert r.numbers["perimeter_strain"] == pytest.approx(np.hypot(l0, 0.02) / l0 - 1, abs=0.02)   # 44.7 %
    assert "perimeter springs strained" in r.detail


def test_far_from_the_centre_of_mass_a_heavy_body_peels_a_light_one_holds():
    # load m (g + a) at 100 mm from the axis: bending m * 11.01 * 0.1 against pi r kappa / sqrt(2)
    light = check_dexnet(plate(mass=0.3, com=(0.1, 0, 0.01)), [0, 0, 0.02], DOWN, 0.01, 0, ONLY_OWN)
    assert light.success and light.numbers["bending"] < BEND_CAP
    r = check_dexnet(plate(mass=3.0, com=(0.1, 0, 0.01)), [0, 0, 0.02], DOWN, 0.01, 0, ONLY_OWN)
    assert r.sealed and not r.success and r.cause == "peel" and r.seal_lost_after == 0.0
    assert r.numbers["bending"] == pytest.approx(3.0 * LOAD * 0.1, rel=1e-3)          # 3.30 N m
    assert r.numbers["bending_cap"] == pytest.approx(BEND_CAP) and BEND_CAP == pytest.approx(0.90, abs=0.01)


def test_small_sphere_strains_the_cone_springs():
    # sphere R = 27 mm: the rim lands 27 - sqrt(27^2 - 25^2) = 16.8 mm below the top; the cup
    # reaches only 10 mm past the top, so the apex stays 30 - 10 = 20 mm behind the top and each
    # cone spring is sqrt(25^2 + 36.8^2) = 44.5 mm long against its rest sqrt(25^2 + 30^2) = 39.1 mm
    R = 0.027
    Vs, Fs = ellipsoid_mesh(R, R, R, n=96)
    scene = one_body_scene(Vs + [0, 0, R], Fs, 0.1, [0, 0, R], table=False)
    r = check_dexnet(scene, [0, 0, 2 * R], DOWN, 0.01, 0, ONLY_OWN)
    drop = R - np.sqrt(R ** 2 - D["radius"] ** 2)
    expected = np.hypot(D["radius"], drop + D["cone_height"] - 0.01) / np.hypot(D["radius"], D["cone_height"]) - 1
    assert not r.success and not r.sealed and r.cause == "no_seal"
    assert r.numbers["cone_strain"] == pytest.approx(expected, abs=0.01)                 # 13.9 %
    assert r.numbers["apex_depth"] == pytest.approx(0.01 - D["cone_height"], abs=1e-6)


def test_a_post_inside_the_ring_collides_with_the_cone():
    # a 6 mm post 40 mm tall on the axis: the rim lies flat on the plate (no strain), the apex
    # rests 30 mm behind it, so the post's top reaches 40 - 30 = 10 mm through the cone
    Vb, Fb = box_mesh(0.2, 0.2, 0.02)
    Vp, Fp = box_mesh(0.006, 0.006, 0.04)
    scene = one_body_scene(np.vstack([Vb + [0, 0, 0.01], Vp + [0, 0, 0.04]]), np.vstack([Fb, Fp + len(Vb)]), 0.5,
                           [0, 0, 0.01])
    r = check_dexnet(scene, [0, 0, 0.02], DOWN, 0.01, 0, ONLY_OWN)
    assert not r.sealed and r.cause == "no_seal" and "through the cone faces" in r.detail
    assert r.numbers["cone_intrusion"] == pytest.approx(0.04 - D["cone_height"], abs=1e-4)
    assert r.numbers["perimeter_strain"] < 1e-6 and r.numbers["cone_strain"] < 1e-4


def test_tilt_tolerance_follows_the_strain_limit():
    # an approach tilted by t from the plate normal: the flexion spring along the tilt is
    # stretched by up to 1 / cos t - 1 (6.4 % at 20 deg, 15.5 % at 30 deg; the 10 % limit at 24.6 deg)
    scene = plate()
    tilted = lambda deg: axis_angle_R([0, 1.0, 0], np.radians(deg)) @ DOWN
    ok = check_dexnet(scene, [0, 0, 0.02], tilted(20), 0.01, 0, ONLY_OWN)
    assert ok.sealed and ok.success and ok.numbers["flexion_strain"] <= 1 / np.cos(np.radians(20)) - 1 + 1e-3
    bad = check_dexnet(scene, [0, 0, 0.02], tilted(30), 0.01, 0, ONLY_OWN)
    assert not bad.sealed and bad.cause == "no_seal" and bad.numbers["flexion_strain"] > D["strain_limit"]


def test_bad_pose_raises():
    with pytest.raises(ValueError):
        check_dexnet(plate(), [0, np.nan, 0.02], DOWN, 0.01, 0, ONLY_OWN)
    with pytest.raises(ValueError):
        check_dexnet(plate(), [0, 0, 0.02], [0, 0, 0], 0.01, 0, ONLY_OWN)


def test_judge_runs_all_three_on_a_centred_bag_grasp():
    scene = make_scene(1, size="big", tilt_deg=0, orientation_deg=0)
    p, n = bag_surface_point(scene, 0, body_center_local(scene.bags[0].mesh))
    v = judge(scene, p, -n, seed=(0, 1))
    assert v.ring.success and v.lip.success and v.dexnet.success and v.dexnet.cause == ""
    again = judge(scene, p, -n, seed=(0, 1))
    assert again.dexnet.detail == v.dexnet.detail and again.dexnet.numbers == v.dexnet.numbers


def _imports(path):
    """Module names a source file imports: relative ones as bag_sim.<name>."""
    out = set()
    for node in ast.walk(ast.parse(Path(path).read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = "bag_sim" + ("." + node.module if node.module else "")
                out |= {base} if node.module else {base + "." + a.name for a in node.names}
            else:
                out.add(node.module)
    return out


def test_imports_nothing_of_the_other_judges_or_the_strategies():
    pkg = Path(__file__).resolve().parents[2] / "src" / "bag_sim"
    seen, todo = set(), ["bag_sim.dexnet_judge"]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        path = pkg / (name.split(".", 1)[1] + ".py")
        todo += [m for m in _imports(path) if m.startswith("bag_sim.") and (pkg / (m.split(".", 1)[1] + ".py")).exists()]
    assert "bag_sim.geometry" in seen and "bag_sim.bag" in seen          # the walk did follow the imports
    assert not seen & {"bag_sim.oracle", "bag_sim.lip_model", "bag_sim.judge", "bag_sim.execution"}, seen
    every = set().union(*(_imports(pkg / (m.split(".", 1)[1] + ".py")) for m in seen))
    assert not [m for m in every if m and (m.startswith("bag_perception") or "seal_aware" in m)]


class _OnlyOwnSection(dict):
    """Physics holding the judge's own section; asking for any other key fails the test."""

    def __getitem__(self, key):
        assert key == SECTION, f"the Dex-Net judge read physics section {key!r}"
        return dict.__getitem__(self, key)

    def get(self, key, default=None):
        assert key == SECTION, f"the Dex-Net judge read physics section {key!r}"
        return dict.get(self, key, default)


def test_reads_only_its_own_physics_section():
    physics = _OnlyOwnSection({SECTION: D})
    # A seal, a rim past the edge, a step under the rim, a bag too heavy for the hold: every
    # stage of the judge runs, reading nothing but its section.
    outcomes = [check_dexnet(plate(), [0, 0, 0.02], DOWN, 0.01, 0, physics),
                check_dexnet(plate(), [0.09, 0, 0.02], DOWN, 0.01, 0, physics),
                check_dexnet(plate(steps=[(0.005, 0.02)]), [0, 0, 0.02], DOWN, 0.01, 0, physics),
                check_dexnet(plate(mass=3.0, com=(0.1, 0, 0.01)), [0, 0, 0.02], DOWN, 0.01, 0, physics)]
    assert outcomes[0].success and not any(r.success for r in outcomes[1:])
    assert len({r.cause for r in outcomes[1:]}) >= 2


def test_every_cause_is_a_pick_cause_and_the_hold_causes_follow_a_seal():
    assert all(causes.code(c) not in (causes.NONE, causes.UNKNOWN) for c in CAUSES)
    # the controller's seal feedback retries after these and only these
    assert set(CAUSES) & SEAL_CAUSES == {"no_contact", "port", "off_body", "straddles_edge", "no_seal"}
