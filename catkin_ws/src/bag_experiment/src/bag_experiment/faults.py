"""Fault runs without rospy: which session node is killed before which trial, which
nodes each method needs, what a trial's failure is called when one of them was down,
the row accounting and the report. The ROS part is `fault_driver.py`."""
import csv
import json
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path

from .causes import (BACKEND_ERROR, DETECTOR_DOWN, NO_GRASP, ORACLE_DOWN, ORACLE_TIMEOUT, ORACLE_UNKNOWN,
                     PERCEPTION_DOWN, PICK_CALL_FAILED)
from .report import FIELDS, write_trials
from .session import STRATEGY_NODES, preprocess_node

# Session entries (session.py names) a fault run kills, and the cause a trial gets when
# it failed while that node was down.
FAULT_CAUSES = {"perception_manager": PERCEPTION_DOWN, "detector": DETECTOR_DOWN, "oracle": ORACLE_DOWN}
FAULT_NODES = tuple(FAULT_CAUSES)
FAULT_FIELDS = FIELDS + ["t_start_s", "t_end_s", "dead_nodes"]
# Raw causes a dead node can explain: no pose in time, the oracle never learned the
# scene, the controller could not reach the oracle (or got no answer within its
# deadline), the pick call itself failed.
ORACLE_CAUSES = {ORACLE_UNKNOWN, BACKEND_ERROR, ORACLE_TIMEOUT, PICK_CALL_FAILED}
EXPLAINABLE = {NO_GRASP} | ORACLE_CAUSES


@dataclass(frozen=True)
class Fault:
    node: str        # session entry, one of FAULT_NODES
    trial: int       # grid index of the trial it is killed in
    delay_s: float   # after the moment `when`
    down_s: float    # dead this long before the session restarts it
    when: str = "start"  # "start": of the trial; "pick": of the trial's second pick (the controller mid-run)

    def as_dict(self):
        return asdict(self)


def fault_schedule(n_trials, nodes=FAULT_NODES, down_s=15.0, delays=None):
    """One fault per node, spread evenly over the grid (never the first or last trial, so
    each fault has healthy trials before and after it). delays: s after the trial's start."""
    if n_trials < 2 * len(nodes) + 1:
        raise ValueError(f"a fault run of {len(nodes)} faults needs >= {2 * len(nodes) + 1} trials, got {n_trials}")
    unknown = [n for n in nodes if n not in FAULT_CAUSES]
    if unknown:
        raise ValueError(f"cannot inject a fault into {unknown}; known: {list(FAULT_CAUSES)}")
    delays = delays or [0.0] * len(nodes)
    step = n_trials / (len(nodes) + 1)
    return [Fault(node, int(round(step * (i + 1))), float(delays[i]), float(down_s)) for i, node in enumerate(nodes)]


def required_nodes(strategy):
    """Session entries a strategy's pose depends on."""
    need = {"perception_manager", preprocess_node(strategy), STRATEGY_NODES.get(strategy, f"grasp_{strategy}")}
    if strategy == "yolo_box":
        need.add("detector")
    return need


def method_needs(strategy, node):
    """Whether a method perceiving with `strategy` needs session entry `node` (every pick needs the oracle)."""
    return node == "oracle" or node in required_nodes(strategy)


def name_cause(cause, detail, strategy, dead):
    """(cause, detail) of a failed trial, naming a dead node that explains it. dead: session
    entries seen down during the trial (a nodelet counts as down while it is not loaded)."""
    if cause not in EXPLAINABLE or not dead:
        return cause, detail
    if cause in ORACLE_CAUSES and "oracle" in dead:
        return ORACLE_DOWN, f"{detail}; dead: oracle"
    if cause == NO_GRASP:
        down = sorted(required_nodes(strategy) & set(dead))
        perception = [n for n in down if n != "detector"]
        if perception:
            return PERCEPTION_DOWN, f"{detail}; dead: {', '.join(down)}"
        if down:
            return DETECTOR_DOWN, f"{detail}; dead: detector"
    return cause, detail


def account(trials, methods, rows):
    """Row accounting: every (scene, method) exactly once. Returns dict of expected,
    rows, missing, duplicate, unexpected (lists of (scene_id, method))."""
    expected = {(t.scene_id, m) for t in trials for m in methods}
    got = Counter((r["scene_id"], r["strategy"]) for r in rows)
    return dict(expected=len(expected), rows=len(rows), missing=sorted(expected - set(got)),
                duplicate=sorted(k for k, c in got.items() if c > 1), unexpected=sorted(set(got) - expected))


