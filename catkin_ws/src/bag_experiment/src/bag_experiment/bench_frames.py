"""The clouds of the experiment's scenes that `make bench` times perception on: one noisy
bag_sim D435 frame of each BENCH_SCENES scene, as an organized PCD in the camera frame.
The perception benchmark takes their paths (`bench_perception.py --clouds`)."""
from pathlib import Path

from .grid import paper_grid, scene_spec

# Scenes of `make experiment` (repeat 0): each size flat and at the steepest tilt.
BENCH_SCENES = ("small_o000_t00_s000000", "small_o000_t30_s001200", "big_o000_t00_s010000", "big_o000_t30_s011200")


def bench_trials():
    """The trials of BENCH_SCENES, in that order; raises if the grid no longer has one."""
    by_id = {t.scene_id: t for t in paper_grid(0, 1)}
    missing = [s for s in BENCH_SCENES if s not in by_id]
    if missing:
        raise ValueError(f"the experiment's grid has no scene {', '.join(missing)}")
    return [by_id[s] for s in BENCH_SCENES]


def write_bench_frames(out_dir, width=848, height=480):
    """Writes out_dir/sim_<scene id>.pcd for every bench scene; returns their paths."""
    from bag_sim.camera import d435, render
    from bag_sim.io import write_pcd
    from bag_sim.scene import build_scene
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cam = d435(width, height)
    paths = []
    for trial in bench_trials():
        frame = render(build_scene(scene_spec(trial)), cam, seed=trial.seed)
        path = out_dir / f"sim_{trial.scene_id}.pcd"
        write_pcd(str(path), frame.points, frame.rgb)
        paths.append(str(path))
    return paths
