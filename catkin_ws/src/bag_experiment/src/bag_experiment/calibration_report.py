"""The calibration report (results/reports/calibration/calibration.md): the prediction made
from the one-at-a-time sensitivity before the fit, the fit beside it, per-parameter values with
their ranges and edges, the goals and, for each goal not met, which range would have to move
and how far (a linear extrapolation of the sensitivity, with the range's source to judge it)."""
from pathlib import Path

import numpy as np

from .calibration import cell_error_points, is_held_out, log_likelihood
from .methods import experiment_methods, label
from .paper import COLUMNS, TABLE2



def paper_methods():
    """The paper's methods (method files of group paper) in report order."""
    return [m.name for m in experiment_methods("paper")]


WITHIN_PAPER_AVERAGE = 10.0   # points: every paper strategy's average within this of the paper's
HELD_OUT_GOAL = 12.0          # points: held-out cells' mean |ours - paper|


def rates(cells):
    return {mc: 100.0 * k / n for mc, (k, n) in cells.items() if n}


def method_means(cells_or_rates, is_rates=False):
    r = cells_or_rates if is_rates else rates(cells_or_rates)
    return {label(m): float(np.mean([r[(m, c)] for c in COLUMNS if (m, c) in r])) for m in paper_methods()
            if any((m, c) in r for c in COLUMNS)}


def paper_means():
    return {label(m): float(np.mean(TABLE2[m][:len(COLUMNS)])) for m in paper_methods()}


def _mean_over(r, method, tilts):
    vals = [v for (m, (t, _)), v in r.items() if m == method and t in tilts]
    return float(np.mean(vals)) if vals else float("nan")


def goal_metrics(r):
    """{goal: (value, target)}: met when value <= target. r: {(method, column): percent}."""
    out = {}
    held = [abs(v - TABLE2[m][COLUMNS.index(c)]) for (m, c), v in r.items() if is_held_out(m, c)]
    out["held-out mean |ours - paper| (points)"] = (float(np.mean(held)) if held else float("nan"), HELD_OUT_GOAL)
    means, paper = method_means(r, True), paper_means()
    for m in paper_methods():
        if label(m) in means:
            out["%s average within 10 of the paper's (|diff|, points)" % label(m)] = \
                (abs(means[label(m)] - paper[label(m)]), WITHIN_PAPER_AVERAGE)
    high = ("20", "30")
    others = [_mean_over(r, m, high) for m in paper_methods() if m != "z_error"]
    out["ZE lowest at 20-30 deg (ZE - lowest other, points)"] = (_mean_over(r, "z_error", high) - min(others), 0.0)
    for m in ("normal_error", "ascc"):
        small = np.mean([v for (mm, (t, s)), v in r.items() if mm == m and s == "small"])
        big = np.mean([v for (mm, (t, s)), v in r.items() if mm == m and s == "big"])
        out["%s lower on the small bag (small - big, points)" % label(m)] = (float(small - big), -1e-9)
    return out


def predicted_means(sens, params, start):
    """Each parameter at whichever of its start and range ends the one-at-a-time run scored
    highest (fit log-likelihood, on that parameter's scope), the per-cell effects added."""
    base = rates(sens["base_all"])
    pred, choices = dict(base), {}
    for d in params:
        e = sens["ends"][d.key]
        ref = sens["base_all"] if e["scope"] == "all" else sens["base_subset"]
        options = {"start": (log_likelihood(ref, False), ref), "low": (log_likelihood(e["low"], False), e["low"]),
                   "high": (log_likelihood(e["high"], False), e["high"])}
        choice = max(options, key=lambda k: options[k][0])
        choices[d.key] = choice
        r_ref, r_end = rates(ref), rates(options[choice][1])
        for mc in pred:
            if mc in r_ref and mc in r_end:
                pred[mc] += r_end[mc] - r_ref[mc]
    pred = {mc: float(np.clip(v, 0.0, 100.0)) for mc, v in pred.items()}
    held = [abs(v - TABLE2[m][COLUMNS.index(c)]) for (m, c), v in pred.items() if is_held_out(m, c)]
    fit = [abs(v - TABLE2[m][COLUMNS.index(c)]) for (m, c), v in pred.items() if not is_held_out(m, c)]
    return dict(means=method_means(pred, True), rates=pred, choices=choices,
                held_out_error=float(np.mean(held)), fit_error=float(np.mean(fit)))