def fault_windows(events, rows, methods):
    """Per injected fault (an event: the Fault's fields plus t_kill, t_restart, t_ready in s
    since the run's start, None where it did not happen): the rows it touched and recovery.
    affected: rows whose cause is the fault's cause and that ran while it was down;
    recovery_s: from the kill to the end of the first row of a method needing the node that
    ended after the last affected row with no fault cause."""
    out = []
    for ev in events:
        cause = FAULT_CAUSES[ev["node"]]
        back = ev.get("t_ready") if ev.get("t_ready") is not None else float("inf")
        affected = [r for r in rows if r["cause"] == cause and r["t_end_s"] >= ev["t_kill"] and r["t_start_s"] <= back]
        after = max([r["t_end_s"] for r in affected], default=ev["t_kill"])
        needs = [r for r in rows if method_needs(methods[r["strategy"]][0], ev["node"])
                 and r["t_end_s"] > after and r["cause"] not in FAULT_CAUSES.values()]
        first = min(needs, key=lambda r: r["t_end_s"], default=None)
        out.append(dict(ev, cause=cause, affected=affected,
                        recovery_s=None if first is None else round(first["t_end_s"] - ev["t_kill"], 1)))
    return out


def unexplained(windows, rows):
    """Rows with a fault cause that no injected fault explains (should be none)."""
    explained = {id(r) for w in windows for r in w["affected"]}
    return [r for r in rows if r["cause"] in FAULT_CAUSES.values() and id(r) not in explained]


def write_rows(path, rows):
    write_trials(path, rows, FAULT_FIELDS)


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["success"] = r["success"] in ("True", "true", "1")
        r["t_start_s"], r["t_end_s"] = float(r["t_start_s"]), float(r["t_end_s"])
    return rows


def _fmt(t):
    return "-" if t is None else f"{t:.1f}"


def fault_report(trials, methods, rows, events, unexpected_deaths=(), title="Fault run"):
    """Markdown: per fault when, which node, the trials it touched with their causes and the
    time to recovery; then the row accounting and the checks. Returns (text, ok)."""
    acc = account(trials, methods, rows)
    windows = fault_windows(events, rows, methods)
    stray = unexplained(windows, rows)
    lines = [f"# {title}", "",
             f"{len(trials)} scenes x {len(methods)} methods; {len(events)} nodes killed with SIGKILL and restarted "
             "by the session with the same rosrun line (nodelets re-loaded into a restarted manager).", "",
             "| node | killed in trial | kill (s) | restarted (s) | back (s) | rows affected (trials) | causes | "
             "recovery (s) |",
             "|---|---|---:|---:|---:|---:|---|---:|"]
    for w in windows:
        causes = Counter(r["cause"] for r in w["affected"])
        lines.append(f"| {w['node']} | {w['trial']} ({w.get('scene_id', '')}) | {_fmt(w['t_kill'])} | "
                     f"{_fmt(w.get('t_restart'))} | {_fmt(w.get('t_ready'))} | {len(w['affected'])} "
                     f"({len({r['scene_id'] for r in w['affected']})}) | "
                     f"{', '.join(f'{c} {n}' for c, n in causes.items()) or '-'} | {_fmt(w['recovery_s'])} |")
    lines += [f"- {w['node']}: restart failed: {w['error']}" for w in windows if w.get("error")]
    lines += ["", "Trials affected (scene, method, cause, detail):", ""]
    for w in windows:
        for r in w["affected"]:
            lines.append(f"- {w['node']}: {r['scene_id']} {r['strategy']} `{r['cause']}` {r.get('detail', '')}")
    checks = {
        f"rows = scenes x methods ({acc['rows']} of {acc['expected']})": acc["rows"] == acc["expected"],
        f"no trial row lost ({len(acc['missing'])} missing, {len(acc['duplicate'])} duplicate)":
            not acc["missing"] and not acc["duplicate"] and not acc["unexpected"],
        "every killed node's trials carry its cause": all(w["affected"] for w in windows),
        "every fault recovered (the node back, a later trial needing it ran normally)":
            all(w["recovery_s"] is not None and w.get("t_ready") is not None for w in windows),
        f"no fault cause outside a fault ({len(stray)})": not stray,
        f"no other node died ({', '.join(unexpected_deaths) or 'none'})": not unexpected_deaths,
    }
    lines += ["", "Checks:", ""] + [f"- [{'x' if ok else ' '}] {text}" for text, ok in checks.items()]
    other = Counter(r["cause"] or "success" for r in rows if r["cause"] not in FAULT_CAUSES.values())
    lines += ["", "Outcomes of the other rows: " + ", ".join(f"{c} {n}" for c, n in other.most_common())]
    return "\n".join(lines) + "\n", all(checks.values())


def write_fault_report(out, trials, methods, rows, events, unexpected_deaths=(), title="Fault run"):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    text, ok = fault_report(trials, methods, rows, events, unexpected_deaths, title)
    (out / "faults.md").write_text(text)
    (out / "faults.json").write_text(json.dumps(dict(ok=ok, events=events, unexpected_deaths=list(unexpected_deaths)),
                                                indent=2))
    return text, ok
