"""The offline sweeps' engine: work units run as Dask distributed tasks, results stored per
chunk so that an interrupted sweep resumes where it stopped.

A sweep is a list of work units (plain, picklable dicts) and one pure function of a unit
(`offline.run_unit`). The engine runs the function on every unit whose chunk file is not yet
in the sweep's folder, writes each result there as it arrives (only this client writes:
workers never touch the result files), and returns every unit's result in unit order, each
read back from its JSON file, so a resumed, a distributed and a serial sweep return the same
values. Engines:

- `SerialEngine`: in this process, one unit after another (the reference).
- `DaskEngine`: a `distributed.Client` on a `LocalCluster` (nanny worker processes, one thread
  each: the units are CPU-bound numpy rendering and grasp_cli subprocesses), or on an existing
  scheduler (`--scheduler ADDRESS` or `$BAGPICK_DASK_SCHEDULER`). Its workers must run with the
  ROS environment (scripts/ros_env.sh) and the venv's python, as a LocalCluster's inherit them.

Units run longest first (run_sweep's `cost`), so the sweep does not end on a long unit with the
other workers idle. Every unit's run is recorded (`engine.timeline`: worker process, start, stop,
CPU of the task's thread and of the subprocesses it waited for), which is how a sweep's lost time
is measured (`timeline_summary`).

Progress: a tqdm bar on a terminal, one line per finished chunk otherwise.
"""
import atexit
import hashlib
import importlib
import json
import logging
import os
import resource
import sys
import time
from pathlib import Path

from bag_sim.progress import is_terminal, progress

SCHEDULER_ENV = "BAGPICK_DASK_SCHEDULER"
# Bound of each local worker's memory (a unit peaks under 1 GiB: torch's detector, one scene's
# meshes and frames); the nanny restarts a worker that passes it.
WORKER_MEMORY_LIMIT = "4GiB"
CHUNKS_PER_SWEEP, MAX_CHUNK = 64, 8
# A LocalCluster's periodic work, slowed: the event loops' 20 ms tick, the workers' 10 ms stack
# sampling (the dashboard's profile page) and the nannies' 100 ms memory polls took ~3 % of a
# core in the client and ~2 % in each worker (measured on an idle 2-worker cluster; ~1 % and
# ~0.4 % with these), CPU that two workers on two cores take from their tasks.
LOCAL_CLUSTER_CONFIG = {"distributed.admin.tick.interval": "1s", "distributed.worker.profile.enabled": False,
                        "distributed.worker.memory.monitor-interval": "1s"}


def log_line(text):
    """A log line written at once (stdout to a file is block-buffered: a line per finished chunk
    must reach the log while the sweep runs)."""
    print(text, flush=True)


def peak_rss_mib():
    """Peak resident memory of the calling process (Linux ru_maxrss is in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def chunk_size(n_items):
    """Items per unit for a sweep of n_items: about CHUNKS_PER_SWEEP units, at most MAX_CHUNK
    items each. A function of n_items only, so a rerun cuts the same chunks (and resumes)."""
    return max(1, min(MAX_CHUNK, -(-n_items // CHUNKS_PER_SWEEP)))


def task_clock():
    """(wall, CPU of the calling thread, CPU of the finished subprocesses of this process) in s."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.time(), time.thread_time(), children.ru_utime + children.ru_stime


class Timed:
    """`fn` whose call returns (result, record of the call: process id, start and stop (epoch s),
    CPU s of the calling thread and of the subprocesses it waited for). A worker runs one task at
    a time (one thread), so the subprocesses' CPU is the task's own."""

    def __init__(self, fn):
        self.fn, self.__name__ = fn, getattr(fn, "__name__", "task")

    def __call__(self, item):
        w0, t0, c0 = task_clock()
        result = self.fn(item)
        w1, t1, c1 = task_clock()
        return result, dict(pid=os.getpid(), start=w0, stop=w1, cpu=t1 - t0, cpu_children=c1 - c0)


def chunks(items, size):
    return [items[i:i + size] for i in range(0, len(items), size)]


