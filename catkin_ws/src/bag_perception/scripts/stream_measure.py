"""What the stream bench measures besides the tracer: each process's CPU time and RSS from
/proc, sampled while the stream runs, and the core alone (pipeline_bench, conversion_bench)
on the same frames and core for reference."""
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

from stream_session import MANAGER_CPU

CORE_REPEAT = 15  # pipeline_bench repeats per frame for the core reference


def proc_cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def proc_rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def sample_until(ps, watched, seconds, rss_log=None, published=None):
    """Sleeps `seconds`, sampling RSS of `watched` processes (and the frames published so
    far) every second; t counts from the first sample of the log."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        if rss_log is not None:
            if not rss_log:
                rss_log.append({"start": time.monotonic()})
            row = {"t": time.monotonic() - rss_log[0]["start"], "published": published() if published else 0}
            for name in watched:
                pid = ps.pids().get(name)
                if pid:
                    row[name] = proc_rss_mb(pid)
            rss_log.append(row)
        time.sleep(1.0)


CORE_STRATEGIES = ("normal_error", "z_error", "ascc", "seal_aware")


def pipeline_bench_rows(args, *extra):
    """pipeline_bench pinned to the manager's core on every frame the stream loops: its
    rows at the stream's resolution."""
    pcds = sorted(str(p) for p in Path(args.frames_dir).glob("*.pcd"))
    out = subprocess.run(["nice", "-n", "19", "taskset", "-c", MANAGER_CPU, args.pipeline_bench,
                          "--repeat", str(CORE_REPEAT), *extra, *pcds], check=True, capture_output=True,
                         text=True).stdout
    return [r for r in json.loads(out) if r.get("resolution") == f"{args.width}x{args.height}"
            and "total_median_ms" in r]


def median_over_frames(rows, key):
    """The median over the frames of one strategy's per-frame medians (seal_aware on its
    own preset, keep 1.0; the others on the paper's, keep 0.25)."""
    keep = 1.0 if key == "seal_aware" else 0.25
    vals = [r["total_median_ms"] for r in rows if r["strategy"] == key
            and abs(r.get("keep_nearest_fraction", 0.25) - keep) < 1e-6]
    return statistics.median(vals) if vals else float("nan")


def core_times(args, out_dir):
    """The core alone on the same frames and core, median ms per strategy (preprocessing +
    grasp): back to back (the reference of the goals), and each strategy alone paced at
    the stream's rate, idle between frames as a deployed nodelet is."""
    rows = pipeline_bench_rows(args)
    paced = {key: pipeline_bench_rows(args, "--only", key, "--pace-hz", str(args.rate)) for key in CORE_STRATEGIES}
    (out_dir / "stream_core.json").write_text(json.dumps({"back_to_back": rows, "paced": paced}, indent=1))
    med = {key: median_over_frames(rows, key) for key in CORE_STRATEGIES}
    med["paced"] = {key: median_over_frames(paced[key], key) for key in CORE_STRATEGIES}
    return med


def conversion_times(args):
    """conversion_bench (beside pipeline_bench) on one frame: fromROSMsg vs toCloud vs a box window."""
    exe = Path(args.pipeline_bench).with_name("conversion_bench")
    pcd = sorted(Path(args.frames_dir).glob("big_t00*.pcd"))[0]
    out = subprocess.run(["nice", "-n", "19", "taskset", "-c", MANAGER_CPU, str(exe), str(pcd)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)
