"""The ask/tell loop: candidates asked in fixed batches, evaluated in parallel, told in
candidate order, the study kept in ``DIR/study.db`` (Optuna's RDB storage, SQLite).

Determinism: candidate ``k``'s keys are asked with samplers seeded from (``sampler_seed``,
``k``, the key's index),
and a batch is told only once all its candidates are evaluated, in order; so candidate
``k`` depends only on the candidates of earlier batches, never on the order trials finish
in or on where they ran (local pool or Dask): a fixed ``sampler_seed`` gives one study.

Resumability: a candidate is an Optuna trial, written to ``study.db`` when it is asked;
a study killed (even ``kill -9``) and restarted finds the candidates of its unfinished
batch still ``RUNNING``, asks the keys a kill left unasked (the same values: the samplers
are seeded per key), evaluates them (their finished campaign trials are reused from
``DIR/trials/``), and tells them: no told candidate is
lost, none asked twice, and the study is the one an uninterrupted run gives.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from swarm_mj.errors import UserError
from swarm_mj.tune.evaluate import evaluate
from swarm_mj.tune.space import suggest_all

STUDY_NAME = "tune"


def make_sampler(study, number: int, index: int = -1):
    """The sampler of candidate ``number``'s key ``index`` (-1: the sampler the trial is
    created with), seeded from (sampler_seed, number, index): a key's value depends on the
    study's history and these alone, so a candidate whose asking a kill cut short gets,
    once resumed, the values the uninterrupted study gives it."""
    import optuna

    seed = (study.sampler_seed * 1_000_003 + number * 1_009 + index + 1) % (2**32)
    if study.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    if study.sampler == "cmaes":
        return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False,
                                            n_startup_trials=min(study.batch, 4))
    startup = max(2, min(10, study.candidates // 3))
    return optuna.samplers.TPESampler(seed=seed, n_startup_trials=startup)


def _suggest(ost, study, trial, number: int) -> dict:
    """Every key of candidate ``number`` (those stored already are read back), each asked
    with its own seeded sampler; then the candidate is marked fully asked."""
    def before(index: int) -> None:
        ost.sampler = make_sampler(study, number, index)

    values = suggest_all(study.space, trial, before)
    trial.set_user_attr("asked", True)
    return values


def storage_url(out: Path) -> str:
    return f"sqlite:///{Path(out).resolve() / 'study.db'}"


def open_study(study, out: Path):
    """Create or load ``DIR/study.db``; refuse a folder holding another study."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    directions = [o.direction for o in study.objectives]
    ost = optuna.create_study(storage=storage_url(out), study_name=STUDY_NAME,
                              directions=directions, load_if_exists=True,
                              sampler=make_sampler(study, 0))
    held = ost.user_attrs.get("identity")
    if held is None:
        ost.set_user_attr("identity", study.identity())
    elif held != study.identity():
        raise UserError("--out", "", f"{str(out)!r}, which holds another study "
                        f"(identity {held}, this one {study.identity()})",
                        "a new --out for a changed study (the budget alone may change)")
    if [d.name.lower() for d in ost.directions] != directions:
        raise UserError("--out", "", f"{str(out)!r}, a study of other directions",
                        "a new --out")
    return ost


def _tell(ost, study, trial_id: int, rows_by_point) -> None:
    import math

    import optuna

    from swarm_mj.tune.objective import metric

    trial = optuna.Trial(ost, trial_id)
    values = [o.value(rows_by_point) for o in study.objectives]
    succ = [sum(r["status"] == "ok" and r.get("completed") is True and
                r.get("phenotype") == "match" for r in rows) for rows in rows_by_point]
    trial.set_user_attr("successes", succ)
    trial.set_user_attr("trials", [len(rows) for rows in rows_by_point])
    trial.set_user_attr("success_rate", [metric(rows, "success_rate") for rows in rows_by_point])
    if study.tiebreak is not None:
        tie = study.tiebreak.value(rows_by_point)
        trial.set_user_attr("tiebreak", None if math.isnan(tie) else tie)
    if any(math.isnan(v) for v in values):
        trial.set_user_attr("reason", "an objective with nothing to take (no ok trial?)")
        ost.tell(trial, state=optuna.trial.TrialState.FAIL)
        return
    ost.tell(trial, values if len(values) > 1 else values[0])


def run_study(study, out: Path, executor, quiet: bool = False) -> dict:
    """Ask, evaluate and tell until ``study.candidates`` candidates are finished.

    Returns ``{"ran", "reused"}`` (trials of this invocation) and ``"study"`` (Optuna's)."""
    import optuna

    running = optuna.trial.TrialState.RUNNING
    t0 = time.perf_counter()
    ost = open_study(study, out)
    ran = reused = 0
    while True:
        trials = ost.get_trials(deepcopy=False)
        pending = [t for t in trials if t.state == running]
        n = len(trials)
        if not pending and n >= study.candidates:
            break
        start = pending[0].number if pending else n
        end = min(start - start % study.batch + study.batch, max(study.candidates, n))
        batch = []
        for t in pending:  # asked before a kill: read back, the keys not yet asked asked
            if t.user_attrs.get("asked"):
                batch.append((t._trial_id, t.number, dict(t.params)))
                continue
            ost.sampler = make_sampler(study, t.number)
            trial = optuna.Trial(ost, t._trial_id)
            batch.append((t._trial_id, t.number, _suggest(ost, study, trial, t.number)))
        while n < end:  # ask the rest of this batch, each with its own seeded samplers
            ost.sampler = make_sampler(study, n)
            trial = ost.ask()
            batch.append((trial._trial_id, trial.number, _suggest(ost, study, trial, n)))
            n += 1
        got = evaluate(study, [(num, vals) for _, num, vals in batch], study.seeds, out,
                       executor)
        ran += got.ran
        reused += got.reused
        for tid, num, _ in batch:  # told in candidate order
            _tell(ost, study, tid, got.rows[num])
        wall = ost.user_attrs.get("wall_s", 0.0) + (time.perf_counter() - t0)
        ost.set_user_attr("wall_s", wall)
        ost.set_user_attr("trials_run", ost.user_attrs.get("trials_run", 0) + got.ran)
        t0 = time.perf_counter()
        if not quiet:
            done = [t for t in ost.get_trials(deepcopy=False) if t.state.is_finished()]
            print(f"  candidates {batch[0][1]}-{batch[-1][1]} told ({len(done)}/"
                  f"{study.candidates}): {got.ran} trials run, {got.reused} reused",
                  file=sys.stderr, flush=True)
        from swarm_mj.tune.candidates import write_candidates

        write_candidates(ost, study, out)
    return {"ran": ran, "reused": reused, "study": ost}
