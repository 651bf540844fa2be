"""Execution error: the pose the robot really reaches is never the commanded one.

Three sources (physics.yaml `execution`):
  * hand-eye calibration error, fixed per scene (one calibration per set-up): a translation
    N(0, hand_eye_translation_sigma) per axis and a tilt of the cup axis of
    N(0, hand_eye_rotation_sigma_deg) about a random horizontal axis;
  * UR5 repeatability: uniform +-robot_repeatability per axis, per trial;
  * approach noise: the tool axis tilted by N(0, approach_noise_deg) per trial.
The oracle judges the executed pose. The per-scene draw comes from the scene's own seed,
so every strategy on a scene meets the same calibration error (the paired design).
"""
import numpy as np

from .geometry import axis_angle_R


def _random_tilt(rng, axis, sigma_deg):
    """Rotation that tilts `axis` by N(0, sigma) degrees about a random perpendicular axis."""
    ref = np.array([1.0, 0, 0]) if abs(axis[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(axis, ref)
    u /= np.linalg.norm(u)
    w = np.cross(axis, u)
    phi = rng.uniform(0, 2 * np.pi)
    k = np.cos(phi) * u + np.sin(phi) * w
    return axis_angle_R(k, np.radians(rng.normal(0.0, sigma_deg)))


def scene_calibration_error(scene_seed):
    """Standard-normal draws of the scene's hand-eye error (scaled by the physics later, so
    that calibration varies the size of the error, never its direction)."""
    rng = np.random.default_rng([int(scene_seed), 880301])
    return dict(t=rng.normal(size=3), tilt_axis_phase=rng.uniform(0, 2 * np.pi), tilt=rng.normal())


def executed_pose(cup_center, approach, scene_seed, rng, physics):
    """(cup_center, approach) the robot reaches for a commanded pose (base_link, SI)."""
    E = physics["execution"]
    c = np.asarray(cup_center, float)
    a = np.asarray(approach, float)
    a = a / np.linalg.norm(a)
    cal = scene_calibration_error(scene_seed)
    c = c + float(E["hand_eye_translation_sigma"]) * cal["t"]
    # calibration tilt: about a fixed horizontal axis of the scene
    k = np.array([np.cos(cal["tilt_axis_phase"]), np.sin(cal["tilt_axis_phase"]), 0.0])
    a = axis_angle_R(k, np.radians(float(E["hand_eye_rotation_sigma_deg"]) * cal["tilt"])) @ a
    rep = float(E["robot_repeatability"])
    c = c + rng.uniform(-rep, rep, 3)
    a = _random_tilt(rng, a, float(E["approach_noise_deg"])) @ a
    return c, a / np.linalg.norm(a)
