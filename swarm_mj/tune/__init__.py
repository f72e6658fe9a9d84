"""Tuning and calibration: search experiment keys for a goal, on the campaign machinery.

    spec         the study file: base experiment or sweep, space, objectives, seeds, budget
    space        the search space: ranges and choices checked against the keys' bounds
    objective    metrics and expressions over a candidate's result rows
    evaluate     a candidate's trials as campaign trials, stored under their trial_id
    loop         Optuna's ask/tell in fixed batches, study.db, resume after a kill
    validate     the base and the best candidates on the held-out seeds
    sensitivity  one-at-a-time over the same space (--sensitivity)
    report       candidates.csv, report.md and its plots
"""
