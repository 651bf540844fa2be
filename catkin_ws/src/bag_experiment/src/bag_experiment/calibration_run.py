"""make calibrate's procedure, without ROS or the sweep engine (scripts/calibrate supplies them).

`evaluate(render, judge_sets, scope)` is the one call into the world: the scenes of `scope`
("all": every calibration scene; "subset": the render subset) built, rendered and perceived
under the scene-shaping values `render` (cached per render key), judged under every judge
value set of `judge_sets` (one sweep); it returns each set's cells (calibration.cell_rates).

1. Sensitivity, before any fit: every free parameter one at a time at both ends of its range
   (the others at their start), judge parameters on every scene, scene-shaping ones on the
   render subset. From it the NE / ZE / ASCC / YG averages the fit should reach are predicted
   (each parameter at the end, or start, that raises the fit log-likelihood most; effects
   added) and written into the report before the optimisation runs.
2. Judge study: TPE over the judge parameters on every scene's cached perception.
3. Render study: TPE over the scene-shaping parameters on the subset (each trial re-renders and
   re-perceives it), judge parameters at stage 2's best.
4. Final study: every scene re-perceived under stage 3's best, a short judge study from stage
   2's best; the result replaces stage 2's only if its fit log-likelihood is higher.
The objective is always the fit cells' binomial log-likelihood: held-out cells (NE row,
random columns) are computed and reported, never scored.
"""
from dataclasses import dataclass

from .calibration import log_likelihood
from .calibration_report import method_means, predicted_means, write_report
from .study import optimise
from .sweep import log_line


@dataclass
class Budget:
    judge_trials: int = 24
    judge_batch: int = 8
    render_trials: int = 6
    render_batch: int = 2
    final_trials: int = 8
    seed: int = 0


def fit_objective(cells):
    return log_likelihood(cells, held_out=False)


def sensitivity(evaluate, render_ps, judge_ps, start):
    """{"base_all", "base_subset": cells, "ends": {key: {"low": cells, "high": cells, "scope"}}}."""
    judge_start = {d.key: start[d.key] for d in judge_ps}
    render_start = {d.key: start[d.key] for d in render_ps}
    sets = [judge_start] + [dict(judge_start, **{d.key: end}) for d in judge_ps for end in (d.low, d.high)]
    cells = evaluate(render_start, sets, "all")
    out = dict(base_all=cells[0], ends={})
    for i, d in enumerate(judge_ps):
        out["ends"][d.key] = dict(low=cells[1 + 2 * i], high=cells[2 + 2 * i], scope="all")
    if render_ps:
        out["base_subset"] = evaluate(render_start, [judge_start], "subset")[0]
        for d in render_ps:
            ends = [evaluate(dict(render_start, **{d.key: end}), [judge_start], "subset")[0] for end in (d.low, d.high)]
            out["ends"][d.key] = dict(low=ends[0], high=ends[1], scope="subset")
    return out


def run(evaluate, space, start, budget, report_path, header, log=log_line):
    """The whole procedure; returns dict(values, cells, stages, sensitivity, prediction)."""
    render_ps, judge_ps = space["render"], space["judge"]
    sens = sensitivity(evaluate, render_ps, judge_ps, start)
    prediction = predicted_means(sens, render_ps + judge_ps, start)
    state = dict(header=header, space=space, start=start, sensitivity=sens, prediction=prediction)
    write_report(report_path, state)  # the prediction is on disk before any trial of the fit
    log("prediction written to %s: %s" % (report_path, method_means_text(prediction["means"])))
    render = {d.key: start[d.key] for d in render_ps}
    judge_start = {d.key: start[d.key] for d in judge_ps}

    def judge_eval(render_values, scope):
        return lambda sets: evaluate(render_values, sets, scope)

    stages = {}
    a = optimise(judge_eval(render, "all"), judge_ps, judge_start, budget.judge_trials, budget.judge_batch,
                 budget.seed, fit_objective, log, "judge study")
    stages["judge"] = a
    best_ll, best_cells, best_judge = a.best
    best_render = dict(render)
    if render_ps and budget.render_trials > 0:
        b = optimise(lambda sets: [evaluate(r, [best_judge], "subset")[0] for r in sets], render_ps, render,
                     budget.render_trials, budget.render_batch, budget.seed + 1, fit_objective, log, "render study")
        stages["render"] = b
        if b.best[2] != render and budget.final_trials > 0:
            c = optimise(judge_eval(b.best[2], "all"), judge_ps, best_judge, budget.final_trials,
                         budget.judge_batch, budget.seed + 2, fit_objective, log, "final study")
            stages["final"] = c
            if c.best[0] > best_ll:
                best_ll, best_cells, best_judge = c.best
                best_render = dict(b.best[2])
    values = dict(best_render, **best_judge)
    state.update(values=values, cells=best_cells, stages=stages)
    write_report(report_path, state)
    return state


def method_means_text(means):
    return ", ".join("%s %.1f" % (m, v) for m, v in means.items())


__all__ = ["Budget", "run", "sensitivity", "fit_objective", "method_means"]
