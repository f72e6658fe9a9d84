"""The rerun recording, read back with rerun's own reader (rerun.chunk.RrdReader)."""

from __future__ import annotations

import socket

import numpy as np
import pytest
from observe_synth import make_scene, run_observer, summary_of

from swarm_mj.observe.base import STATE_NAMES
from swarm_mj.observe.rerun_sink import RerunObserver
from swarm_mj.observe.robot_labels import robot_details, robot_labels

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402
from rrd_rows import rows_of  # noqa: E402


def last_row(path, entity: str) -> dict:
    rows = rows_of(path, entity)
    assert rows, f"no rows for {entity}"
    return rows[-1]


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    from observe_synth import make_frames

    scene = make_scene(10)
    frames = make_frames(scene, 30)
    path = tmp_path_factory.mktemp("rr") / "out" / "rec.rrd"
    run_observer(RerunObserver("save", path, recording_id="test"), scene, frames)
    return path, scene, frames


def test_links_at_last_step_match_summary(recording):
    path, scene, frames = recording
    row = last_row(path, "/world/links")
    assert row["step"] == frames[-1].step
    got = sorted(zip(row["parent"], row["child"], row["port"], strict=True))
    index = {name: k for k, name in enumerate(scene.port_names)}
    want = sorted((d["parent"], d["child"], index[d["port"]]) for d in summary_of(frames)["links"])
    assert got == want and len(got) == 5


def test_robot_states_at_last_step(recording):
    path, _, frames = recording
    row = last_row(path, "/world/robots")
    assert row["step"] == frames[-1].step
    assert row["Points2D:class_ids"] == frames[-1].robot_state.tolist()
    np.testing.assert_allclose(
        np.array(row["Points2D:positions"]), frames[-1].poses[:, :2], rtol=1e-6
    )
    assert row["Points2D:labels"][0] == "r0 X:0 Y:-"
    assert row["port_X"][0] == "in open, out busy, gradient 0"


def test_link_strips_per_port_type(recording):
    path, _, frames = recording
    last = frames[-1]
    for p, name in enumerate(("X", "Y")):
        strips = last_row(path, f"/world/links/{name}")["LineStrips2D:strips"]
        assert len(strips) == int((last.links[:, 2] == p).sum())


def test_early_step_has_no_links_logged_as_empty(recording):
    path, _, _ = recording
    first = rows_of(path, "/world/links")[0]
    assert first["step"] == 0 and first["parent"] == []


def test_metrics_events_static_and_blueprint(recording):
    path, _, frames = recording
    for name in ("links", "structure_size", "kinetic_energy", "messages_sent", "messages_dropped"):
        rows = [r for r in rows_of(path, f"/metrics/{name}") if "Scalars:scalars" in r]
        assert len(rows) == len(frames)
        assert rows[-1]["Scalars:scalars"] == [frames[-1].metrics[name]]
    texts = [t for r in rows_of(path, "/log/events") for t in r["TextLog:text"]]
    assert texts == [e for f in frames for e in f.events]
    assert "port opened" in texts
    arena = RrdReader(path)
    static = {c.entity_path for c in arena.stream() if c.is_static}
    assert {"/world", "/world/arena", "/world/obstacles/boxes", "/summary"} <= static
    assert len(arena.blueprints()) == 1
    assert len(rows_of(path, "/world/forces")) == len(frames)
    ir = last_row(path, "/world/ir")["LineStrips2D:strips"]
    assert len(ir) == 5  # robots 0..4 see something on sensor 0


def test_tooltip_details_name_states():
    scene = make_scene(4)
    from observe_synth import make_frames

    frame = make_frames(scene, 12)[-1]
    details = robot_details(frame, scene.port_names)
    assert details["state"] == [STATE_NAMES[s] for s in frame.robot_state]
    assert [lab.split()[0] for lab in robot_labels(frame, scene.port_names)] == [
        f"r{i}" for i in range(4)
    ]


def test_bad_mode_and_missing_path():
    with pytest.raises(ValueError):
        RerunObserver("stream")
    with pytest.raises(ValueError):
        RerunObserver("save")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _listening(port: int) -> set[str]:
    """Local addresses listening on ``port`` (IPv4, from /proc/net/tcp)."""
    out = set()
    for line in open("/proc/net/tcp").read().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        addr, p = local.split(":")
        if int(p, 16) == port and state == "0A":
            out.add(".".join(str(int(addr[i : i + 2], 16)) for i in (6, 4, 2, 0)))
    return out


@pytest.mark.skipif(not __import__("os").path.exists("/proc/net/tcp"), reason="needs Linux")
def test_serve_binds_loopback_only(scene, frames):
    port = _free_port()
    obs = RerunObserver("serve", grpc_port=port)
    obs.start(scene)
    try:
        obs.record(frames[0])
        assert _listening(port) == {"127.0.0.1"}
        assert obs.url == f"rerun+http://127.0.0.1:{port}/proxy"
    finally:
        obs.close(summary_of(frames[:1]))
