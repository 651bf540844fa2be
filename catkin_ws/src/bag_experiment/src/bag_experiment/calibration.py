"""System identification of bag_sim's free physics parameters against the paper's Table 2.

Only parameters that physics.yaml marks `free` move, only inside their declared ranges,
only on dev (calibration) seeds. The objective is the binomial log-likelihood of the
paper's counts (12 trials per tilt cell, 10 per random cell) under our per-cell success
rates. Part of the table is held out of the fit and reported as validation: the NE row and
the random-tilt columns. The search is coordinate-wise over a grid inside each range,
with common random numbers (every evaluation judges the same cached grasps with the same
draws), so differences between evaluations come from the parameters alone.
"""
import math
from collections import defaultdict

import numpy as np

from bag_sim.config import with_values

from .grid import PAPER_METHODS
from .offline import judge_row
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


def cell_rates(rows, scenes, physics, model="ring"):
    """{(method, column): [successes, n]} of the paper's four methods on the cached rows."""
    cells = defaultdict(lambda: [0, 0])
    for row in rows:
        out = judge_row(row, physics, methods=PAPER_METHODS, models=(model,), scene=scenes[row["scene_id"]])
        for method, by_model in out.items():
            c = cells[(method, column_of(row))]
            c[0] += int(by_model[model][0])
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


def fit(rows, scenes, physics, declared, grid_points=5, sweeps=1, log=print):
    """Coordinate search of the free parameters; returns (values, cells, history)."""
    free = [d for d in declared.values() if d.free]
    values = {d.key: float(physics[d.section][d.name]) for d in free}
    history = []

    def score(vals):
        cells = cell_rates(rows, scenes, with_values(physics, vals, declared))
        ll = log_likelihood(cells, held_out=False)
        history.append(dict(values=dict(vals), log_likelihood=ll))
        return ll, cells

    best_ll, best_cells = score(values)
    log("start %s: log-likelihood %.2f" % (values, best_ll))
    for sweep in range(sweeps):
        for d in free:
            for v in np.linspace(d.low, d.high, grid_points):
                if math.isclose(v, values[d.key]):
                    continue
                trial = dict(values, **{d.key: float(v)})
                ll, cells = score(trial)
                if ll > best_ll:
                    best_ll, best_cells, values = ll, cells, trial
            log("sweep %d, %s = %g: log-likelihood %.2f" % (sweep + 1, d.key, values[d.key], best_ll))
    return values, best_cells, history
