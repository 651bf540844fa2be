"""The stream bench's reports: results/bench/stream.{md,json} (every configuration, the
deployed methods, the pcl_ros anchor, the goals) and the soak's soak.{md,json}."""
import json
import os

from stream_frames import SCENES
from stream_measure import CORE_REPEAT, CORE_STRATEGIES
from stream_session import DEPLOYED, MANAGER_CPU, OTHER_CPU, STRATEGIES, deployed_name


def fmt(v, digits=1):
    return "–" if v is None or v != v else f"{v:.{digits}f}"


def strategy_rows(summary, core, labels=None):
    rows = []
    stages = summary.get("stages", {})
    settled = summary.get("settled", 0)
    for label, node, strategy, pre in STRATEGIES:
        if labels is not None and label not in labels:
            continue
        s = stages.get(f"/{node}")
        if not s:
            rows.append(f"| {label} | 0 | {settled} | – | – | – | – | – |")
            continue
        pre = summary.get("preprocess_of", {}).get(node, pre)
        pre_s = stages.get(f"/{pre}", {}) if pre else {}  # the nodelet of the output
        cpu = (s.get("cpu_ms_mean") or 0) + (pre_s.get("cpu_ms_mean") or 0)
        ref = core.get(strategy, float("nan"))
        ratio = s["latency_ms_p50"] / ref if s.get("latency_ms_p50") and ref == ref else float("nan")
        errs = ", ".join(f"{k} {v}" for k, v in s["errors"].items()) or "–"
        rows.append(f"| {label} | {fmt(s['answered_rate_hz'])} | {s['dropped']} of {settled} | "
                    f"{fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} | {fmt(ref)} / {fmt(ratio, 2)} | "
                    f"{fmt(cpu)} | {s['outputs']} poses; {errs} |")
    return rows


def stage_rows(summary):
    rows = []
    for name, s in sorted(summary.get("stages", {}).items()):
        rows.append(f"| `{name}` | {s['answered']} | {s['dropped']} | {fmt(s['wait_ms_p50'])} | "
                    f"{fmt(s['work_ms_p50'])} | {fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} | "
                    f"{fmt(s['cpu_ms_mean'])} | "
                    + ", ".join(f"{k} {fmt(v)}" for k, v in s.get("steps_ms_p50", {}).items()) + " |")
    return rows


def machine_note():
    load1, load5, _ = os.getloadavg()
    return (f"Machine: {os.cpu_count()} cores shared with other work; load average {load1:.2f} (1 min), "
            f"{load5:.2f} (5 min) at the end of the run. Every process ran with `nice -n 19`; the perception "
            f"manager pinned to CPU {MANAGER_CPU}, the detector and a standalone replay to CPU {OTHER_CPU}.")


# Frame-to-pose p99 goal per method (ms): one frame at 30 Hz; seal_aware 50.
P99_GOAL_MS = {"NE": 33.0, "ZE": 33.0, "ASCC": 33.0, "YG": 33.0, "SA": 50.0}
ZERO_DROP_LABELS = ("NE", "ZE", "ASCC")
P50_RATIO_GOAL, ANCHOR_RATIO_GOAL = 1.5, 2.0


def deployed_section(results, core, head):
    """Each method alone in a manager on one core (its Preprocess, its Grasp; the detector
    as its own process for yolo_box): what a robot runs."""
    lines = ["## One method per manager (as deployed)", "",
             "Each method alone: CloudReplay + Preprocess (the method's preset) + its Grasp + StreamTracer in one "
             "manager pinned to one core; yolo_box reads the organized cloud and the detector's boxes (the "
             "detector as its own process on the other core), so it has no Preprocess.", ""] + head
    for name, label in DEPLOYED.items():
        if name in results:
            lines += strategy_rows(results[name], core, [label])
    lines += ["", "Where the p50 goes (step p50s of the trace, ms): the message → core cloud conversion, the "
              "core's own stages as they ran in the stream (`core.*`, the names `pipeline_bench` times), the rest "
              "(hand-over between the nodelets, TF and publishing; medians do not add exactly, so the rest can be "
              "slightly negative):", ""]
    for name, label in DEPLOYED.items():
        if name in results:
            lines.append("- " + latency_split(results[name], label))
    lines += ["", paced_core_note(core), ""] if core.get("paced") else []
    lines += ["", "Process CPU per published frame: " + "; ".join(
        f"{label}: " + ", ".join(f"{n} {fmt(v)} ms" for n, v in results[name]["process_cpu_ms_per_frame"].items())
        for name, label in DEPLOYED.items() if name in results), ""]
    return lines


