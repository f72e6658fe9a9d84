"""``swarm-mj bench --only model --json``: one object per figure, with the keys the
performance docs and scripts read (values sane; no timing assertions)."""

import json

import pytest

from swarm_mj.cli import main
from swarm_mj.commands.bench import MODEL_STAGES

KEYS = {"n", "fidelity", "robot_s_per_s", "ms_per_tick", "cpu_ms_per_tick", "stages",
        "peak_rss_mb", "build_s", "compile_s", "physics_ratio"}


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_model_json_has_the_keys(capsys, fidelity):
    rc = main(["bench", "--only", "model", "--robots", "9,12", "--fidelity", fidelity,
               "--ticks", "2", "--warmup", "1", "--json"])
    assert rc == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 2  # only the objects on stdout, one per robot count
    for n, line in zip((9, 12), out, strict=True):
        r = json.loads(line)
        assert KEYS <= set(r)
        assert (r["n"], r["fidelity"]) == (n, fidelity)
        assert set(r["stages"]) == {s for s, _ in MODEL_STAGES} | {"other"}
        assert all(v >= 0 for k, v in r["stages"].items() if k != "other")
        assert r["ms_per_tick"] == pytest.approx(sum(r["stages"].values()))
        assert r["robot_s_per_s"] == pytest.approx(n * 0.1 / (r["ms_per_tick"] / 1e3))
        assert 0 < r["compile_s"] < r["build_s"]
        assert r["peak_rss_mb"] > 10 and r["cpu_ms_per_tick"] > 0
        assert r["physics_ratio"] > 0 and r["physics_ms_per_tick"] > 0


def test_json_needs_only_model():
    assert main(["bench", "--only", "physics", "--json"]) == 2


def test_set_refuses_the_keys_the_bench_sets_itself(capsys):
    assert main(["bench", "--only", "model", "--robots", "9", "--set",
                 "world.n_robots=30"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["swarm-mj bench: error: --set: found 'world.n_robots=30', expected a key "
                   "other than world.n_robots, which the bench sets from --robots"]
