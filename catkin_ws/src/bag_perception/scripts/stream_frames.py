"""The frames the stream bench replays: bag_sim D435 frames of SCENES (PCD + colour PNG +
JSON), rendered once into a folder and reused; and the camera pose they were rendered with,
as static_tf_publisher's arguments."""
import json
from pathlib import Path

SCENES = [(size, tilt, orient) for size in ("small", "big") for tilt in (0, 30) for orient in (0, 90)]


def ensure_frames(frames_dir, width, height):
    """bag_sim D435 frames (PCD + colour PNG + JSON) of SCENES; reused when present."""
    frames_dir.mkdir(parents=True, exist_ok=True)
    if len(list(frames_dir.glob("*_color.png"))) >= len(SCENES):
        return
    from bag_sim.camera import d435, render
    from bag_sim.io import write_frame
    from bag_sim.progress import progress
    from bag_sim.scene import make_scene
    cam = d435(width, height)
    for k, (size, tilt, orient) in enumerate(progress(SCENES, desc="bag_sim frames", unit="frame")):
        scene = make_scene(100 + k, size=size, tilt_deg=tilt, orientation_deg=orient)
        write_frame(str(frames_dir), f"{size}_t{tilt:02d}_o{orient:03d}", scene, render(scene, cam, seed=100 + k))


def camera_tf_args(frames_dir):
    """`x y z qx qy qz qw parent child` of base_link -> optical frame, from a frame's JSON
    (the pose bag_sim rendered the frames with)."""
    import numpy as np
    cam = json.loads(next(Path(frames_dir).glob("*.json")).read_text())["camera"]
    T = np.array(cam["T_base_optical"])
    R, t = T[:3, :3], T[:3, 3]
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    if w > 1e-6:
        q = [(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w]
    else:  # a half turn: the axis from the largest diagonal entry
        i = int(np.argmax(np.diag(R)))
        axis = np.sqrt(np.maximum(0.0, (np.diag(R) + 1.0) / 2.0)) * np.sign(R[i] + (np.arange(3) == i))
        q = [*axis, 0.0]
    return [f"{v:.9f}" for v in (*t, *q)] + ["base_link", cam["frame_id"]]


def replay_args(frames_dir, rate, frames, whole_microsecond_stamps=False):
    """CloudReplay's parameters: the folder, the rate, how many frames, a start delay."""
    args = [f"_frames_dir:={frames_dir}", f"_rate:={rate}", f"_max_frames:={frames}", "_start_delay:=1.0"]
    if whole_microsecond_stamps:  # the same frames for all three anchors; pcl_ros' clusters keep the stamp
        args.append("_whole_microsecond_stamps:=true")
    return args
