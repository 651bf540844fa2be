"""System identification of bag_sim's free physics parameters against the paper's Table 2.

Only parameters that physics.yaml marks `free` move, only inside their declared ranges,
only on dev (calibration) seeds. The objective is the binomial log-likelihood of the
paper's counts (12 trials per tilt cell, 10 per random cell) under our per-cell success
rates. Part of the table is held out of the fit and reported as validation: the NE row and
the random-tilt columns. Common random numbers: every evaluation judges the same scenes with
the same draws, so differences between evaluations come from the parameters alone. The
search itself is calibration_run (a seeded optuna study, study.py).
"""
import math
from collections import defaultdict

import numpy as np

from bag_sim.config import RENDER_SECTIONS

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


def parameter_space(declared, physics, sources=None):
    """{"render": [Declared], "judge": [Declared], "skipped": {key: reason}, "sources": {key: text}}:
    the parameters physics.yaml marks free, split into those that shape the rendered scene
    (bag_sim.config.RENDER_SECTIONS: a trial must re-render and re-perceive) and those only the
    judge reads. Camera parameters are left out while camera.pose_model is fixed (they change
    nothing then); every ranged parameter that is not free is listed with physics.yaml's reason."""
    out = dict(render=[], judge=[], skipped={}, sources=dict(sources or {}))
    fixed_camera = physics["camera"]["pose_model"] == "fixed"
    for d in declared.values():
        if not d.free:
            out["skipped"][d.key] = "not free (physics.yaml's header says why)"
        elif d.section == "camera" and fixed_camera:
            out["skipped"][d.key] = "free, but camera.pose_model is fixed: it changes no scene"
        else:
            out["render" if d.section in RENDER_SECTIONS else "judge"].append(d)
    return out