def paced_core_note(core):
    """The core alone paced at the stream's rate beside back to back: what the core's
    stages cost when frames come with idle time between them."""
    keys = {s[2]: s[0] for s in STRATEGIES}
    pairs = ", ".join(f"{keys[k]} {fmt(core['paced'].get(k))} vs {fmt(core.get(k))} ms" for k in CORE_STRATEGIES)
    return ("The core alone on the same frames and core, each strategy paced at the stream's rate (`pipeline_bench "
            "--only S --pace-hz RATE`, idle between frames as in the stream) vs back to back (the goals' reference), "
            f"medians: {pairs}.")


def latency_split(summary, label):
    """One method's p50 latency split into conversion, core stages and the rest."""
    stages = summary.get("stages", {})
    node = next(s[1] for s in STRATEGIES if s[0] == label)
    pre = summary.get("preprocess_of", {}).get(node, "preprocess")
    own = [stages.get(f"/{node}", {})] + ([stages[f"/{pre}"]] if f"/{pre}" in stages else [])
    steps = [st.get("steps_ms_p50", {}) for st in own]
    convert = sum(v for st in steps for k, v in st.items() if k == "to_cloud")
    core_ms = sum(v for st in steps for k, v in st.items() if k.startswith("core."))
    total = own[0].get("latency_ms_p50") or float("nan")
    rest = " (the detector, in its own process)" if label == "YG" else ""
    return (f"{label}: {fmt(total)} = to_cloud {fmt(convert)} + core stages {fmt(core_ms)} + rest "
            f"{fmt(total - convert - core_ms)}{rest}")


def goal_lines(results, core, chain_ratio):
    """Each goal of the stream benchmark, met or not, from the deployed runs of this report."""
    keys = {s[0]: s[2] for s in STRATEGIES}
    lines = ["## Goals (this run)", "", "| goal | measured | met |", "|---|---|---|"]

    def stage(label):
        node = next(s[1] for s in STRATEGIES if s[0] == label)
        return results.get(deployed_name(label), {}).get("stages", {}).get(f"/{node}", {})

    for label in ZERO_DROP_LABELS:
        st = stage(label)
        ok = st.get("dropped") == 0 and (st.get("answered_rate_hz") or 0) >= 29.5
        lines.append(f"| {label}: 30 Hz sustained, zero drops | {fmt(st.get('answered_rate_hz'))} Hz, "
                     f"{st.get('dropped', '–')} dropped | {'yes' if ok else 'no'} |")
    for label, goal in P99_GOAL_MS.items():
        p99 = stage(label).get("latency_ms_p99")
        lines.append(f"| {label}: frame-to-pose p99 < {goal:.0f} ms | {fmt(p99)} ms | "
                     f"{'yes' if p99 is not None and p99 < goal else 'no'} |")
    for label in ("NE", "ZE", "ASCC", "SA"):
        p50, ref = stage(label).get("latency_ms_p50"), core.get(keys[label], float("nan"))
        ratio = p50 / ref if p50 and ref == ref else float("nan")
        lines.append(f"| {label}: p50 ≤ {P50_RATIO_GOAL}× the core time | {fmt(p50)} / {fmt(ref)} ms = "
                     f"{fmt(ratio, 2)}× | {'yes' if ratio <= P50_RATIO_GOAL else 'no'} |")
    lines += [f"| end to end ≥ {ANCHOR_RATIO_GOAL:.0f}× faster than the pcl_ros chain (p50) | {fmt(chain_ratio, 2)}× | "
              f"{'yes' if chain_ratio >= ANCHOR_RATIO_GOAL else 'no'} |", ""]
    return lines