def range_moves(sens, params, values, final_rates, sources, goal):
    """For an unmet goal, the parameters whose range would have to move, nearest first:
    [(key, value needed, beyond which end, how far as a fraction of the range)], from the
    one-at-a-time slope of the goal's metric (a linear extrapolation)."""
    value, target = goal_metrics(final_rates)[goal]
    need = target - value
    out = []
    for d in params:
        e = sens["ends"][d.key]
        slope = (goal_metrics(rates(e["high"]))[goal][0] - goal_metrics(rates(e["low"]))[goal][0]) / (d.high - d.low)
        if not np.isfinite(slope) or abs(slope) < 1e-12:
            continue
        wanted = values.get(d.key, d.value) + need / slope
        if d.low <= wanted <= d.high:
            out.append((d.key, wanted, "inside", 0.0))
        else:
            end, past = ("high", wanted - d.high) if wanted > d.high else ("low", d.low - wanted)
            out.append((d.key, wanted, end, past / (d.high - d.low)))
    return sorted(out, key=lambda t: t[3])[:3]


def _table2(cells):
    head = ["%s° %s" % (t, s[0].upper()) if t != "random" else "random %s" % s[0].upper() for t, s in COLUMNS]
    lines = ["| method | " + " | ".join(head) + " |", "|---|" + "---:|" * len(head)]
    for m in paper_methods():
        ours = []
        for c in COLUMNS:
            k, n = cells.get((m, c), (0, 0))
            ours.append(("%.0f%s" % (100.0 * k / n, "*" if is_held_out(m, c) else "")) if n else "–")
        lines.append(f"| {label(m)} (ours) | " + " | ".join(ours) + " |")
        lines.append(f"| {label(m)} (paper) | " + " | ".join("%.0f" % v for v in TABLE2[m][:len(COLUMNS)]) + " |")
    return lines


def _sensitivity_lines(state):
    sens, start = state["sensitivity"], state["start"]
    lines = ["| parameter | scope | range | start | Δ fit LL at low | Δ fit LL at high | NE/ZE/ASCC/YG at low (points) "
             "| at high | predicted at |", "|---|---|---|---:|---:|---:|---|---|---|"]
    for d in state["space"]["render"] + state["space"]["judge"]:
        e = sens["ends"][d.key]
        ref = sens["base_all"] if e["scope"] == "all" else sens["base_subset"]
        ll0, m0 = log_likelihood(ref, False), method_means(ref)
        eff = []
        for end in ("low", "high"):
            m = method_means(e[end])
            eff.append("/".join("%+.0f" % (m[k] - m0[k]) for k in ("NE", "ZE", "ASCC", "YG")))
        lines.append("| `%s` | %s | [%g, %g] | %g | %+.2f | %+.2f | %s | %s | %s |" % (
            d.key, e["scope"], d.low, d.high, start[d.key], log_likelihood(e["low"], False) - ll0,
            log_likelihood(e["high"], False) - ll0, eff[0], eff[1], state["prediction"]["choices"][d.key]))
    return lines


