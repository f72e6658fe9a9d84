"""``swarm-mj grow``: the --json schema and the human summary."""

import json
import subprocess
import sys

import pytest


class Result:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def grow(*args, capsys=None):
    """Run ``swarm-mj grow`` in-process (with capsys) or in a subprocess."""
    if capsys is None:
        return subprocess.run([sys.executable, "-m", "swarm_mj.cli", "grow", *args],
                              capture_output=True, text=True, timeout=120)
    from swarm_mj.cli import main

    rc = main(["grow", *args])
    cap = capsys.readouterr()
    return Result(rc, cap.out, cap.err)


@pytest.mark.parametrize("args,ports,size", [
    (["--genome", "chain", "--param", "xN=6", "--agents", "10", "--graph", "complete"],
     ["X"], 6),
    (["--genome", "creature", "--agents", "200", "--seed", "3"], ["X", "Y"], 9),
    (["--genome", "creature", "--param", "xN=7", "--param", "yN=3", "--agents", "60",
      "--loss", "0.3", "--graph", "complete"], ["X", "Y"], 13),
])
def test_json_schema(args, ports, size, capsys):
    res = grow(*args, "--json", capsys=capsys)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 1
    out = json.loads(lines[0])
    assert set(out) == {"agents", "steps", "complete", "phenotype", "links", "gradients"}
    n = out["agents"]
    assert isinstance(out["steps"], int) and out["steps"] > 0
    assert out["phenotype"] in ("match", "partial", "invalid")
    assert out["complete"] is (out["phenotype"] == "match")
    assert list(out["gradients"]) == ports
    for g in out["gradients"].values():
        assert len(g) == n and all(isinstance(v, int) for v in g)
    for link in out["links"]:
        assert set(link) == {"parent", "child", "port"} and link["port"] in ports
        assert 0 <= link["parent"] < n and 0 <= link["child"] < n
    assert out["complete"]
    assert len(out["links"]) == size - 1
    assert out["gradients"]["X"][0] == 0  # agent 0 is the seed
    # same arguments, same output
    assert grow(*args, "--json", capsys=capsys).stdout == res.stdout


def test_json_in_a_subprocess():
    res = grow("--genome", "chain", "--agents", "6", "--graph", "complete", "--json")
    assert res.returncode == 0 and res.stderr == ""
    out = json.loads(res.stdout)
    assert out["complete"] and out["agents"] == 6 and len(out["links"]) == 3


def test_human_summary(capsys):
    res = grow("--genome", "chain", "--agents", "8", "--graph", "complete", capsys=capsys)
    assert res.returncode == 0
    assert "complete after" in res.stdout and "phenotype match" in res.stdout


def test_step_limit(capsys):
    res = grow("--genome", "creature", "--agents", "50", "--max-steps", "3", "--json",
               capsys=capsys)
    out = json.loads(res.stdout)
    assert out["steps"] == 3 and not out["complete"] and out["phenotype"] == "partial"
