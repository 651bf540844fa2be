"""The calibration's optimizer: a seeded optuna study over declared ranges, asked and told in
batches so that each batch is judged as one sweep (in parallel on the sweep engine).

The sampler is TPE (multivariate, with the constant liar for the trials of a batch still
pending), seeded: the same seed, parameters, start and scores give the same trials. The first
trial is the start (physics.yaml's values, or an earlier stage's best), so the best found is
never worse than it. A proposal always lies inside its parameter's declared range (optuna's
float distributions are closed intervals; `ask` checks every value again).
"""
import logging
import warnings

import optuna
from optuna.distributions import FloatDistribution

from .sweep import log_line


class BatchStudy:
    """Maximise a score over `params` (Declared-like: key, low, high) in batches of trials."""

    def __init__(self, params, start, seed, startup_trials=8):
        self.params = list(params)
        self.distributions = {d.key: FloatDistribution(d.low, d.high) for d in self.params}
        optuna.logging.set_verbosity(logging.WARNING)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # multivariate TPE is marked experimental
            sampler = optuna.samplers.TPESampler(seed=int(seed), n_startup_trials=startup_trials,
                                                 multivariate=True, constant_liar=True)
        self.study = optuna.create_study(direction="maximize", sampler=sampler)
        self.study.enqueue_trial({d.key: float(start[d.key]) for d in self.params})
        self.best, self.history, self._pending = None, [], []

    def ask(self, n):
        """The next n candidate value sets {key: value}."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self._pending = [self.study.ask(self.distributions) for _ in range(n)]
        batch = [{d.key: float(t.params[d.key]) for d in self.params} for t in self._pending]
        for values in batch:
            for d in self.params:
                if not d.low <= values[d.key] <= d.high:
                    raise AssertionError("optimizer proposed %s = %g outside [%g, %g]"
                                         % (d.key, values[d.key], d.low, d.high))
        return batch

    def tell(self, scores):
        """scores[i] = (objective, payload) of the i-th candidate of the last ask."""
        if len(scores) != len(self._pending):
            raise ValueError("told %d scores for %d asked trials" % (len(scores), len(self._pending)))
        for trial, (objective, payload) in zip(self._pending, scores):
            self.study.tell(trial, float(objective))
            values = {d.key: float(trial.params[d.key]) for d in self.params}
            self.history.append(dict(values=values, objective=float(objective)))
            if self.best is None or objective > self.best[0]:
                self.best = (float(objective), payload, values)
        self._pending = []


def optimise(evaluate, params, start, trials, batch, seed, objective, log=log_line, label="study"):
    """Runs a BatchStudy of `trials` trials (batches of `batch`): evaluate(list of value sets) ->
    list of payloads (the cells), objective(payload) -> the score maximised. Returns the study
    (its .best = (score, payload, values), .history)."""
    study = BatchStudy(params, start, seed, startup_trials=min(8, max(1, trials // 3)))
    done = 0
    while done < trials:
        asked = study.ask(min(batch, trials - done))
        payloads = evaluate(asked)
        study.tell([(objective(p), p) for p in payloads])
        done += len(asked)
        log("%s: %d/%d trials, best objective %.2f" % (label, done, trials, study.best[0]))
    return study
