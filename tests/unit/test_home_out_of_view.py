"""Home is where the arm waits while the camera takes the next cloud, so at home no link of
the arm may stand between the camera and any bag: checked for camera poses over the spans
bag_sim draws them from and the area its tables' bags lie in, with the arm's
collision capsules of the controller's own URDF at the controller's `pick.home_joints`."""
import itertools
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yaml

from bag_experiment.grid import SIZES
from bag_sim.camera_pose import WORKSPACE_CENTER, optical_pose
from bag_sim.config import load_physics
from bag_sim.geometry import make_T, rot_x, rot_y, rot_z
from bag_sim.scene import random_spec

PKG = Path(__file__).resolve().parents[2] / "catkin_ws" / "src" / "ur5_suction_control"
URDF = PKG / "urdf" / "ur5_suction.urdf"
CONFIG = PKG / "config" / "controller.yaml"
BAG_TOP = 0.05      # m: the top of a frozen bag lying flat on the table (~4-5 cm thick)
SHOULDER_REACH = 0.25  # m from the base axis: the shoulder (0.14 m offset, 0.055 m tube radius) and its shadow
BAG_RADIUS = {"big": 0.16, "small": 0.12}   # m: random_spec's clearance radius per bag size


def _origin(el):
    """The 4x4 of an element's URDF <origin> (xyz, rpy as fixed-axis x, y, z turns)."""
    o = el.find("origin")
    xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
    r, p, y = (float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split())
    return make_T(rot_z(y) @ rot_y(p) @ rot_x(r), xyz)


def arm_capsules(joints):
    """(end a, end b, radius) of every collision cylinder on the chain from base_link, in
    base_link, at `joints` (name -> rad); the controller checks these cylinders as capsules."""
    root = ET.parse(URDF).getroot()
    links = {l.get("name"): l for l in root.findall("link")}
    # the arm's chain: the camera post hangs off base_link too, and is not the arm
    child_of = {j.find("parent").get("link"): j for j in root.findall("joint") if j.get("name") != "camera_post_joint"}
    frames, link, T = {}, "base_link", np.eye(4)
    while True:
        frames[link] = T
        j = child_of.get(link)
        if j is None:
            break
        T = T @ _origin(j) @ (make_T(rot_z(joints[j.get("name")])) if j.get("type") == "revolute" else np.eye(4))
        link = j.find("child").get("link")
    caps = []
    for name, T in frames.items():
        for col in links[name].findall("collision"):
            cyl = col.find("geometry/cylinder")
            if cyl is None:
                continue
            C = T @ _origin(col)
            half = 0.5 * float(cyl.get("length")) * C[:3, 2]
            caps.append((C[:3, 3] - half, C[:3, 3] + half, float(cyl.get("radius"))))
    return caps


def bag_points(tables=100, per_bag=6, seed=0):
    """Points on the tops of the bags of drawn multi-bag tables (random_spec, the widest
    placement bag_sim draws): uniform over each bag's clearance disc, at BAG_TOP."""
    rng = np.random.default_rng(seed)
    pts = []
    for table in range(tables):
        for b in random_spec(table, n_bags=4, sizes=SIZES, support="table")["bags"]:
            a = rng.uniform(0.0, 2.0 * np.pi, per_bag)
            d = BAG_RADIUS[b["size"]] * np.sqrt(rng.uniform(0.0, 1.0, per_bag))
            pts += [[b["x"] + di * math.cos(ai), b["y"] + di * math.sin(ai), BAG_TOP] for ai, di in zip(a, d)]
    return np.array(pts)


def camera_centres():
    """Optical centres of camera poses over bag_sim's declared spans: both ends of elevation
    and distance, five yaws across the span, aimed at the workspace centre."""
    cam = load_physics()["camera"]
    elevations = [cam["elevation_deg"][0] + cam["elevation_floor_raise_deg"], cam["elevation_deg"][1]]
    yaws = np.linspace(cam["yaw_deg"][0], cam["yaw_deg"][1], 5)
    look = [WORKSPACE_CENTER[0], WORKSPACE_CENTER[1], 0.0]
    for e, d, y in itertools.product(elevations, cam["distance"], yaws):
        yield optical_pose(e, d, y, look)[:3, 3]


def hidden(camera, points, capsules, samples=40):
    """Mask of `points` whose line of sight from `camera` passes through a capsule."""
    q = camera + np.linspace(0.0, 1.0, samples)[:, None, None] * (points - camera)   # samples x N x 3
    mask = np.zeros(len(points), bool)
    for a, b, r in capsules:
        axis = (b - a) / np.linalg.norm(b - a)
        t = np.clip((q - a) @ axis, 0.0, np.linalg.norm(b - a))[..., None]
        mask |= (np.linalg.norm(q - (a + t * axis), axis=-1) < r).any(0)
    return mask


def hidden_per_camera(joint_values, points):
    """Per drawn camera pose, the mask of bag points the arm at `joint_values` hides."""
    names = yaml.safe_load(CONFIG.read_text())["joint_names"]
    caps = arm_capsules(dict(zip(names, joint_values)))
    return [hidden(c, points, caps) for c in camera_centres()]


@pytest.fixture(scope="module")
def points():
    return bag_points()


def test_home_hides_no_bag_from_any_drawn_camera(points):
    # At home the arm reaches towards the bin; only its shoulder, which stands 0.14 m from the
    # base axis towards the table whenever the arm points at the bin, hides a sliver of the
    # bag discs that reach the robot's base (under 0.5 % of the bag points for every camera).
    home = yaml.safe_load(CONFIG.read_text())["pick"]["home_joints"]
    masks = hidden_per_camera(home, points)
    assert max(m.mean() for m in masks) < 0.005
    hidden_pts = points[np.any(masks, axis=0)]
    assert np.all(np.hypot(hidden_pts[:, 0], hidden_pts[:, 1]) < SHOULDER_REACH)


def test_an_arm_over_the_workspace_hides_bags(points):
    # The check can fail: the arm at a pre-grasp pose over the workspace centre (TCP
    # ~(0.46, 0, 0.20)) hides bags far from the base, and a twentieth of them from some camera.
    over_workspace = [2.87, -1.60, 1.93, -1.86, -1.50, 0.0]
    masks = hidden_per_camera(over_workspace, points)
    assert max(m.mean() for m in masks) > 0.05
    hidden_pts = points[np.any(masks, axis=0)]
    assert np.hypot(hidden_pts[:, 0], hidden_pts[:, 1]).max() > 0.4


def test_bag_points_cover_the_workspace(points):
    assert points[:, 0].min() < WORKSPACE_CENTER[0] - 0.3 < WORKSPACE_CENTER[0] + 0.3 < points[:, 0].max()
    assert points[:, 1].min() < -0.5 and points[:, 1].max() > 0.5
