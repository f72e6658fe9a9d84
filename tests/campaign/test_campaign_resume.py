"""Campaign results: reused exactly under their trial_id, never across configurations;
independent of the executor; failures are rows, not crashes."""

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from swarm_mj.campaign import load_sweep, make_executor, run_campaign
from swarm_mj.campaign.executors import SerialExecutor

ROOT = Path(__file__).parents[2]
FIG5 = ROOT / "experiments" / "fig5_creature.toml"
SHORT = "stop.max_time=2"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "swarm_mj.cli", *args], capture_output=True,
                          text=True)


def test_a_changed_key_into_the_same_folder_reuses_nothing(tmp_path):
    """The defect of the old sweep: a second --set into the same folder reported the first
    configuration's results as its own."""
    out = str(tmp_path / "out")
    first = cli("sweep", str(FIG5), "--seeds", "0-1", "--workers", "1", "--set", SHORT,
                "--out", out, "--quiet")
    assert first.returncode == 0, first.stderr
    table1 = pd.read_parquet(Path(out) / "results.parquet")
    second = cli("sweep", str(FIG5), "--seeds", "0-1", "--workers", "1", "--set", SHORT,
                 "--set", "medium.loss=0.5", "--out", out, "--quiet")
    assert second.returncode == 0, second.stderr
    assert "2 trials run, 0 reused" in second.stdout
    table2 = pd.read_parquet(Path(out) / "results.parquet")
    assert len(table2) == 2 and not set(table1.trial_id) & set(table2.trial_id)
    assert not set(table1.state_hash) & set(table2.state_hash)
    # and back to the first configuration: its results are found again, nothing runs
    third = cli("sweep", str(FIG5), "--seeds", "0-1", "--workers", "1", "--set", SHORT,
                "--out", out, "--quiet")
    assert "0 trials run, 2 reused" in third.stdout
    table3 = pd.read_parquet(Path(out) / "results.parquet")
    assert table3.trial_id.tolist() == table1.trial_id.tolist()
    assert table3.state_hash.tolist() == table1.state_hash.tolist()


