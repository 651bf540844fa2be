"""Reports of an experiment from its trials.csv: Table 2 layout with Wilson intervals,
the paper's table beside it, Fig. 11 (success by strategy and bag size), failure causes."""
import csv
from collections import Counter, defaultdict
from pathlib import Path

from .grid import SHORT, SIZES, TILTS_DEG
from .paper import COLUMNS, TABLE2, paper_rate_by_size
from .stats import rate_text, wilson_interval

FIELDS = ["strategy", "size", "orientation_deg", "tilt_deg", "random", "seed", "repeat", "scene_id",
          "success", "cause", "oracle_cause", "detail", "x", "y", "z", "qx", "qy", "qz", "qw",
          "perception_latency_ms", "cycle_time_s", "attempts", "lip_success", "lip_cause"]


def oracle_cause(result):
    """The simulator's physical cause behind a controller failure (the controller itself
    only sees e.g. no_seal or seal_lost), from the PickResult's typed field; the
    controller's cause when the oracle was not asked or named none."""
    if result.success:
        return ""
    return result.oracle_cause or result.cause


def write_trials(path, rows, fields=FIELDS):
    """One CSV row per trial with the given columns (missing values empty)."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k, "") for k in fields})


def read_trials(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["success"] = r["success"] in ("True", "true", "1")
        r["random"] = r["random"] in ("True", "true", "1")
        if "lip_success" in r:
            r["lip_success"] = r["lip_success"] in ("True", "true", "1")
    return rows


def as_model(rows, model):
    """The rows with `success` (and the physical cause) of the given seal model."""
    if model == "ring":
        return rows
    return [dict(r, success=r["lip_success"], oracle_cause=r.get("lip_cause", "")) for r in rows]


def agreement_markdown(rows):
    """How often the two seal models agree, per method, and the disagreements by cause."""
    lines = ["| method | trials | agree (%) | ring only succeeds | lip only succeeds |", "|---|---:|---:|---:|---:|"]
    for s in strategies_in(rows):
        sub = [r for r in rows if r["strategy"] == s and "lip_success" in r]
        if not sub:
            continue
        agree = sum(r["success"] == r["lip_success"] for r in sub)
        ring_only = Counter(r["lip_cause"] or "?" for r in sub if r["success"] and not r["lip_success"])
        lip_only = Counter(r.get("oracle_cause") or r["cause"] for r in sub if r["lip_success"] and not r["success"])
        fmt = lambda c: ", ".join(f"{k} {v}" for k, v in c.most_common()) or "–"
        lines.append(f"| {SHORT.get(s, s)} | {len(sub)} | {100.0 * agree / len(sub):.1f} | {sum(ring_only.values())}"
                     f" ({fmt(ring_only)}) | {sum(lip_only.values())} ({fmt(lip_only)}) |")
    total = [r for r in rows if "lip_success" in r]
    if total:
        lines.append(f"| all | {len(total)} | {100.0 * sum(r['success'] == r['lip_success'] for r in total) / len(total):.1f}"
                     " | | |")
    return "\n".join(lines)


def column_of(row):
    return ("random" if row["random"] else str(int(float(row["tilt_deg"]))), row["size"])


def tally(rows):
    """{strategy: {column: (successes, n)}} plus per-strategy totals and per-size totals."""
    cells = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for r in rows:
        for key in (column_of(r), ("all", r["size"]), ("all", "all")):
            c = cells[r["strategy"]][key]
            c[0] += int(r["success"])
            c[1] += 1
    return cells


def strategies_in(rows):
    order = list(SHORT) + sorted({r["strategy"] for r in rows} - set(SHORT))
    present = {r["strategy"] for r in rows}
    return [s for s in order if s in present]


def table2_markdown(rows):
    cells = tally(rows)
    head = [f"{t}° {s[0].upper()}" for t, s in COLUMNS[:8]] + ["random S", "random B", "average"]
    lines = ["| method | " + " | ".join(head) + " |", "|---|" + "---:|" * len(head)]
    for s in strategies_in(rows):
        vals = [rate_text(*cells[s][c]) for c in COLUMNS] + [rate_text(*cells[s][("all", "all")])]
        lines.append(f"| {SHORT.get(s, s)} (ours) | " + " | ".join(vals) + " |")
        if s in TABLE2:
            lines.append(f"| {SHORT[s]} (paper) | " + " | ".join(f"{v:.1f}" for v in TABLE2[s]) + " |")
    return "\n".join(lines)


def causes_markdown(rows):
    by_strategy = defaultdict(Counter)
    for r in rows:
        if not r["success"]:
            by_strategy[r["strategy"]][r.get("oracle_cause") or r["cause"] or "unknown"] += 1
    causes = sorted({c for counter in by_strategy.values() for c in counter})
    lines = ["| method | trials | failures | " + " | ".join(causes) + " |",
             "|---|---:|---:|" + "---:|" * len(causes)]
    totals = Counter(r["strategy"] for r in rows)
    for s in strategies_in(rows):
        counter = by_strategy[s]
        lines.append(f"| {SHORT.get(s, s)} | {totals[s]} | {sum(counter.values())} | " +
                     " | ".join(str(counter.get(c, 0)) for c in causes) + " |")
    return "\n".join(lines)


def timing_markdown(rows):
    import numpy as np
    lines = ["| method | perception latency median (ms) | p90 (ms) | pick cycle median (sim s) |",
             "|---|---:|---:|---:|"]
    for s in strategies_in(rows):
        lat = [float(r["perception_latency_ms"]) for r in rows if r["strategy"] == s and r["perception_latency_ms"] not in ("", None)]
        cyc = [float(r["cycle_time_s"]) for r in rows if r["strategy"] == s and r["success"] and r["cycle_time_s"] not in ("", None)]
        lines.append(f"| {SHORT.get(s, s)} | {np.median(lat) if lat else float('nan'):.0f} | "
                     f"{np.percentile(lat, 90) if lat else float('nan'):.0f} | {np.median(cyc) if cyc else float('nan'):.1f} |")
    return "\n".join(lines)


def fig11(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    cells = tally(rows)
    strategies = strategies_in(rows)
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.38
    for i, size in enumerate(SIZES):
        rates, err_lo, err_hi = [], [], []
        for s in strategies:
            k, n = cells[s][("all", size)]
            lo, hi = wilson_interval(k, n)
            p = k / n if n else 0.0
            rates.append(100 * p)
            err_lo.append(max(0.0, 100 * (p - lo)))  # rounding can put lo a hair above p = 0
            err_hi.append(max(0.0, 100 * (hi - p)))
        x = np.arange(len(strategies)) + (i - 0.5) * width
        ax.bar(x, rates, width, yerr=[err_lo, err_hi], capsize=3, label=f"{size} bag")
        paper = [(xi, paper_rate_by_size(s, size)) for xi, s in zip(x, strategies) if s in TABLE2]
        if paper:
            ax.scatter(*zip(*paper), marker="D", color="black", zorder=3, s=18,
                       label="the paper (real robot)" if i == 0 else None)
    ax.set_xticks(np.arange(len(strategies)))
    ax.set_xticklabels([SHORT.get(s, s) for s in strategies])
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 105)
    ax.set_title("Success by strategy and bag size (95 % Wilson intervals)")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_reports(trials_csv, out_dir, title="Experiment"):
    rows = read_trials(trials_csv)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = table2_markdown(rows)
    text = (f"# {title}: success rates (%) [95 % Wilson interval]\n\n{len(rows)} trials. Primary (ring) "
            f"seal model; the independent continuous-lip model on the same executed poses below.\n\n{table}\n")
    if rows and "lip_success" in rows[0]:
        text += (f"\n## Independent seal model (continuous lip)\n\n{table2_markdown(as_model(rows, 'lip'))}\n"
                 f"\n## Agreement of the two models\n\n{agreement_markdown(rows)}\n")
        table += "\n\nlip model:\n" + table2_markdown(as_model(rows, "lip"))
    (out / "table2.md").write_text(text)
    (out / "causes.md").write_text(
        f"# {title}: failure causes per strategy\n\nPhysical cause from bag_sim's oracle (the controller "
        f"itself reports no_seal / seal_lost); planning failures as the controller names them.\n\n"
        f"{causes_markdown(rows)}\n")
    (out / "timing.md").write_text(f"# {title}: latency and cycle time\n\n{timing_markdown(rows)}\n")
    fig11(rows, out / "fig11.png")
    return table