def write_bench_report(out_dir, results, core, args):
    lines = ["# Perception on a 30 Hz stream (`make bench-stream`)", "",
             f"{args.duration:.0f} s at {args.rate:.0f} Hz of {args.width}x{args.height} bag_sim D435 frames "
             f"({len(SCENES)} scenes, looped) per configuration, one run, the configurations one after the "
             f"other on the same frames; the first {args.warmup:.0f} s of each are warm-up. Latency = pose "
             "(or output) time − the frame's header stamp (set by CloudReplay when it publishes).", "",
             machine_note(), "",
             "Started: " + ", ".join(f"{n} {r.get('started', '?')} (load {fmt(r.get('load_average', [float('nan')])[0], 2)})"
                                     for n, r in results.items()), ""]
    head = ["| strategy | sustained Hz | dropped | p50 ms | p99 ms | core ms / p50 ratio | CPU ms/frame | answers |",
            "|---|---:|---:|---:|---:|---:|---:|---|"]
    for name, title in (("one_manager", "One manager (zero-copy)"),
                        ("cross_process", "Cloud crossing processes (CloudReplay standalone)")):
        r = results[name]
        lines += [f"## {title}", "", f"published {r['published']} frames at {fmt(r['published_rate_hz'])} Hz; "
                  f"dead processes: {r['dead'] or 'none'}", ""] + head + strategy_rows(r, core) + [""]
        lines += ["Process CPU per published frame: " + ", ".join(
            f"{n} {fmt(v)} ms ({100 * r['process_cpu_share'][n]:.0f} % of a core)"
            for n, v in r["process_cpu_ms_per_frame"].items()), ""]
        lines += ["| stage | answered | dropped | wait p50 | work p50 | latency p50 | p99 | CPU ms | steps p50 (ms) |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---|"] + stage_rows(r) + [""]
    lines += deployed_section(results, core, head)
    a, c, o = results["anchor_pcl_ros"], results["anchor_pcl_classes"], results["anchor_ours"]
    ece = a.get("stages", {}).get("/ece/output", {})
    cls = c.get("stages", {}).get("/pcl_reference", {})
    ours = o.get("stages", {}).get("/preprocess", {})

    def row(label, run, s):
        return (f"| {label} | {fmt(s.get('answered_rate_hz'))} | {s.get('dropped', '–')} of {run.get('settled')} | "
                f"{fmt(s.get('latency_ms_p50'))} | {fmt(s.get('latency_ms_p99'))} | "
                f"{fmt(run.get('process_cpu_ms_per_frame', {}).get('manager'))} | "
                + ", ".join(f"{k} {fmt(v)}" for k, v in s.get("steps_ms_p50", {}).items()) + " |")

    ratio = (cls.get("latency_ms_p50") or float("nan")) / (ours.get("latency_ms_p50") or float("nan"))
    chain_ratio = (ece.get("latency_ms_p50") or float("nan")) / (ours.get("latency_ms_p50") or float("nan"))
    lines += ["## Anchor: pcl_ros nodelet chain, the same PCL classes in one nodelet, our Preprocess", "",
              "pcl_ros (Debian's 1.7.5 nodelets): PassThrough z (NaN removal) → SACSegmentation plane 10 mm, "
              "200 iterations → ExtractIndices negative → VoxelGrid 5 mm → EuclideanClusterExtraction 20 mm, "
              "in one manager. `bag_perception/PclReference`: the same PCL classes and parameters in one nodelet "
              "(fromROSMsg as pcl_ros does). Ours: Preprocess with keep_nearest_fraction 1.0 (the same stages; "
              "it also removes what lies below the table). Debian ships pcl_ros' plugin descriptions but their "
              "library path (`lib/libpcl_ros_*`) does not resolve (`Could not find library corresponding to "
              "plugin pcl/VoxelGrid`); the bench gives that manager a catkin prefix linking those names to "
              "`/usr/lib/x86_64-linux-gnu/`.", "",
              "| chain | sustained Hz | dropped | p50 ms | p99 ms | manager CPU ms/frame | steps p50 (ms) |",
              "|---|---:|---:|---:|---:|---:|---|",
              row("pcl_ros nodelets (end: /ece/output)", a, ece),
              row("PCL classes in one nodelet", c, cls), row("ours (Preprocess, keep 1.0)", o, ours), "",
              f"p50 ratio pcl_ros chain / ours: **{fmt(chain_ratio, 2)}×**; PCL classes in one nodelet / ours: "
              f"**{fmt(ratio, 2)}×**. pcl_ros per tapped stage (output time − stamp):",
              "", "| tap | answered | p50 ms | p99 ms |", "|---|---:|---:|---:|"]
    lines += [f"| `{n}` | {s['answered']} | {fmt(s['latency_ms_p50'])} | {fmt(s['latency_ms_p99'])} |"
              for n, s in sorted(a.get("stages", {}).items())]
    conv = core.get("conversion", {})
    lines += ["", f"Core reference: `pipeline_bench --repeat {CORE_REPEAT}` on the same 8 frames, pinned to the manager's "
              "core, in this run (median over the frames of the per-frame medians, preprocessing + grasp): "
              + ", ".join(f"{k} {fmt(v)} ms" for k, v in core.items() if k not in ("conversion", "paced")), "",
              "## Message → core cloud (`conversion_bench`, one frame, median of 31, alternating, this run)", "",
              "| pcl::fromROSMsg (before) | toCloud (x/y/z from the buffer) | toCloud into a reused buffer "
              "(Preprocess) | 110×110 box window (yolo_box) |", "|---:|---:|---:|---:|",
              f"| {fmt(conv.get('fromROSMsg_ms'), 2)} ms | {fmt(conv.get('toCloud_ms'), 2)} ms | "
              f"{fmt(conv.get('toCloud_reused_buffer_ms'), 2)} ms | {fmt(conv.get('toCloudRegion_110x110_ms'), 3)} ms |",
              ""]
    lines += goal_lines(results, core, chain_ratio)
    (out_dir / "stream.md").write_text("\n".join(lines))
    (out_dir / "stream.json").write_text(json.dumps({"results": results, "core_ms": core}, indent=1))
    print("\n".join(lines))


