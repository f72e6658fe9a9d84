"""A plugin written outside the package (the test's temporary folder, imported by its
dotted path) runs in a sweep on the local pool and on a Dask LocalCluster (127.0.0.1);
a failing plugin is a failed trial of the sweep."""

import pytest
from conftest import experiment

import swarm_mj as sm


def _check(table, plugin_module):
    ok = table[table["point"] == 0]
    assert list(ok["status"]) == ["ok", "ok"] and list(ok["seed"]) == [0, 1]
    bad = table[table["point"] == 1]
    assert list(bad["status"]) == ["error", "error"]
    assert bad["error"].iloc[0].startswith(f"controller {plugin_module}:Bad: robot 2, tick 3: "
                                           "raised ValueError: boom")


def _grid(plugin_module):
    return {"controller.class": [f"{plugin_module}:Spinner", f"{plugin_module}:Bad"]}


def test_a_sweep_on_the_local_pool(plugin_module, tmp_path):
    exp = experiment(f"{plugin_module}:Spinner", max_time=1.0)
    table = sm.sweep(exp, seeds=[0, 1], grid=_grid(plugin_module), workers=2,
                     folder=tmp_path / "sweep")
    _check(table, plugin_module)
    serial = sm.sweep(exp, seeds=[0, 1], grid=_grid(plugin_module), workers=1,
                      folder=tmp_path / "serial")
    assert list(serial["state_hash"][:2]) == list(table["state_hash"][:2])


def test_a_sweep_on_a_dask_cluster(plugin_module, tmp_path):
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True,
                                       host="127.0.0.1", dashboard_address=None)
    try:
        exp = experiment(f"{plugin_module}:Spinner", max_time=1.0)
        table = sm.sweep(exp, seeds=[0, 1], grid=_grid(plugin_module),
                         scheduler=cluster.scheduler_address, folder=tmp_path)
        _check(table, plugin_module)
    finally:
        cluster.close()