def digest(obj):
    """Stable short hash of a JSON-able object (a sweep's or a unit's definition)."""
    return hashlib.sha1(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()[:16]


class SerialEngine:
    name = "serial"
    workers = 1

    def __init__(self):
        self.timeline, self.sweeps = [], []

    def map_unordered(self, fn, items):
        for i, item in enumerate(items):
            yield i, fn(item)

    def peak_rss_mib(self):
        return {"this process": peak_rss_mib()}

    def worker_threads(self):
        return {"this process": thread_limits()}

    def close(self):
        pass


class DaskEngine:
    """A distributed client on a new LocalCluster of `workers` processes, or on `scheduler`."""

    def __init__(self, scheduler=None, workers=None, preload=(), log=log_line):
        import dask
        from dask.distributed import Client, LocalCluster
        self.cluster, self.timeline, self.sweeps = None, [], []
        if scheduler:
            self.client = Client(scheduler, timeout=30)
            self.client.wait_for_workers(1, timeout=60)
        else:
            dask.config.set(LOCAL_CLUSTER_CONFIG)  # (the nannies pass this process's config to their workers)
            self.cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True,
                                        host="127.0.0.1", memory_limit=WORKER_MEMORY_LIMIT,
                                        dashboard_address="127.0.0.1:0")
            self.client = Client(self.cluster)
            self.client.run(atexit.register, exit_without_teardown)
        for entry in preload:  # every worker, in parallel, now rather than inside its first task
            try:
                self.client.run(warm_up, entry)
            except ImportError as e:
                raise RuntimeError("a dask worker cannot import %s (%s): start workers with the ROS environment "
                                   "and the venv, scripts/ros_env.sh catkin_ws/devel .venv/bin/dask worker ..."
                                   % (entry, e)) from e
        info = self.client.scheduler_info()
        self.workers = len(info.get("workers", {}))
        self.name = "dask %s (%d workers)" % (info.get("address", scheduler), self.workers)
        log("sweep engine: " + self.name)
        log("dask dashboard: " + self.dashboard())
        self.threads = self.client.run(thread_limits)
        log("worker threads: " + "; ".join(sorted({_threads_line(t) for t in self.threads.values()})))

    def dashboard(self):
        """The dashboard's address, or why there is none (it needs bokeh)."""
        if "dashboard" not in self.client.scheduler_info().get("services", {}):
            return "none served (%s)" % ("the scheduler runs none" if _has_dashboard() else "bokeh is not installed")
        return self.client.dashboard_link

    def map_unordered(self, fn, items):
        """(index, result) as tasks finish, run in the items' order (the first submitted has the
        highest priority); each future is released once its result is read, so the client holds
        only the unfinished ones."""
        from dask.distributed import as_completed
        pending = {self.client.submit(fn, item, key="%s-%d-%s" % (fn.__name__, i, digest(item)), pure=False,
                                      priority=len(items) - i): i
                   for i, item in enumerate(items)}
        for future in as_completed(list(pending)):
            i, result = pending.pop(future), future.result()
            future.release()
            del future
            yield i, result

    def scheduler_tasks(self):
        """How many tasks the scheduler holds (finished ones are forgotten once released)."""
        return self.client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))

    def peak_rss_mib(self):
        return self.client.run(peak_rss_mib)

    def worker_threads(self):
        """thread_limits() of every worker (torch's appears once a unit has loaded it)."""
        return self.client.run(thread_limits)

    def close(self):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def exit_without_teardown():
    """A LocalCluster worker's last exit step, once Dask has closed it: its logs flushed, the
    process ends without the interpreter's teardown. With torch and open3d loaded that teardown
    takes 2-4 s (measured: ~2 s torch, ~1.5 s open3d, ~4.4 s both), longer than the nanny waits
    (4 s) before it kills the process anyway, so every sweep ended 4 s later than its work."""
    logging.shutdown()
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    os._exit(0)


def warm_up(entry):
    """Import `entry` ("module" or "module:function", the function then called with no
    arguments): a worker's one-time set-up (imports, a model loaded), before its first task."""
    module, _, function = entry.partition(":")
    mod = importlib.import_module(module)
    if function:
        getattr(mod, function)()


