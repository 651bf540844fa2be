"""YG (the paper's YOLO grasp) alone on the dev grid, to compare detector weights and camera
pose models without perceiving every strategy (the ensemble perceives all of them).

Each scene is perceived exactly as the offline path perceives YG (offline.perceive_trial:
bag_sim's frame with the trial's frame seed through the scene's own camera under the pose
model, the detector's best box, grasp_cli's yolo_box preset) and judged as the ensemble's
YG column is (offline.judge_row: one attempt, the ring model, the calibrated physics).
"""
import collections
import tempfile

from bag_sim.camera_pose import pose_model, scene_camera
from bag_sim.config import load_physics
from bag_sim.scene import build_scene

from .grid import DEV_CALIBRATION_OFFSET, check_purpose, paper_grid, purpose_base, scene_spec
from .methods import experiment_methods, method_table
from .offline import BOX_STRATEGY, default_grasp_cli, judge_row, perceive_trial, perception_plan


def box_method():
    """{method: (perception, 1)} of the method that grasps at the detector's box (the method
    file whose strategy is the box strategy): the only one detector weights change."""
    name = next(m.name for m in experiment_methods() if m.strategy == BOX_STRATEGY)
    return {name: (method_table(experiment_methods())[name][0], 1)}


def dev_trials(repeat=1, scenes=None):
    """ensemble --dev's scenes: the calibration's first dev grid, REPEAT paper grids."""
    return check_purpose(paper_grid(purpose_base("dev", DEV_CALIBRATION_OFFSET), repeat)[:scenes], "dev")


def yolo_box_outcomes(trials, detectors, camera_pose_model, physics=None, cli=None, log=None):
    """{detector name: [(trial, success, cause), ...]} for `detectors` ({name: YOLO}) on every
    trial, seen by the scene's camera under `camera_pose_model`."""
    model = pose_model(override=camera_pose_model)
    methods = box_method()
    (method,), plan = methods, perception_plan(methods)
    physics, cli = physics or load_physics(), cli or default_grasp_cli()
    out = {name: [] for name in detectors}
    for i, trial in enumerate(trials):
        scene = build_scene(scene_spec(trial))
        cam = scene_camera(scene.spec["seed"], 848, 480, model=model)
        for name, detector in detectors.items():
            with tempfile.TemporaryDirectory(prefix="detector_check_") as tmp:
                perception = perceive_trial(trial, plan, cli, detector, cam, tmp)
            row = dict(trial.as_dict(), perception=perception)
            success, cause, _ = judge_row(row, physics, methods=methods, models=("ring",), cam=cam,
                                          scene=scene)[method]["ring"]
            out[name].append((trial, bool(success), cause))
        if log and (i + 1) % 10 == 0:
            log("%d/%d scenes" % (i + 1, len(trials)))
    return out


def cell_of(trial):
    return "random" if trial.random else "%d deg" % trial.tilt_deg


def summary_markdown(outcomes, camera_pose_model):
    """One row per detector: YG success (%) overall, per size and per tilt column, and the causes."""
    cells = ["0 deg", "10 deg", "20 deg", "30 deg", "random"]
    lines = ["YG on the dev grid, camera pose model %s (ring model, calibrated physics)" % camera_pose_model, "",
             "| weights | all | small | big | " + " | ".join(cells) + " | failures by cause |",
             "|---|---:|---:|---:|" + "---:|" * len(cells) + "---|"]
    for name, rows in outcomes.items():
        def rate(keep):
            hits = [ok for t, ok, _ in rows if keep(t)]
            return "%.1f" % (100.0 * sum(hits) / len(hits)) if hits else "-"
        ok = sum(s for _, s, _ in rows)
        causes = collections.Counter(c for _, s, c in rows if not s)
        lines.append("| %s | %.1f (%d/%d) | %s | %s | %s | %s |" % (
            name, 100.0 * ok / len(rows), ok, len(rows), rate(lambda t: t.size == "small"), rate(lambda t: t.size == "big"),
            " | ".join(rate(lambda t, c=c: cell_of(t) == c) for c in cells),
            ", ".join("%s %d" % kv for kv in causes.most_common()) or "-"))
    return "\n".join(lines)
