"""The multi-bag run's files and its parallel plan (no ROS here). Each method clears the same
tables in a session of its own (its own master on its own port, only its own perception
nodes); the parts are joined in method order, so the joined files are those of one session
that ran the methods one after another."""
import csv
import signal
import subprocess
import time
from pathlib import Path

SCENES_CSV, PICKS_CSV, REPORT_MD = "multibag_scenes.csv", "multibag_picks.csv", "multibag.md"
# One row per table and method: the column and its type (read back from a part's CSV).
SCENE_COLUMNS = {"method": str, "scene_id": str, "n_bags": int, "cleared": int, "picks": int,
                 "contacts": int, "passed_over": int, "sim_time_s": float}
PART_TIMEOUT = 3600.0  # s for one method's part (50 tables take minutes)
STOP_TIMEOUT = 30.0  # s for a part asked to stop (SIGINT) to stop its session and exit
POLL_PERIOD = 0.5  # s between looks at the running parts


def scene_row(method, trial, picks, left):
    """The table's row: bags, bags cleared, picks, seal contacts, bags passed over, simulated time."""
    return dict(method=method, scene_id=trial.scene_id, n_bags=trial.n_bags, cleared=trial.n_bags - left,
                picks=len(picks), contacts=sum(int(p.get("attempts") or 0) for p in picks),
                passed_over=sum(bool(p.get("passed_over")) for p in picks),
                sim_time_s=round(sum(float(p.get("cycle_time_s") or 0) for p in picks), 2))


def write_scenes(path, scenes):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(SCENE_COLUMNS))
        writer.writeheader()
        writer.writerows(scenes)


def read_scenes(path):
    with open(path, newline="") as f:
        return [{k: SCENE_COLUMNS[k](v) for k, v in row.items()} for row in csv.DictReader(f)]


def part_dirs(out, methods):
    """Each method's part folder under OUT/methods, numbered in method order."""
    return [Path(out) / "methods" / f"{i}_{method}" for i, method in enumerate(methods)]


def _body(path, header):
    """The rows of a part's CSV as written (bytes kept), after checking its header."""
    with open(path, newline="") as f:
        text = f.read()
    first, _, rest = text.partition("\r\n")
    if header is not None and first != header:
        raise ValueError(f"{path}: columns {first!r} differ from the first part's {header!r}")
    return first, rest


def join_csv(out_path, part_paths):
    """One CSV of the parts' rows in the order given (the header once, each row as written)."""
    header, bodies = None, []
    for path in part_paths:
        header, body = _body(path, header)
        bodies.append(body)
    with open(out_path, "w", newline="") as f:
        f.write(header + "\r\n" + "".join(bodies))


def join_parts(out, dirs):
    """OUT's scenes and picks CSVs from the parts' (in the order of `dirs`); returns the scene rows."""
    for name in (SCENES_CSV, PICKS_CSV):
        join_csv(Path(out) / name, [Path(d) / name for d in dirs])
    return read_scenes(Path(out) / SCENES_CSV)


def _default_sigint():
    # A command started in the background by a shell (`make experiment &`) inherits SIGINT
    # ignored; the part must still hear stop_parts' SIGINT and stop its session.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def start_part(argv, log_path):
    """Starts one part (its output to `log_path`); not a wait."""
    Path(log_path).parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "w") as log:
        return subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, preexec_fn=_default_sigint)


def stop_parts(procs):
    """Asks each running part to stop (SIGINT: it stops its session), then kills the late."""
    for proc in procs:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
    for proc in procs:
        try:
            proc.wait(timeout=STOP_TIMEOUT)
        except subprocess.TimeoutExpired:
            proc.kill()


def _failed(what, log_path, why):
    return RuntimeError(f"{what} {why}; see {log_path}")


def run_parts(commands, jobs, timeout=PART_TIMEOUT, on_done=None):
    """Runs each (argv, log path) as a subprocess, at most `jobs` at once, started in order. A
    part that exits non-zero or runs past `timeout` s (or an interrupt) stops the others:
    RuntimeError naming the part and its log. on_done(index) is called as each part ends well."""
    waiting, running = list(enumerate(commands)), {}
    try:
        while waiting or running:
            while waiting and len(running) < jobs:
                index, (argv, log_path) = waiting.pop(0)
                running[index] = (start_part(argv, log_path), time.monotonic())
            time.sleep(POLL_PERIOD)
            for index, (proc, started) in list(running.items()):
                code = proc.poll()
                what, log_path = f"multibag part {index} ({' '.join(commands[index][0])})", commands[index][1]
                if code is None and time.monotonic() - started > timeout:
                    raise _failed(what, log_path, f"ran past {timeout:g} s")
                if code not in (None, 0):
                    raise _failed(what, log_path, f"exited {code}")
                if code == 0:
                    del running[index]
                    if on_done:
                        on_done(index)
    finally:
        stop_parts([proc for proc, _ in running.values()])
