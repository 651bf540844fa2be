"""Image + box augmentation of the paper: random brightness, rotation about the image
centre, flips about x and y, translations, jitter noise, and random combinations.

Images are HxWx3 uint8 (any channel order), boxes (N,4) float ``xmin ymin xmax ymax``
in pixels. Every geometric transform maps the box corners through the same affine
matrix as the pixels and re-fits an axis-aligned box around the four mapped corners
(exact for a rectangular object, as a bag lying flat is seen from above); boxes are
clipped to the image and dropped when less than ``min_visible`` of their area stays in it.
The training pipeline augments the letterboxed square input, so quarter turns lose
no pixels; the residual small angle keeps the growth of re-fitted boxes modest.
"""
from dataclasses import dataclass

import cv2
import numpy as np

FILL = (114, 114, 114)


@dataclass
class AugmentConfig:
    p_brightness: float = 0.5
    brightness: float = 0.35       # gain in [1-b, 1+b]
    p_rotate: float = 0.6
    quarter_turns: bool = True     # rotation = k*90 deg (exact) + a small residual angle
    max_angle_deg: float = 15.0    # residual uniform in [-max, max] (re-fitted boxes grow with it)
    p_flip_x: float = 0.5          # flip about the x axis (upside down)
    p_flip_y: float = 0.5          # flip about the y axis (mirror left-right)
    p_translate: float = 0.5
    max_shift: float = 0.15        # fraction of the image size
    p_noise: float = 0.3
    max_noise_sigma: float = 10.0  # grey levels
    min_visible: float = 0.45


def transform_boxes(boxes, M, width, height, min_visible=0.45):
    """Map boxes through a 2x3 affine ``M``; re-fit, clip, drop mostly-outside ones.
    Returns (boxes, keep_mask)."""
    boxes = np.asarray(boxes, np.float64).reshape(-1, 4)
    if len(boxes) == 0:
        return boxes.astype(np.float32), np.zeros(0, bool)
    # Boxes use pixel-edge coordinates (a box [0, W] covers the whole image); OpenCV's
    # matrix acts on pixel centres, so conjugate it by the half-pixel shift.
    M = np.asarray(M, np.float64)
    t = M[:, 2] + 0.5 - M[:, :2] @ np.array([0.5, 0.5])
    M = np.concatenate([M[:, :2], t[:, None]], 1)
    x0, y0, x1, y1 = boxes.T
    corners = np.stack([np.stack([x0, y0], -1), np.stack([x1, y0], -1),
                        np.stack([x1, y1], -1), np.stack([x0, y1], -1)], 1)  # N,4,2
    mapped = corners @ M[:, :2].T + M[:, 2]
    fit = np.concatenate([mapped.min(1), mapped.max(1)], 1)
    area = (fit[:, 2] - fit[:, 0]) * (fit[:, 3] - fit[:, 1])
    clipped = fit.copy()
    clipped[:, [0, 2]] = clipped[:, [0, 2]].clip(0, width)
    clipped[:, [1, 3]] = clipped[:, [1, 3]].clip(0, height)
    carea = (clipped[:, 2] - clipped[:, 0]).clip(0) * (clipped[:, 3] - clipped[:, 1]).clip(0)
    keep = carea >= min_visible * np.maximum(area, 1e-9)
    keep &= (clipped[:, 2] - clipped[:, 0] > 2) & (clipped[:, 3] - clipped[:, 1] > 2)
    return clipped[keep].astype(np.float32), keep


def warp(img, boxes, M, min_visible=0.45):
    h, w = img.shape[:2]
    out = cv2.warpAffine(img, M, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                         borderValue=FILL)
    b, keep = transform_boxes(boxes, M, w, h, min_visible)
    return out, b, keep


def rotation_matrix(width, height, angle_deg):
    """Rotation about the image centre, counter-clockwise on screen for positive angles."""
    return cv2.getRotationMatrix2D(((width - 1) / 2.0, (height - 1) / 2.0), angle_deg, 1.0)