def write_soak_report(report_dir, summary, rss, args):
    rss = [r for r in rss if "t" in r]
    # The end of the stream: the first sample that saw every frame published (later ones
    # are the idle processes after it).
    total = max((r["published"] for r in rss), default=0)
    end_at = next((i for i, r in enumerate(rss) if r["published"] >= total), len(rss) - 1)
    rss = rss[:end_at + 1]
    names = [k for k in rss[0] if k not in ("t", "published")] if rss else []
    lines = ["# Soak (`make soak`)", "",
             f"{summary['published']} frames published at {args.rate:.0f} Hz ({args.frames} requested) by "
             "CloudReplay into one manager with Preprocess (keep 0.25, keep 1.0 as an extra output), every Grasp strategy and the "
             "StreamTracer; the detector as its own process. RSS sampled every second.", "", machine_note(), "",
             "| process | RSS at 60 s (MB) | RSS at the last frame (MB) | growth (MB) | max (MB) | RSS of the last 60 s: min – max |",
             "|---|---:|---:|---:|---:|---|"]
    growth = {}
    for n in names:
        series = [(r["t"], r[n]) for r in rss if n in r]
        at60 = next((v for t, v in series if t >= 60.0), series[0][1])
        end = series[-1][1]
        growth[n] = end - at60
        tail = [v for t, v in series if t >= series[-1][0] - 60]
        lines.append(f"| {n} | {at60:.1f} | {end:.1f} | {end - at60:+.1f} | {max(v for _, v in series):.1f} | "
                     f"{min(tail):.1f} – {max(tail):.1f} |")
    lines += ["", f"Goal: growth < 5 MB per process: **{'met' if all(g < 5 for g in growth.values()) else 'NOT met'}**.",
              "", "| strategy | answered (pose or named error) | poses | named errors | dropped |",
              "|---|---:|---:|---|---:|"]
    for label, node, _, _ in STRATEGIES:
        s = summary["stages"].get(f"/{node}", {"answered": 0, "outputs": 0, "errors": {}, "dropped": summary["settled"]})
        errs = ", ".join(f"{k} {v}" for k, v in s["errors"].items()) or "–"
        lines.append(f"| {label} | {s['answered']} of {summary['settled']} | {s['outputs']} | {errs} | {s['dropped']} |")
    lines += ["", "Dropped = published but never reached the strategy: the subscriber queue (1, as for a camera) "
              "held a newer frame when the nodelet was free again, or (yolo_box) the detector had no box for it.", ""]
    report_dir.mkdir(parents=True, exist_ok=True)
    (report_dir / "soak.md").write_text("\n".join(lines))
    (report_dir / "soak.json").write_text(json.dumps({"summary": summary, "rss_mb": rss}, indent=1))
    print("\n".join(lines))
