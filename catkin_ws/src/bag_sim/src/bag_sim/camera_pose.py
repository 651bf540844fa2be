"""Where the D435 stands: the cell's camera pose per scene (physics.yaml `camera`).

`fixed`: the pose of config/camera_extrinsics.yaml (straight down, 0.65 m), for every scene.
`drawn`: one pose per scene, drawn from the declared spans (elevation of the optical axis
above the table plane, distance from the look-at point along the axis, yaw about the table
normal, a small look-at offset from the workspace centre), deterministic from the scene
seed on its own random stream, so no other draw of the scene shifts. The camera is level
(image x parallel to the table), as a camera on a stand is mounted.

Either way the result is an extrinsics dict in load_extrinsics' layout: what
write_extrinsics writes and the rosbag / scene publisher send as /tf_static, so perception
learns the pose exactly as in a real cell (tf from the calibration file)."""
import numpy as np

from .config import extrinsics_with_optical, load_extrinsics, load_physics
from .geometry import make_T
from .scene import WORKSPACE_CENTER

POSE_MODELS = ("fixed", "drawn")
POSE_STREAM = 7919   # the camera draw's own stream of the scene seed
POSE_KEYS = ("elevation_deg", "distance", "yaw_deg")


def pose_model(physics=None, override=None):
    """The pose model in force: `override` if given, else physics.yaml's camera.pose_model."""
    model = override or (physics or load_physics())["camera"]["pose_model"]
    if model not in POSE_MODELS:
        raise ValueError("camera pose model must be one of %s, got %r" % (POSE_MODELS, model))
    return model


def draw_pose(seed, physics=None):
    """{elevation_deg, distance, yaw_deg, look_at} for the scene of `seed` (sample_pose on
    the scene seed's own stream)."""
    return sample_pose(np.random.default_rng([int(seed), POSE_STREAM]), physics)


def sample_pose(rng, physics=None):
    """{elevation_deg, distance, yaw_deg, look_at} drawn with `rng`, uniform over the declared
    spans (look_at: the workspace centre moved by up to look_at_offset in x, y). The one rule
    for a drawn camera: scenes (draw_pose) and detector datasets (bag_sim.dataset) use it."""
    spans = (physics or load_physics())["camera"]
    pose = {k: float(rng.uniform(*_span(spans, k))) for k in POSE_KEYS}
    off = float(spans["look_at_offset"])
    dx, dy = rng.uniform(-off, off, 2)
    pose["look_at"] = [WORKSPACE_CENTER[0] + float(dx), WORKSPACE_CENTER[1] + float(dy), 0.0]   # on the table top
    return pose


def _span(spans, key):
    lo, hi = (float(v) for v in spans[key])
    if key == "elevation_deg":  # the span's calibratable scalar: its lower end raised
        lo += float(spans["elevation_floor_raise_deg"])
    if not lo <= hi:
        raise ValueError("physics.yaml camera.%s: span [%g, %g] is empty" % (key, lo, hi))
    return lo, hi


def optical_pose(elevation_deg, distance, yaw_deg, look_at):
    """base_link -> camera_color_optical_frame (4x4) of a level camera whose optical axis
    meets `look_at` at `elevation_deg` above the table plane from `distance`, looking
    horizontally along yaw_deg (from base_link +x). Straight down (90 deg) at yaw 0 gives
    config/camera_extrinsics.yaml's orientation: image right = -y, image down = -x."""
    e, psi = np.radians(elevation_deg), np.radians(yaw_deg)
    horizontal = np.array([np.cos(psi), np.sin(psi), 0.0])
    z = np.cos(e) * horizontal + np.array([0.0, 0.0, -np.sin(e)])      # optical axis
    x = np.cross(horizontal, [0.0, 0.0, 1.0])                           # level: image right
    y = np.cross(z, x)                                                  # image down
    R = np.stack([x, y, z], 1)
    return make_T(R, np.asarray(look_at, float) - distance * z)


def scene_extrinsics(seed, model=None, physics=None, fixed_path=None):
    """The extrinsics of the scene of `seed` under the pose model (see pose_model): the
    calibration file itself for `fixed`, the file's frames with the drawn pose for `drawn`."""
    template = load_extrinsics(fixed_path)
    if pose_model(physics, model) == "fixed":
        return template
    pose = draw_pose(seed, physics)
    return extrinsics_with_optical(template, optical_pose(**pose))


def scene_camera(seed, width=848, height=480, model=None, physics=None, fixed_path=None):
    """The D435 of the scene of `seed` (camera.d435 at scene_extrinsics)."""
    from .camera import d435
    return d435(width, height, extrinsics=scene_extrinsics(seed, model, physics, fixed_path), physics=physics)
