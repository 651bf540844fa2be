#!/usr/bin/env python3
"""grasp_cli's output on the bench clouds, for checking that a change of the perception code
leaves every strategy's answer unchanged.

  grasp_snapshot.py write DIR     one JSON per (cloud, case), timings removed
  grasp_snapshot.py compare A B   exit 1 and list the cases whose JSON differs

The clouds are the real captures (BAGPICK_REAL_DATA, when present) and bag_sim D435 frames
of the bench scenes (848x480); the cases are every strategy on its default input, seal_aware
with every above-table voxel kept, with a detector box and fused over five frames.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# (scene, size, orientation, tilt, seed): each size flat and at the steepest tilt.
SIM_SCENES = (("small", 0, 0, 0), ("small", 0, 30, 1200), ("big", 0, 0, 10000), ("big", 0, 30, 11200))
FUSED_FRAMES = 5


def cases(width, height):
    """{case name: grasp_cli arguments before the clouds}; a box around the image centre."""
    box = "%d,%d,%d,%d" % (width // 2 - 110, height // 2 - 90, width // 2 + 110, height // 2 + 90)
    keep_all = ["--set", "keep_nearest_fraction=1.0"]
    return {
        "normal_error": ["--strategy", "normal_error"],
        "z_error": ["--strategy", "z_error"],
        "ascc": ["--strategy", "ascc"],
        "yolo_box": ["--strategy", "yolo_box", "--box", box],
        "seal_aware_keep025": ["--strategy", "seal_aware"],
        "seal_aware": ["--strategy", "seal_aware", *keep_all],
        "seal_aware_box": ["--strategy", "seal_aware", *keep_all, "--box", box],
    }


def sim_frames(out_dir):
    """{stem: [pcd paths]}: one frame per bench scene, and FUSED_FRAMES of the first."""
    from bag_sim.camera import d435, render
    from bag_sim.io import write_pcd
    from bag_sim.scene import build_scene, random_spec
    cam = d435(848, 480)
    clouds = {}
    for size, orientation, tilt, seed in SIM_SCENES:
        scene = build_scene(random_spec(seed, size=size, tilt_deg=tilt, orientation_deg=orientation))
        stem = "sim_%s_t%02d" % (size, tilt)
        n = FUSED_FRAMES if not clouds else 1
        clouds[stem] = []
        for i in range(n):
            frame = render(scene, cam, seed=seed * 1000 + i)
            path = out_dir / ("%s_f%d.pcd" % (stem, i))
            write_pcd(str(path), frame.points, frame.rgb)
            clouds[stem].append(str(path))
    return clouds


def run_cli(cli, args, paths):
    proc = subprocess.run([cli, *args, "--candidates", *paths], capture_output=True, text=True)
    try:
        out = json.loads(proc.stdout)
    except ValueError:
        return {"exit": proc.returncode, "stderr": proc.stderr.strip()[:400]}
    out.pop("timings_ms", None)
    out.get("cloud", {}).pop("path", None)
    return out


def write(out_dir, cli):
    out_dir.mkdir(parents=True, exist_ok=True)
    data = Path(os.environ.get("BAGPICK_REAL_DATA", REPO.parent / "shared" / "data" / "real"))
    with tempfile.TemporaryDirectory() as tmp:
        clouds = {p.stem: [str(p)] for p in sorted(data.glob("*.pcd"))}
        clouds.update(sim_frames(Path(tmp)))
        for stem, paths in clouds.items():
            width, height = (848, 480) if stem.startswith("sim_") else (640, 480)
            plan = {name: (args, paths[:1]) for name, args in cases(width, height).items()}
            if len(paths) > 1:
                plan["seal_aware_fused"] = (cases(width, height)["seal_aware"], paths)
            for name, (args, frames) in plan.items():
                result = run_cli(cli, args, frames)
                (out_dir / ("%s__%s.json" % (stem, name))).write_text(json.dumps(result, indent=1, sort_keys=True))
                print("%s %s: %s" % (stem, name, result.get("error", "ok") if "exit" not in result else "exit"))


def compare(a, b):
    names = sorted({p.name for p in a.glob("*.json")} | {p.name for p in b.glob("*.json")})
    differ = [n for n in names if not ((a / n).exists() and (b / n).exists()
                                       and json.loads((a / n).read_text()) == json.loads((b / n).read_text()))]
    for n in differ:
        print("differs:", n)
    print("%d of %d cases identical" % (len(names) - len(differ), len(names)))
    return 1 if differ or not names else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    w = sub.add_parser("write")
    w.add_argument("dir", type=Path)
    w.add_argument("--grasp-cli", default=str(Path(os.environ.get("CATKIN_DEVEL", REPO / "catkin_ws" / "devel"))
                                              / "lib" / "bag_perception" / "grasp_cli"))
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = parser.parse_args()
    if args.command == "write":
        write(args.dir, args.grasp_cli)
        return 0
    return compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
