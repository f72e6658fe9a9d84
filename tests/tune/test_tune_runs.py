"""A tiny study end to end; killed with SIGKILL after its first batch and restarted, it is
the study an uninterrupted run gives (no told candidate lost, none asked twice); on a Dask
cluster bound to 127.0.0.1 it is the same study as on the local pool."""

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from swarm_mj.cli import main

TINY = Path(__file__).parent / "tiny.toml"


def tune_args(out, *extra):
    return ["tune", str(TINY), "--out", str(out), *extra]


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    """The tiny study, uninterrupted, on 2 local processes."""
    out = tmp_path_factory.mktemp("clean")
    assert main(tune_args(out, "--workers", "2", "--quiet")) == 0
    return out


def test_tiny_study_end_to_end(clean, capsys):
    cands = pd.read_csv(clean / "candidates.csv")
    assert list(cands.candidate) == [0, 1, 2, 3] and set(cands.state) == {"complete"}
    assert cands["motion.k_att"].between(0.3, 1.2).all()
    assert set(cands["motion.search"]) <= {"alpha", "beta"}
    assert cands.trials.astype(str).eq("2").all()
    rows = pd.read_csv(clean / "results.csv")
    assert set(rows.phase) == {"tune", "validate"} and (rows.status == "ok").all()
    # every tuning trial is an ordinary campaign trial, stored under its trial_id
    assert {p.stem for p in (clean / "trials").glob("*.json")} == set(rows.trial_id)
    held = rows[rows.phase == "validate"]
    assert set(held.seed) == {100} and set(held.candidate) == {-1, int(
        cands.sort_values(["success_rate", "tiebreak"], ascending=[False, True]).candidate.iloc[0])}
    report = (clean / "report.md").read_text()
    for part in ("## Answer", "Best candidate #", "held-out seeds 100", "| base |", "Cost: 4",
                 "![history](history.png)"):
        assert part in report, part
    # a rerun into the same folder runs nothing: every trial is stored under its trial_id
    assert main(tune_args(clean, "--workers", "2", "--quiet")) == 0
    assert "0 trials run" in capsys.readouterr().out
    (clean / "report.md").unlink()
    assert main(["report", str(clean)]) == 0 and (clean / "report.md").read_text() == report


def _complete(db: Path) -> int:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1) as con:
            return con.execute("SELECT count(*) FROM trials WHERE state = 'COMPLETE'"
                               ).fetchone()[0]
    except sqlite3.Error:
        return 0


def test_sigkill_after_the_first_batch_then_restart_is_the_same_study(tmp_path, clean):
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "swarm_mj.cli", *tune_args(out, "--workers", "2")]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and _complete(out / "study.db") < 2:
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)  # the study and its workers, mid second batch
    finally:
        proc.wait(timeout=30)
    assert _complete(out / "study.db") == 2  # the first batch told, the second not
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    assert "candidates 0-1 told" not in again.stderr  # the told batch is not run again
    assert "candidates 2-3 told (4/4)" in again.stderr
    assert (out / "candidates.csv").read_text() == (clean / "candidates.csv").read_text()


def test_dask_cluster_gives_the_local_pools_study(tmp_path, clean):
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                      dashboard_address=None, processes=True) as cluster:
        assert main(tune_args(tmp_path, "--scheduler", cluster.scheduler_address,
                              "--quiet")) == 0
    assert (tmp_path / "candidates.csv").read_text() == (clean / "candidates.csv").read_text()
    got, want = (pd.read_csv(d / "results.csv") for d in (tmp_path, clean))
    assert list(got.state_hash) == list(want.state_hash)