def _fit_lines(state):
    values, cells, space = state["values"], state["cells"], state["space"]
    lines = ["## Fit", "", "| parameter | fitted | start | declared range | at the edge? |", "|---|---:|---:|---|---|"]
    edges = []
    for d in space["render"] + space["judge"]:
        v = values[d.key]
        at_edge = min(v - d.low, d.high - v) < 0.02 * (d.high - d.low)
        edges += [d.key] if at_edge else []
        lines.append(f"| `{d.key}` | {v:.4g} | {state['start'][d.key]:.4g} | [{d.low:g}, {d.high:g}] | "
                     f"{'yes (within 2 % of the range): a finding' if at_edge else 'no'} |")
    lines += ["", "Parameters at a range edge: %s." % (", ".join("`%s`" % k for k in edges) or "none"), ""]
    for name, st in state["stages"].items():
        lines.append("- %s study: %d trials, best fit log-likelihood %.2f (first trial = its start: %.2f)"
                     % (name, len(st.history), st.best[0], st.history[0]["objective"]))
    lines += ["", "Binomial log-likelihood of the result: fit cells %.2f, held-out cells %.2f. Mean |ours - paper|: "
              "fit cells %.1f points, held-out cells %.1f points." % (
                  log_likelihood(cells, False), log_likelihood(cells, True), cell_error_points(cells, False),
                  cell_error_points(cells, True)), ""]
    return lines + _table2(cells)


def _goal_lines(state):
    final = rates(state["cells"])
    params = state["space"]["render"] + state["space"]["judge"]
    lines = ["## Goals on these dev scenes (the issue's goals are judged on report seeds by make ensemble)", "",
             "| goal | value | target | met |", "|---|---:|---:|---|"]
    unmet = []
    for goal, (v, t) in goal_metrics(final).items():
        lines.append("| %s | %.1f | %s %.0f | %s |" % (goal, v, "≤" if t >= 0 else "<", t, "yes" if v <= t else "no"))
        unmet += [goal] if not v <= t else []
    for goal in unmet:
        lines += ["", "**%s** not met. Linear extrapolation of the one-at-a-time sensitivity from the fitted values, "
                  "nearest ranges first:" % goal, ""]
        moves = range_moves(state["sensitivity"], params, state["values"], final, state["space"]["sources"], goal)
        if not moves:
            lines.append("- no parameter moved this metric the right way at either end of its range")
        for key, wanted, end, frac in moves:
            where = "inside its range (reachable alone only by giving up other cells)" if end == "inside" else \
                "past its %s end by %.0f %% of the range's width" % (end, 100 * frac)
            lines.append("- `%s` would have to be %.4g, %s. Its source: %s" % (key, wanted, where,
                                                                          state["space"]["sources"].get(key, "?")))
    return lines


def write_report(path, state):
    """Writes the report of `state` so far: before the fit, the prediction alone."""
    pred = state["prediction"]
    measured = method_means(state["cells"]) if "cells" in state else {}
    paper = paper_means()
    lines = list(state["header"]) + ["", "## Prediction (written by make calibrate before the fit)", "",
                                      "From the one-at-a-time sensitivity below (dev seeds), each parameter at the "
                                      "end of its range (or its start) that raised the fit log-likelihood, effects "
                                      "added per cell:", "",
                                      "| method average | predicted | measured after the fit | paper |",
                                      "|---|---:|---:|---:|"]
    for m in ("NE", "ZE", "ASCC", "YG"):
        lines.append("| %s | %.1f | %s | %.1f |" % (m, pred["means"][m], "%.1f" % measured[m] if m in measured
                                                     else "(fit not yet run)", paper[m]))
    lines.append("| held-out cells' mean abs error | %.1f | %s | |" % (
        pred["held_out_error"], "%.1f" % cell_error_points(state["cells"], True) if "cells" in state else "–"))
    lines.append("| fit cells' mean abs error | %.1f | %s | |" % (
        pred["fit_error"], "%.1f" % cell_error_points(state["cells"], False) if "cells" in state else "–"))
    lines += ["", "### Sensitivity (one at a time, both range ends, the others at their start)", ""]
    lines += _sensitivity_lines(state)
    if "cells" in state:
        lines += [""] + _fit_lines(state) + [""] + _goal_lines(state)
    skipped = state["space"].get("skipped", {})
    if skipped:
        by_reason = {}
        for key, reason in skipped.items():
            by_reason.setdefault(reason, []).append("`%s`" % key)
        lines += ["", "## Declared ranges not calibrated", ""] + ["- %s: %s" % (reason, ", ".join(keys))
                                                                  for reason, keys in by_reason.items()]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(lines) + "\n")


__all__ = ["write_report", "predicted_means", "method_means", "goal_metrics", "range_moves"]