def test_results_table_columns_and_no_resume(tmp_path):
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(f'[sweep]\nbase = "{FIG5}"\nseeds = "0-1"\n[sweep.grid]\n'
                          f'"medium.loss" = [0.0, 0.2]\n[sweep.set]\n"stop.max_time" = 2.0\n')
    sweep = load_sweep(sweep_file)
    result = run_campaign(sweep, tmp_path / "out", SerialExecutor(), quiet=True)
    table = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert list(table.columns[:8]) == ["trial_id", "point", "seed", "medium.loss", "status",
                                       "error", "experiment", "fidelity"]
    for col in ("completed", "phenotype", "t_complete_s", "t_equilibrium_s", "sim_time_s",
                "wall_time_s", "n_links", "state_hash"):
        assert col in table.columns
    assert table["medium.loss"].tolist() == [0.0, 0.0, 0.2, 0.2]
    assert table.seed.tolist() == [0, 1, 0, 1] and set(table.status) == {"ok"}
    assert table.n_links.tolist() == [len(result.records[t]["metrics"]["links"])
                                      for t in table.trial_id]
    # what the report needs is in the results: it is built from them without MuJoCo
    assert table.genome.tolist() == ["creature"] * 4 and table.target_size.tolist() == [9] * 4
    code = ("import sys\nfrom swarm_mj.cli import main\n"
            f"assert main(['report', {str(tmp_path / 'out')!r}]) == 0\n"
            "assert 'mujoco' not in sys.modules, 'mujoco imported'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    csv = pd.read_csv(tmp_path / "out" / "results.csv")
    assert csv.trial_id.tolist() == table.trial_id.tolist()
    again = run_campaign(sweep, tmp_path / "out", SerialExecutor(), quiet=True, resume=False)
    assert again.ran == 4 and again.reused == 0
    assert [r["state_hash"] for r in again.rows] == table.state_hash.tolist()


def test_local_pool_and_serial_give_identical_results(tmp_path):
    sweep = load_sweep(FIG5, [SHORT], seeds=[5, 6, 7])
    serial = run_campaign(sweep, tmp_path / "s", make_executor(1, None), quiet=True,
                          report=False)
    pool = run_campaign(sweep, tmp_path / "p", make_executor(2, None), quiet=True,
                        report=False)
    assert [(r["trial_id"], r["state_hash"]) for r in serial.rows] == [
        (r["trial_id"], r["state_hash"]) for r in pool.rows]


def test_a_trial_that_fails_is_an_error_row_and_the_sweep_goes_on(tmp_path, monkeypatch):
    from swarm_mj.world import World

    real_step = World.step

    def failing_step(self, wheels):
        if self.n == 12:
            raise ValueError("a bug in a stage")
        real_step(self, wheels)

    monkeypatch.setattr(World, "step", failing_step)
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(f'[sweep]\nbase = "{FIG5}"\nseeds = [0]\n[sweep.grid]\n'
                          f'"world.n_robots" = [12, 20]\n[sweep.set]\n"stop.max_time" = 1.0\n')
    result = run_campaign(load_sweep(sweep_file), tmp_path / "out", SerialExecutor(),
                          quiet=True)
    table = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert table.status.tolist() == ["error", "ok"]
    assert table.error[0].startswith("ValueError: a bug in a stage (")
    assert result.summaries[0].errors == 1 and result.summaries[1].errors == 0
    monkeypatch.setattr(World, "step", real_step)
    rerun = run_campaign(load_sweep(sweep_file), tmp_path / "out", SerialExecutor(),
                         quiet=True)
    assert rerun.ran == 1 and rerun.reused == 1  # the failed trial runs again, only it
    assert pd.read_parquet(tmp_path / "out" / "results.parquet").status.tolist() == ["ok"] * 2


def test_ctrl_c_stops_a_serial_sweep_and_keeps_what_ran(tmp_path, monkeypatch):
    from swarm_mj.world import World

    real_step = World.step
    calls = {"n": 0}

    def interrupted_step(self, wheels):
        calls["n"] += 1
        if calls["n"] == 15:  # in the second trial (10 ticks per trial)
            raise KeyboardInterrupt
        real_step(self, wheels)

    monkeypatch.setattr(World, "step", interrupted_step)
    sweep = load_sweep(FIG5, ["stop.max_time=1"], seeds=[0, 1, 2])
    with pytest.raises(KeyboardInterrupt):
        run_campaign(sweep, tmp_path, SerialExecutor(), quiet=True)
    table = pd.read_parquet(tmp_path / "results.parquet")
    assert table.seed.tolist() == [0, 1] and table.status.tolist() == ["ok", "error"]
    assert table.error[1].startswith("interrupted at t=0.")
    monkeypatch.setattr(World, "step", real_step)
    again = run_campaign(sweep, tmp_path, SerialExecutor(), quiet=True)
    assert again.ran == 2 and again.reused == 1


def test_sweep_command_prints_success_counts_and_require(tmp_path):
    res = cli("sweep", str(FIG5), "--seeds", "0-1", "--out", str(tmp_path), "--set",
              "stop.max_time=3", "--require", "1", "--quiet")
    assert res.returncode == 1  # nothing completes in 3 s: --require fails the command
    assert "fig5_creature (planar): 0/2 successes" in res.stdout
    manifest = json.loads((tmp_path / "sweep.json").read_text())
    assert manifest["seeds"] == [0, 1] and manifest["overrides"] == ["stop.max_time=3"]
    assert (tmp_path / "report.md").exists()


@pytest.mark.parametrize("args, needle", [
    (["--workers", "0"], "--workers: found 0, expected an integer >= 1"),
    (["--seeds", "x"], "--seeds: found 'x'"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "--workers: found 2 with"),
    (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler: found 'tcp://127.0.0.1:1' ("),
])
def test_bad_sweep_arguments_are_one_line(tmp_path, args, needle):
    res = cli("sweep", str(FIG5), "--out", str(tmp_path), "--quiet", *args)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], res.stderr


def test_several_bases_are_one_experiment_column(tmp_path):
    chain = ROOT / "experiments" / "fig5h_chain9.toml"
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(f'[sweep]\nbase = ["{FIG5}", "{chain}"]\nseeds = [0]\n'
                          f'[sweep.set]\n"stop.max_time" = 1.0\n')
    run_campaign(load_sweep(sweep_file), tmp_path / "out", SerialExecutor(), quiet=True)
    table = pd.read_parquet(tmp_path / "out" / "results.parquet")
    assert list(table.columns).count("experiment") == 1
    assert table.experiment.tolist() == ["fig5_creature", "fig5h_chain9"]
    assert table.n_robots.tolist() == [20, 20] and table.point.tolist() == [0, 1]


def test_reused_results_of_other_code_are_named(tmp_path, capsys):
    """A sweep resumed after the simulator's code changed reuses its results (the code is
    not part of a trial's identity) but says how many came from other code."""
    from swarm_mj.campaign.identity import source_fingerprint

    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(f'[sweep]\nbase = "{FIG5}"\nseeds = "0-1"\n'
                          f'[sweep.set]\n"stop.max_time" = 1.0\n')
    sweep = load_sweep(sweep_file)
    out = tmp_path / "out"
    first = run_campaign(sweep, out, SerialExecutor(), quiet=False, report=False)
    assert {r["source"] for r in first.records.values()} == {source_fingerprint()}
    capsys.readouterr()
    again = run_campaign(sweep, out, SerialExecutor(), quiet=False, report=False)
    assert again.reused == 2 and "other swarm_mj code" not in capsys.readouterr().err
    stored = sorted((out / "trials").glob("*.json"))
    record = json.loads(stored[0].read_text())
    record["source"] = "0" * 16  # as if computed before an edit of the code
    stored[0].write_text(json.dumps(record))
    third = run_campaign(sweep, out, SerialExecutor(), quiet=False, report=False)
    assert third.reused == 2 and third.ran == 0
    assert "1 of the 2 results reused" in capsys.readouterr().err
