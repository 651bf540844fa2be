"""Intel D435 model: ray-cast colour, depth and organized cloud with ground truth.
The camera (intrinsics, pose, rays) and the frame it renders live here; the ray cast and
shading in `shading`, the sensor noise in `depth_noise`, the ground-truth boxes in `labels`.

Depth noise is Intel's model applied in the disparity domain: disparity d = f*b/z gets
N(0, subpixel) noise, so the depth RMS is z^2 * subpixel / (f * b) to first order.
Frames: everything returned is in `camera_color_optical_frame` (x right, y down, z out
of the lens); the colour image is registered to depth (one shared intrinsic).
"""
from dataclasses import dataclass, field

import numpy as np

from .config import load_extrinsics, load_physics
from .depth_noise import apply_depth_noise, colour_noise
from .labels import boxes_from_labels  # noqa: F401 (callers take it from the camera)
from .shading import GAMMA_LUT, clean_frame


@dataclass
class Camera:
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    T_base_opt: np.ndarray           # camera_color_optical_frame -> base_link
    T_base_link: np.ndarray = None   # camera_link -> base_link
    T_link_opt: np.ndarray = None
    baseline: float = 0.05
    subpixel: float = 0.08
    min_depth: float = 0.195
    max_depth: float = 10.0
    depth_unit: float = 0.001
    frame_id: str = "camera_color_optical_frame"
    parent_frame: str = "base_link"
    link_frame: str = "camera_link"
    _dirs: np.ndarray = None
    _world_rays: tuple = None

    @property
    def K(self):
        return np.array([[self.fx, 0, self.cx], [0, self.fy, self.cy], [0, 0, 1.0]])

    def ray_dirs(self):
        """(H,W,3) camera-frame ray directions with z = 1 (so t_hit is the depth)."""
        if self._dirs is None:
            u, v = np.meshgrid(np.arange(self.width, dtype=np.float64), np.arange(self.height, dtype=np.float64))
            self._dirs = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy,
                                   np.ones_like(u)], -1)
        return self._dirs

    def world_rays(self):
        """(camera-frame float32 dirs (N,3), base_link dirs, unit view dirs), cached for
        the current pose: ~18 ms per 848x480 frame that only a camera move changes."""
        key = self.T_base_opt.tobytes()
        if self._world_rays is None or self._world_rays[0] != key:
            R32 = self.T_base_opt[:3, :3].astype(np.float32)
            dirs_c = self.ray_dirs().reshape(-1, 3).astype(np.float32)
            dirs_w = dirs_c @ R32.T
            view = dirs_w / np.sqrt(np.einsum("ij,ij->i", dirs_w, dirs_w))[:, None]
            for a in (dirs_c, dirs_w, view):
                a.flags.writeable = False
            self._world_rays = (key, dirs_c, dirs_w, view)
        return self._world_rays[1:]

    def noise_sigma(self, z):
        """Intel's depth RMS at depth z (m)."""
        return z * z * self.subpixel / (self.fx * self.baseline)

    def project(self, P_base):
        """base_link points (N,3) -> pixel (N,2) and depth (N,)."""
        R, t = self.T_base_opt[:3, :3], self.T_base_opt[:3, 3]
        Pc = (np.asarray(P_base) - t) @ R
        return np.stack([self.fx * Pc[:, 0] / Pc[:, 2] + self.cx, self.fy * Pc[:, 1] / Pc[:, 2] + self.cy], 1), Pc[:, 2]


def d435(width=848, height=480, extrinsics=None, physics=None, look_at=None):
    """D435 at `width` x `height` with the 87 deg horizontal depth FOV (square pixels:
    f = W / (2 tan(87/2)) -> 446.8 px at 848 wide, vertical FOV 56.5 deg at 848x480)."""
    phys = physics or load_physics()
    d = phys["d435"]
    ex = extrinsics if isinstance(extrinsics, dict) else load_extrinsics(extrinsics)
    f = width / (2.0 * np.tan(np.radians(d["hfov_deg"]) / 2.0))
    return Camera(width=int(width), height=int(height), fx=f, fy=f, cx=(width - 1) / 2.0,
                  cy=(height - 1) / 2.0, T_base_opt=ex["T_base_opt"], T_base_link=ex["T_base_link"],
                  T_link_opt=ex["T_link_opt"], baseline=d["baseline"], subpixel=d["subpixel"],
                  min_depth=d["min_depth"], max_depth=d["max_depth"], depth_unit=d["depth_unit"],
                  frame_id=ex["optical_frame"], parent_frame=ex["parent_frame"], link_frame=ex["camera_frame"])


@dataclass
class Frame:
    rgb: np.ndarray          # (H,W,3) uint8
    depth: np.ndarray        # (H,W) float32 metres, NaN invalid (measured)
    depth_true: np.ndarray   # (H,W) float32 metres, NaN where no surface
    points: np.ndarray       # (H,W,3) float32 in camera_color_optical_frame, NaN invalid
    bag_id: np.ndarray       # (H,W) int16, index of the bag in scene.bags, -1 none
    part: np.ndarray         # (H,W) uint8 part id (bag.PART_*)
    normal: np.ndarray       # (H,W,3) float32 true unit normal in camera frame (toward camera)
    obj_id: np.ndarray       # (H,W) int16 index into scene.objects, -1 none
    boxes: list              # [{bag_id, xmin, ymin, xmax, ymax, size, colour, pixels}]
    camera: Camera = None
    stamp: float = 0.0
    extra: dict = field(default_factory=dict)


def render(scene, cam, seed=0, noise=True, physics=None, shadows=True, depth=True):
    """Renders one D435 frame of `scene` (see Frame). Same seed -> same frame.
    noise=False: ideal depth and colour; depth=False: skip the depth model (colour only,
    depth/points are then the ideal values)."""
    phys = (physics or load_physics())["d435"]
    rng = np.random.default_rng([int(seed), 2718])
    H, W = cam.height, cam.width
    N = H * W
    cl = clean_frame(scene, cam, shadows)
    col = cl["col"].copy() if noise else cl["col"]
    z = cl["z_true"].copy()
    dirs_c = cl["dirs_c"]
    if noise and depth:
        z = apply_depth_noise(z, cl, cam, phys, rng)
    if noise:
        col += phys["color_noise"] * colour_noise(rng, N)
    rgb = GAMMA_LUT[np.clip(col * 4095, 0, 4095).astype(np.int32)].reshape(H, W, 3)
    depth = z.reshape(H, W)
    points = (dirs_c * z[:, None]).reshape(H, W, 3)
    return Frame(rgb=rgb, depth=depth, depth_true=cl["z_true"].reshape(H, W), points=points,
                 bag_id=cl["bag_id"], part=cl["part"], normal=cl["normal_c"], obj_id=cl["obj"],
                 boxes=[dict(b) for b in cl["boxes"]], camera=cam)
