import numpy as np
import pytest

from bag_sim.camera import d435, render, Camera
from bag_sim.geometry import make_T, rot_x, box_mesh, apply_T
from bag_sim.scene import Scene, SceneObject, LOCATIONS, make_scene, _combine
from bag_sim.bag import PART_TABLE, PART_BODY


def plate_scene(z, tilt_deg=0.0):
    """A matte 2 m plate facing a camera at the origin (optical frame = world), at depth z,
    tilted about the x axis."""
    V, F = box_mesh(2.0, 2.0, 0.01)
    T = make_T(None, [0, 0, z]) @ make_T(rot_x(np.radians(tilt_deg)))
    V = apply_T(T, V)
    o = SceneObject(kind="table", V=V, F=F, parts=np.full(len(F), PART_TABLE, np.uint8),
                    albedo=np.array([0.5, 0.5, 0.5]), tex=V[:, :2].copy())
    sc = Scene(spec=dict(seed=0, bags=[]), objects=[o], bags=[], location=LOCATIONS[0])
    _combine(sc)
    return sc


def plain_camera():
    cam = d435()
    cam.T_base_opt = np.eye(4)
    return cam


@pytest.mark.parametrize("z", [0.5, 1.0])
def test_depth_noise_rms_matches_intel_formula(z):
    cam = plain_camera()
    sc = plate_scene(z)
    errs = []
    for s in range(3):
        fr = render(sc, cam, seed=s)
        d = fr.depth[100:380, 200:650]
        t = fr.depth_true[100:380, 200:650]
        e = (d - t)[np.isfinite(d)]
        errs.append(e)
    e = np.concatenate(errs)
    rms = np.sqrt(np.mean(e ** 2))
    expect = z * z * cam.subpixel / (cam.fx * cam.baseline)
    assert abs(rms - expect) / expect < 0.15, (rms, expect)


def test_nan_fraction_rises_with_slope():
    cam = plain_camera()
    fr_prev = -1.0
    fracs = []
    for tilt in (0, 45, 65, 75, 82):
        fr = render(plate_scene(0.8, tilt), cam, seed=1)
        hit = np.isfinite(fr.depth_true)
        fracs.append(np.isnan(fr.depth[hit]).mean())
    assert fracs[0] < 0.01
    assert all(b > a for a, b in zip(fracs[1:], fracs[2:])), fracs
    assert fracs[-1] > 0.5


def test_frame_layout_truth_and_boxes():
    sc = make_scene(2, size="big", tilt_deg=0)
    cam = d435()
    fr = render(sc, cam, seed=0)
    assert fr.rgb.shape == (480, 848, 3) and fr.rgb.dtype == np.uint8
    assert fr.points.shape == (480, 848, 3)
    assert np.array_equal(np.isnan(fr.points[..., 2]), np.isnan(fr.depth))
    ok = np.isfinite(fr.depth)
    assert np.allclose(fr.points[..., 2][ok], fr.depth[ok])
    # table pixels: true normal points to the camera (camera looks straight down)
    tab = fr.part == PART_TABLE
    n = fr.normal[tab]
    assert np.allclose(n.mean(0), [0, 0, -1], atol=1e-3)
    # the box is exactly the extent of the bag's pixels (tubing excluded)
    assert len(fr.boxes) == 1
    b = fr.boxes[0]
    m = (fr.bag_id == 0) & (fr.part != 7)
    ys, xs = np.nonzero(m)
    assert (b["xmin"], b["ymin"], b["xmax"], b["ymax"]) == (xs.min(), ys.min(), xs.max(), ys.max())
    # the bag's centre of mass projects inside its box
    uv, _ = cam.project(sc.bags[0].com_world[None])
    assert b["xmin"] < uv[0, 0] < b["xmax"] and b["ymin"] < uv[0, 1] < b["ymax"]
    # same seed -> same frame, other seed -> other noise
    fr2 = render(sc, cam, seed=0)
    assert np.array_equal(fr.rgb, fr2.rgb) and np.array_equal(fr.depth, fr2.depth, equal_nan=True)
    fr3 = render(sc, cam, seed=1)
    assert not np.array_equal(fr.depth, fr3.depth, equal_nan=True)


def test_transparent_bag_loses_more_depth_than_red_and_flying_pixels():
    cam = d435()
    res = {}
    for col in ("red", "transparent"):
        sc = make_scene(4, size="small", colour=col)
        fr = render(sc, cam, seed=0)
        body = fr.part == PART_BODY
        res[col] = np.mean(~np.isfinite(fr.depth[body]) | (np.abs(fr.depth[body] - fr.depth_true[body]) > 0.01))
    assert res["transparent"] > res["red"] + 0.3
    # flying pixels: depths strictly between the bag and what lies behind at its border
    sc = make_scene(4, size="small", colour="red", support="table")
    fr = render(sc, cam, seed=0)
    bag = fr.bag_id == 0
    edge = bag & ~np.roll(bag, 1, 1)
    bg = fr.depth_true[np.roll(edge, -2, 1)]
    fg = fr.depth_true[edge]
    d = fr.depth[edge]
    between = (d > fg + 0.005) & (d < bg - 0.005)
    assert np.nansum(between) > 5
