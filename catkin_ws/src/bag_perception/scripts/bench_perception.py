#!/usr/bin/env python3
"""make bench, perception part: per-stage median latency of the C++ core and of the same
pipeline in Open3D, on the real captures at 640x480 (and resampled to 848x480 and
1280x720) and on the organized clouds given with --clouds (make bench: bag_sim D435
frames, 848x480, named sim_*), both pinned to one core in the same run. Writes
results/bench/perception.{json,md}.
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
GOAL_MS, GOAL_RATIO = 20.0, 2.0


def one_core(cmd):
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    return subprocess.run(["taskset", "-c", "0"] + cmd, check=True, capture_output=True, text=True, env=env).stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=os.environ.get("BAGPICK_REAL_DATA", str(HERE.parents[3] / "../shared/data/real")))
    parser.add_argument("--out", default=str(HERE.parents[3] / "results" / "bench"))
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--bench-bin", required=True, help="path to pipeline_bench")
    parser.add_argument("--clouds", nargs="*", default=[], metavar="PCD",
                        help="further organized clouds in the camera frame, timed beside the captures")
    args = parser.parse_args()
    out = Path(args.out)
    clouds_dir = out / "clouds"
    clouds_dir.mkdir(parents=True, exist_ok=True)
    captures = sorted(str(p) for p in Path(args.data).glob("*.pcd"))
    if not captures:
        sys.exit(f"bench_perception: no .pcd captures in {args.data}")
    missing = [c for c in args.clouds if not Path(c).is_file()]
    if missing:
        sys.exit(f"bench_perception: no such cloud {', '.join(missing)}")
    captures += args.clouds
    cpp = json.loads(one_core([args.bench_bin, "--repeat", str(args.repeat), "--out-dir", str(clouds_dir)] + captures))
    pcds = sorted({row["pcd"] for row in cpp})
    o3d = json.loads(one_core([sys.executable, str(HERE / "bench_open3d_pipeline.py"), "--repeat", str(args.repeat)] + pcds))
    o3d_by_key = {(r["pcd"], r["strategy"]): r for r in o3d}

    lines = ["# Perception benchmark (one core, medians of %d runs)" % args.repeat, "",
             "Preprocessing + normals + scoring per frame, C++ core vs the same pipeline in Open3D/numpy.",
             "Clouds: the real 640x480 captures, the clouds given with `--clouds` (`make bench`: bag_sim "
             "D435 frames `sim_*`, 848x480, of the experiment's scenes), and the same clouds nearest-pixel "
             "resampled. The C++ strategies take turns within each repeat (the ratios between them are "
             "measured under the same machine state).", "",
             "| cloud | resolution | strategy | C++ ms | Open3D ms | ratio | C++ stages (ms) |",
             "|---|---|---|---:|---:|---:|---|"]
    rows, extra, failed = [], [], []
    for r in cpp:
        if "error" in r:
            failed.append(r)
            continue
        other = o3d_by_key.get((r["pcd"], r["strategy"]))
        if other is None:  # strategies beyond the paper have no Open3D twin
            extra.append(r)
            continue
        ratio = other["total_median_ms"] / r["total_median_ms"]
        stages = ", ".join(f"{k} {v:.1f}" for k, v in r["stage_median_ms"].items())
        lines.append(f"| {r['cloud']} | {r['resolution']} | {r['strategy']} | {r['total_median_ms']:.1f} | "
                     f"{other['total_median_ms']:.1f} | {ratio:.1f}x | {stages} |")
        rows.append({**r, "open3d": other, "ratio": ratio})
    if extra:
        ne = {(r["pcd"]): r["total_median_ms"] for r in rows if r["strategy"] == "normal_error"}
        lines += ["", "Other strategies (C++ only), per-frame time relative to normal_error on the same cloud "
                  "(`fusion_5_median`: the per-pixel median of 5 frames that the fused variant adds before "
                  "preprocessing):", "",
                  "| cloud | resolution | strategy | keep fraction | C++ ms | x normal_error |", "|---|---|---|---:|---:|---:|"]
        for r in extra:
            lines.append(f"| {r['cloud']} | {r['resolution']} | {r['strategy']} | {r.get('keep_nearest_fraction', '')} | "
                         f"{r['total_median_ms']:.1f} | {r['total_median_ms'] / ne[r['pcd']]:.2f} |")
    for r in failed:
        lines.append(f"\n{r['cloud']} {r['resolution']} {r['strategy']} (keep {r.get('keep_nearest_fraction')}): "
                     f"no grasp: {r['error']}")
    sa = [r for r in extra if r["strategy"] == "seal_aware" and r.get("keep_nearest_fraction") == 1.0
          and r["resolution"] == "848x480"]
    if sa:
        worst = max(sa, key=lambda r: r["total_median_ms"] / ne[r["pcd"]])
        x = worst["total_median_ms"] / ne[worst["pcd"]]
        lines += ["", f"Goal at 848x480: seal_aware (keep 1.0) within 2x of normal_error's per-frame time -> "
                      f"worst {x:.2f}x on {worst['cloud']} ({'met' if x <= 2.0 else 'NOT met'})."]
    at_848 = [r for r in rows if r["resolution"] == "848x480"]
    worst_ms = max(r["total_median_ms"] for r in at_848)
    worst_ratio = min(r["ratio"] for r in rows)
    lines += ["", f"Goal at 848x480: < {GOAL_MS:.0f} ms median -> worst {worst_ms:.1f} ms "
                  f"({'met' if worst_ms < GOAL_MS else 'NOT met'}); >= {GOAL_RATIO:.0f}x Open3D -> worst ratio "
                  f"{worst_ratio:.1f}x ({'met' if worst_ratio >= GOAL_RATIO else 'NOT met'})."]
    (out / "perception.json").write_text(json.dumps(rows + extra, indent=2))
    (out / "perception.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
