"""A flat printed target (a calibration board) mounted on the robot flange, rendered into
the D435 colour image.

The target is a grey texture on the plane z = 0 of its own frame: texture pixel (row r,
column c) covers target coordinates x = x0 + (c, c+1) / ppm, y = y0 + (r, r+1) / ppm (x to
the right of the texture, y down it). The image is rendered `SUPERSAMPLE` times finer
and area-averaged down, so edges are anti-aliased as a sensor integrates them; then the
lens / demosaic blur (`d435.color_blur_sigma`) and the sensor noise (`d435.color_noise`)
of physics.yaml are applied. Nothing else lies in front of the target (the arm is behind
it); the background is the table far below, a flat grey.
"""
from dataclasses import dataclass

import cv2
import numpy as np

from .shading import GAMMA_LUT
from .config import load_physics

SUPERSAMPLE = 4
LIGHT_DIR_BASE = np.array([0.3, -0.2, 1.0]) / np.linalg.norm([0.3, -0.2, 1.0])  # towards the light
AMBIENT, DIFFUSE = 0.35, 0.65       # share of the cell lighting that does not depend on the normal
BACKGROUND_ALBEDO = 0.30            # grey table top
INK_ALBEDO, PAPER_ALBEDO = 0.04, 0.85  # matte black toner on white paper


@dataclass
class Target:
    texture: np.ndarray     # (h, w) uint8, 0 = ink, 255 = paper
    px_per_m: float
    origin: tuple = (0.0, 0.0)  # target (x, y) of the texture's top-left corner, m


def flange_target_pose(T_base_flange, T_flange_target):
    """The target frame in base_link for a flange pose (both 4x4)."""
    return np.asarray(T_base_flange, float) @ np.asarray(T_flange_target, float)


def render_target(cam, T_base_target, target, rng, physics=None, noise=True):
    """(H, W, 3) uint8 colour image of `target` at T_base_target seen by `cam`
    (bag_sim.camera.Camera at its own T_base_opt)."""
    phys = (physics or load_physics())["d435"]
    T_opt_target = np.linalg.inv(cam.T_base_opt) @ np.asarray(T_base_target, float)
    albedo, covered = _warp_texture(cam, T_opt_target, target)
    shade = AMBIENT + DIFFUSE * _facing(T_base_target)
    table = BACKGROUND_ALBEDO * (AMBIENT + DIFFUSE * LIGHT_DIR_BASE[2])
    linear = covered * albedo * shade + (1.0 - covered) * table
    linear = cv2.resize(linear.astype(np.float32), (cam.width, cam.height), interpolation=cv2.INTER_AREA)
    if noise:
        linear = cv2.GaussianBlur(linear, (0, 0), phys["color_blur_sigma"])
        linear = linear + phys["color_noise"] * rng.standard_normal(linear.shape).astype(np.float32)
    grey = GAMMA_LUT[np.clip(linear * 4095 + 0.5, 0, 4095).astype(np.int32)]
    return np.repeat(grey[:, :, None], 3, axis=2)


def _facing(T_base_target):
    """Lambert term of the printed face, whose normal is the target's -z (towards a camera
    that sees the texture the right way round)."""
    normal = -np.asarray(T_base_target, float)[:3, 2]
    return float(max(0.0, normal @ LIGHT_DIR_BASE))


def _warp_texture(cam, T_opt_target, target):
    """Albedo and coverage (0..1) of the target on the supersampled image grid."""
    s = SUPERSAMPLE
    H = _texture_to_image(cam, T_opt_target, target, s)
    size = (cam.width * s, cam.height * s)
    tex = INK_ALBEDO + (PAPER_ALBEDO - INK_ALBEDO) * (target.texture.astype(np.float32) / 255.0)
    albedo = cv2.warpPerspective(tex, H, size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    covered = cv2.warpPerspective(np.ones_like(tex), H, size, flags=cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    return albedo, covered


def _texture_to_image(cam, T_opt_target, target, s):
    """Homography from texture pixel indices (c, r) to supersampled image pixel indices.
    Pixel index i has its centre at coordinate i: texture (c, r) lies at target x = x0 +
    (c + 0.5) / ppm, and image coordinate u is supersampled index s (u + 0.5) - 0.5."""
    if T_opt_target[2, 3] <= 0:
        raise ValueError("the target lies behind the camera (z = %.3f m)" % T_opt_target[2, 3])
    x0, y0 = target.origin
    k = 1.0 / target.px_per_m
    tex_to_plane = np.array([[k, 0, x0 + 0.5 * k], [0, k, y0 + 0.5 * k], [0, 0, 1.0]])
    plane_to_cam = T_opt_target[:3, [0, 1, 3]]
    to_super = np.array([[s, 0, 0.5 * s - 0.5], [0, s, 0.5 * s - 0.5], [0, 0, 1.0]])
    return to_super @ cam.K @ plane_to_cam @ tex_to_plane