def rotate(img, boxes, angle_deg, min_visible=0.45):
    h, w = img.shape[:2]
    return warp(img, boxes, rotation_matrix(w, h, angle_deg), min_visible)


def flip_y_axis(img, boxes):
    """Mirror about the vertical (y) axis: x -> W - x."""
    w = img.shape[1]
    b = np.asarray(boxes, np.float32).reshape(-1, 4).copy()
    b[:, [0, 2]] = w - b[:, [2, 0]]
    return np.ascontiguousarray(img[:, ::-1]), b


def flip_x_axis(img, boxes):
    """Mirror about the horizontal (x) axis: y -> H - y."""
    h = img.shape[0]
    b = np.asarray(boxes, np.float32).reshape(-1, 4).copy()
    b[:, [1, 3]] = h - b[:, [3, 1]]
    return np.ascontiguousarray(img[::-1]), b


def translate(img, boxes, dx, dy, min_visible=0.45):
    M = np.array([[1, 0, dx], [0, 1, dy]], np.float64)
    return warp(img, boxes, M, min_visible)


def brightness(img, gain):
    return np.clip(img.astype(np.float32) * gain, 0, 255).astype(np.uint8)


def jitter_noise(img, sigma, rng):
    n = rng.normal(0.0, sigma, img.shape).astype(np.float32)
    return np.clip(img.astype(np.float32) + n, 0, 255).astype(np.uint8)


def random_augment(img, boxes, labels, rng, cfg=None):
    """A random combination of the paper's augmentations. Returns (img, boxes, labels)."""
    cfg = cfg or AugmentConfig()
    boxes = np.asarray(boxes, np.float32).reshape(-1, 4)
    labels = np.asarray(labels, np.int64).reshape(-1)
    h, w = img.shape[:2]
    if rng.random() < cfg.p_flip_y:
        img, boxes = flip_y_axis(img, boxes)
    if rng.random() < cfg.p_flip_x:
        img, boxes = flip_x_axis(img, boxes)
    # rotation and translation composed into one warp (one resampling)
    M = np.eye(3)
    if rng.random() < cfg.p_rotate:
        angle = rng.uniform(-cfg.max_angle_deg, cfg.max_angle_deg)
        if cfg.quarter_turns:
            angle += 90.0 * rng.integers(4)
        M = np.vstack([rotation_matrix(w, h, angle), [0, 0, 1]]) @ M
    if rng.random() < cfg.p_translate:
        T = np.eye(3)
        T[0, 2] = rng.uniform(-cfg.max_shift, cfg.max_shift) * w
        T[1, 2] = rng.uniform(-cfg.max_shift, cfg.max_shift) * h
        M = T @ M
    if not np.allclose(M, np.eye(3)):
        img, boxes, keep = warp(img, boxes, M[:2], cfg.min_visible)
        labels = labels[keep]
    if rng.random() < cfg.p_brightness:
        img = brightness(img, rng.uniform(1 - cfg.brightness, 1 + cfg.brightness))
    if rng.random() < cfg.p_noise:
        img = jitter_noise(img, rng.uniform(0, cfg.max_noise_sigma), rng)
    return img, boxes, labels


def letterbox(img, size, fill=FILL):
    """Resize keeping the aspect ratio into a ``size`` x ``size`` canvas (centred).
    Returns (canvas, scale, (pad_x, pad_y))."""
    h, w = img.shape[:2]
    s = size / max(h, w)
    nw, nh = max(1, int(round(w * s))), max(1, int(round(h * s)))
    resized = cv2.resize(img, (nw, nh), interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
    canvas = np.empty((size, size, 3), np.uint8)
    canvas[:] = fill
    px, py = (size - nw) // 2, (size - nh) // 2
    canvas[py:py + nh, px:px + nw] = resized
    return canvas, s, (px, py)
