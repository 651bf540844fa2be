import numpy as np
import pytest

from bag_detector_py.augment import (AugmentConfig, brightness, flip_x_axis, flip_y_axis, jitter_noise, letterbox,
                                     random_augment, rotate, translate)

S = 200
RED = (220, 20, 20)


def scene(box):
    img = np.full((S, S, 3), 114, np.uint8)
    x0, y0, x1, y1 = box
    img[y0:y1, x0:x1] = RED  # pixels x0..x1-1: the box [x0, x1] in edge coordinates
    return img


def mask_box(img):
    """Axis-aligned extent (edge coordinates) of the pixels that are more red than grey."""
    r, g = img[..., 0].astype(int), img[..., 1].astype(int)
    m = (r - g) > (220 - 20 - 0) / 2
    ys, xs = np.nonzero(m)
    return np.array([xs.min(), ys.min(), xs.max() + 1, ys.max() + 1], float)


BOX = (40, 60, 120, 100)


def test_flip_about_both_axes_is_exact():
    img = scene(BOX)
    f, b = flip_y_axis(img, [BOX])
    np.testing.assert_array_equal(b[0], [S - 120, 60, S - 40, 100])
    np.testing.assert_array_equal(mask_box(f), b[0])
    f, b = flip_x_axis(img, [BOX])
    np.testing.assert_array_equal(b[0], [40, S - 100, 120, S - 60])
    np.testing.assert_array_equal(mask_box(f), b[0])


def test_rotate_quarter_turn_matches_analytic_box():
    img = scene(BOX)
    r, b, keep = rotate(img, [BOX], 90.0)
    x0, y0, x1, y1 = BOX
    expected = [y0, S - x1, y1, S - x0]  # counter-clockwise on screen about the centre
    assert keep.tolist() == [True]
    np.testing.assert_allclose(b[0], expected, atol=1e-4)
    np.testing.assert_allclose(mask_box(r), expected, atol=1.0)


@pytest.mark.parametrize("angle", [30.0, -50.0, 135.0])
def test_rotate_refits_the_rotated_rectangle(angle):
    img = scene(BOX)
    r, b, _ = rotate(img, [BOX], angle)
    x0, y0, x1, y1 = BOX
    a = np.deg2rad(angle)
    c = np.array([(x0 + x1) / 2 - S / 2, (y0 + y1) / 2 - S / 2])
    cx = np.cos(a) * c[0] + np.sin(a) * c[1] + S / 2
    cy = -np.sin(a) * c[0] + np.cos(a) * c[1] + S / 2
    hw = abs(np.cos(a)) * (x1 - x0) / 2 + abs(np.sin(a)) * (y1 - y0) / 2
    hh = abs(np.sin(a)) * (x1 - x0) / 2 + abs(np.cos(a)) * (y1 - y0) / 2
    expected = [cx - hw, cy - hh, cx + hw, cy + hh]
    np.testing.assert_allclose(b[0], expected, atol=1e-4)
    np.testing.assert_allclose(mask_box(r), expected, atol=1.5)  # the pixels moved with the box


def test_translate_clips_and_drops():
    img = scene(BOX)
    t, b, keep = translate(img, [BOX], 15, -20)
    np.testing.assert_allclose(b[0], [55, 40, 135, 80])
    np.testing.assert_allclose(mask_box(t), b[0], atol=0.5)
    _, b, keep = translate(img, [BOX], -100, 0)  # 20 of 80 px width stay -> dropped
    assert keep.tolist() == [False] and len(b) == 0
    _, b, keep = translate(img, [BOX], -60, 0)  # half stays -> kept and clipped
    np.testing.assert_allclose(b[0], [0, 60, 60, 100])


def test_photometric_keep_geometry():
    img = scene(BOX)
    rng = np.random.default_rng(0)
    assert brightness(img, 1.3).shape == img.shape
    assert int(brightness(img, 0.5)[0, 0, 0]) == 57
    n = jitter_noise(img, 8.0, rng)
    assert 5.0 < np.std(n.astype(float) - img) < 11.0


def test_random_combinations_keep_boxes_on_the_object():
    cfg = AugmentConfig(p_brightness=0.0, p_noise=0.0, p_rotate=0.7, p_translate=0.7, min_visible=0.99)
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(40):
        img = scene(BOX)
        out, b, lab = random_augment(img, np.array([BOX], np.float32), np.array([0]), rng, cfg)
        if len(b) == 0:
            continue
        # the re-fitted box is the box of the rotated rectangle: it contains the object's
        # pixels tightly (within 1.5 px on each side)
        np.testing.assert_allclose(mask_box(out), b[0], atol=1.5)
        checked += 1
    assert checked >= 30


def test_letterbox_keeps_aspect():
    img = np.zeros((480, 640, 3), np.uint8)
    lb, s, pad = letterbox(img, 320)
    assert lb.shape == (320, 320, 3) and s == 0.5 and pad == (0, 40)
