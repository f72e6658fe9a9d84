"""The command line: one-line errors, exit codes."""

import subprocess
import sys


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "swarm_mj.cli", *args], capture_output=True, text=True
    )


def test_unknown_subcommand_is_one_line_exit_2():
    res = run_cli("nonsense")
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1
    assert "Traceback" not in res.stderr