def thread_limits():
    """The thread counts a worker's libraries will use: each must be 1 where workers share the
    cores one each (a LocalCluster's nannies set OMP/MKL/OpenBLAS to 1; torch follows OMP)."""
    out = {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
    if "torch" in sys.modules:
        out["torch"] = sys.modules["torch"].get_num_threads()
    return out


def _threads_line(limits):
    return ", ".join("%s=%s" % kv for kv in sorted(limits.items()))


def _has_dashboard():
    try:
        import bokeh  # noqa: F401  (the dashboard needs it; the engine does not)
        return True
    except ImportError:
        return False


def add_engine_arguments(ap):
    ap.add_argument("--scheduler", default=os.environ.get(SCHEDULER_ENV) or None,
                    help="address of a running dask scheduler (default $%s; none: a LocalCluster)" % SCHEDULER_ENV)
    ap.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes (default: one per core)")
    ap.add_argument("--serial", action="store_true", help="no Dask: every unit in this process, in order")


def engine_from_args(a, preload=(), log=log_line):
    if a.serial:
        return SerialEngine()
    return DaskEngine(scheduler=a.scheduler, workers=a.workers, preload=preload, log=log)


class ChunkStore:
    """One JSON file per finished unit in `folder`, named by the unit's position and the hash of
    its identity (the unit itself, or what defines its result where the unit carries more)."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def path(self, i, identity):
        return self.folder / ("chunk_%05d_%s.json" % (i, digest(identity)))

    def load(self, i, identity):
        p = self.path(i, identity)
        return json.loads(p.read_text()) if p.exists() else None

    def save(self, i, identity, result):
        """Written whole or not at all (a kill mid-write leaves no partial chunk)."""
        p = self.path(i, identity)
        tmp = p.with_suffix(".tmp")
        tmp.write_text(json.dumps(result))
        os.replace(tmp, p)
        return json.loads(p.read_text())


def run_sweep(engine, fn, units, folder, label, on_result=None, ids=None, log=log_line, cost=None):
    """Results of fn on every unit, in unit order. Units with a chunk file in `folder` are not
    run again (ids[i], default the unit, names unit i's file); the others run in decreasing
    `cost(unit)` (a sortable estimate of its run time; default: in order). `on_result(result)`
    sees each newly computed result before its chunk file is written (a kill between the two
    only repeats that unit). Each run's record goes to engine.timeline."""
    store = ChunkStore(folder)
    ids = units if ids is None else ids
    results = [store.load(i, ids[i]) for i in range(len(units))]
    todo = [i for i, r in enumerate(results) if r is None]
    if cost is not None:
        todo.sort(key=lambda i: cost(units[i]), reverse=True)  # stable: equal costs stay in order
    if len(todo) < len(units):
        log("%s: %d of %d chunks already in %s" % (label, len(units) - len(todo), len(units), folder))
    bar = progress(total=len(units), initial=len(units) - len(todo), desc=label, unit="chunk") \
        if is_terminal(sys.stderr) else None
    timeline, sweeps = getattr(engine, "timeline", []), getattr(engine, "sweeps", [])
    t0, cpu0 = time.time(), time.process_time()
    for k, (j, (result, record)) in enumerate(engine.map_unordered(Timed(fn), [units[i] for i in todo])):
        i = todo[j]
        timeline.append(dict(record, label=label, chunk=i, received=time.time()))
        if on_result:
            on_result(result)
        results[i] = store.save(i, ids[i], result)
        if bar:
            bar.update(1)
        else:
            log("%s: chunk %d done (%d/%d of this run, %.1f s)" % (label, i, k + 1, len(todo), time.time() - t0))
    if bar:
        bar.close()
    sweeps.append(dict(label=label, start=t0, stop=time.time(), client_cpu=time.process_time() - cpu0, units=len(todo)))
    return results


def timeline_summary(timeline, sweep):
    """Where a sweep's wall time went, from its units' records (engine.timeline) and the
    sweep's own (engine.sweeps): seconds, and each worker's share of the sweep's wall time."""
    t0, t1 = sweep["start"], sweep["stop"]
    by_worker = {}
    for r in sorted(timeline, key=lambda r: r["start"]):
        by_worker.setdefault(r["pid"], []).append(r)
    wall, n = t1 - t0, max(1, len(by_worker))
    busy = sum(r["stop"] - r["start"] for r in timeline)
    cpu = sum(r["cpu"] + r["cpu_children"] for r in timeline)
    gaps = sum(b["start"] - a["stop"] for rs in by_worker.values() for a, b in zip(rs, rs[1:]))
    first = sum(rs[0]["start"] - t0 for rs in by_worker.values())
    tail = sum(t1 - rs[-1]["stop"] for rs in by_worker.values())
    return dict(wall=wall, workers=len(by_worker), units=len(timeline), busy=busy, task_cpu=cpu,
                cpu_per_task_wall=cpu / busy if busy else 0.0, worker_busy_share=busy / (n * wall) if wall else 0.0,
                idle_before_first=first / n, idle_between=gaps / n, idle_after_last=tail / n,
                result_wait=sum(r["received"] - r["stop"] for r in timeline) / max(1, len(timeline)),
                client_cpu=sweep["client_cpu"], longest_unit=max((r["stop"] - r["start"] for r in timeline), default=0.0))
