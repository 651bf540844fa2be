"""System identification of bag_sim's free physics parameters against the paper's Table 2.

Only parameters that physics.yaml marks `free` move, only inside their declared ranges,
only on dev (calibration) seeds. The objective is the binomial log-likelihood of the
paper's counts (12 trials per tilt cell, 10 per random cell) under our per-cell success
rates. Part of the table is held out of the fit and reported as validation: the NE row and
the random-tilt columns. The search is coordinate-wise over a grid inside each range,
with common random numbers (every evaluation judges the same cached grasps with the same
draws), so differences between evaluations come from the parameters alone.

The search is an ask/tell optimizer (`CoordinateSearch`): each `ask` is a batch of candidate
parameter sets that `fit` evaluates together (scripts/calibrate: one sweep of offline work
units, every candidate judged in the same task as its scene), `tell` takes their scores.
"""
import math
from collections import defaultdict

import numpy as np

from bag_sim.config import with_values

from .methods import experiment_methods
from .paper import COLUMNS, TABLE2

HELD_OUT_METHODS = ("normal_error",)
HELD_OUT_COLUMNS = tuple(c for c in COLUMNS if c[0] == "random")
PAPER_TRIALS = {"random": 10}  # per cell; tilt cells had 12
PAPER_TRIALS_TILT = 12


def column_of(row):
    return ("random" if row["random"] else str(int(float(row["tilt_deg"]))), row["size"])


def paper_count(method, column):
    n = PAPER_TRIALS.get(column[0], PAPER_TRIALS_TILT)
    return round(TABLE2[method][COLUMNS.index(column)] / 100.0 * n), n


def is_held_out(method, column):
    return method in HELD_OUT_METHODS or column in HELD_OUT_COLUMNS


def cell_rates(rows, verdicts, model="ring"):
    """{(method, column): [successes, n]} of the paper's four methods: rows are the scenes' cache
    rows, verdicts their judge_row outcomes ({method: {model: (success, ...)}}) in row order."""
    cells = defaultdict(lambda: [0, 0])
    for row, out in zip(rows, verdicts):
        for method in (m.name for m in experiment_methods("paper")):
            c = cells[(method, column_of(row))]
            c[0] += int(out[method][model][0])
            c[1] += 1
    return dict(cells)


def log_likelihood(cells, held_out):
    """Binomial log-likelihood of the paper's counts in the fit (held_out=False) or the
    held-out cells; our rate is smoothed by half a trial so that 0 % and 100 % stay finite."""
    total = 0.0
    for (method, column), (k, n) in cells.items():
        if is_held_out(method, column) != held_out:
            continue
        p = (k + 0.5) / (n + 1.0)
        kp, n_p = paper_count(method, column)
        total += math.lgamma(n_p + 1) - math.lgamma(kp + 1) - math.lgamma(n_p - kp + 1) + \
            kp * math.log(p) + (n_p - kp) * math.log(1 - p)
    return total


def cell_error_points(cells, held_out):
    """Mean |ours - paper| in percentage points over the fit or the held-out cells."""
    errs = [abs(100.0 * k / n - TABLE2[m][COLUMNS.index(c)]) for (m, c), (k, n) in cells.items()
            if is_held_out(m, c) == held_out and n]
    return float(np.mean(errs)) if errs else float("nan")


class CoordinateSearch:
    """Coordinate search of the free parameters as ask/tell batches. One batch per coordinate:
    every grid value of that parameter but the current one, scored together; `tell` then walks
    them in grid order and keeps a value whenever it raises the best log-likelihood, exactly as
    trying them one after another would (the grid value nearest the coordinate's start is
    re-scored from memory when an earlier one moved the parameter, as a one-by-one search
    re-evaluates it)."""

    def __init__(self, free, start, grid_points=5, sweeps=1):
        self.free, self.grid_points = list(free), grid_points
        self.values, self.best = dict(start), None
        self.history, self._scores = [], {}
        self._coords = [(s, d) for s in range(sweeps) for d in self.free]
        self._asked = None

    @staticmethod
    def _key(values):
        return tuple(sorted(values.items()))

    def done(self):
        return self.best is not None and not self._coords

    def ask(self):
        """The next batch of candidate value sets (empty once the search is over)."""
        if self.best is None:
            self._asked = [dict(self.values)]
        elif self._coords:
            d = self._coords[0][1]
            self._asked = [c for c in self._line(d) if self._key(c) not in self._scores]
        else:
            self._asked = []
        return [dict(c) for c in self._asked]

    def _line(self, d):
        return [dict(self.values, **{d.key: float(v)}) for v in np.linspace(d.low, d.high, self.grid_points)]

    def tell(self, scores):
        """scores[i] = (log_likelihood, cells) of the i-th candidate of the last ask."""
        for c, sc in zip(self._asked, scores):
            self._scores[self._key(c)] = sc
        if self.best is None:
            self._record(self.values)
            self.best = self._scores[self._key(self.values)]
            return None
        sweep, d = self._coords.pop(0)
        for c in self._line(d):
            if math.isclose(c[d.key], self.values[d.key]):
                continue
            sc = self._record(c)
            if sc[0] > self.best[0]:
                self.best, self.values = sc, c
        return sweep, d

    def _record(self, values):
        sc = self._scores[self._key(values)]
        self.history.append(dict(values=dict(values), log_likelihood=sc[0]))
        return sc


def fit(evaluate, physics, declared, grid_points=5, sweeps=1, log=print):
    """Coordinate search of the free parameters; returns (values, cells, history).
    evaluate(list of physics sets) -> per set, the cells of cell_rates under it; each batch the
    search asks for is evaluated in one call (in parallel on a sweep engine)."""
    free = [d for d in declared.values() if d.free]
    search = CoordinateSearch(free, {d.key: float(physics[d.section][d.name]) for d in free}, grid_points, sweeps)
    while not search.done():
        batch = search.ask()
        cells = evaluate([with_values(physics, vals, declared) for vals in batch]) if batch else []
        step = search.tell([(log_likelihood(c, held_out=False), c) for c in cells])
        if step is None:
            log("start %s: log-likelihood %.2f" % (search.values, search.best[0]))
        else:
            sweep, d = step
            log("sweep %d, %s = %g: log-likelihood %.2f (%d candidates in parallel)"
                % (sweep + 1, d.key, search.values[d.key], search.best[0], len(batch)))
    return search.values, search.best[1], search.history
