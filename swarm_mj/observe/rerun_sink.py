"""``RerunObserver``: a rerun recording of a run (rerun-sdk 0.41, current API only).

Entities (one batched call per entity per tick; timelines ``step`` and ``sim_time``):

=========================  ==================================================================
``world`` (static)         AnnotationContext: class id = robot state -> name and colour;
                           Transform3D scale (1, -1, 1): rerun's 2D views are y-down, the
                           arena is y-up, so the view matches the videos
``world/arena`` (static)   walls as one closed LineStrips2D
``world/obstacles/...``    boxes (Boxes2D) and cylinders (Points2D with radii), static
``world/robots``           Points2D: positions, radii = robot radius, ``class_ids`` = state
                           (ACCEPTING 0 / RECRUITING 1 / INTEGRATED 2, coloured by the
                           annotation context), labels with port states and gradients
``world/robots/heading``   LineStrips2D, centre to rim
``world/connections``      LineStrips2D, thin grey: the pruned Delaunay graph
``world/links``            AnyValues ``parent``, ``child``, ``port`` (the link list, to read
                           back), one row per tick
``world/links/<port>``     LineStrips2D per port type (X green, Y red, ...)
``world/forces``           Arrows2D, spring force x ``force_scale`` (m per N)
``world/ir``               LineStrips2D, the IR rays that see something (rim to hit point)
``log/events``             TextLog, all events of a tick in one ``send_columns`` call
``metrics/<name>``         Scalars: links, structure_size, kinetic_energy, messages_sent,
                           messages_dropped (and any other metric given)
``summary`` (static)       TextDocument: the run's metrics.json, at close
=========================  ==================================================================

Modes: ``save`` (an .rrd file), ``spawn`` (a local viewer, needs the ``rerun`` binary of
rerun-sdk on PATH) and ``serve`` (a gRPC server bound to 127.0.0.1 only; connect with
``rerun rerun+http://127.0.0.1:PORT/proxy``, through an SSH tunnel from another machine).
``rr.serve_grpc`` and the web viewer bind 0.0.0.0 in 0.41, so neither is used.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa

from swarm_mj.errors import RunError
from swarm_mj.observe import colors
from swarm_mj.observe.base import BUSY, CLOSED, OPEN, STATE_NAMES, Frame, SceneInfo

MODES = ("save", "spawn", "serve")
METRICS = ("links", "structure_size", "kinetic_energy", "messages_sent", "messages_dropped")
_PORT_STATE = {OPEN: "open", BUSY: "busy", CLOSED: "closed"}


def default_blueprint():
    """Top view (2D) on the left; metrics time series and the event log on the right."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(name="top view", origin="/", contents=["/world/**"]),
            rrb.Vertical(
                rrb.TimeSeriesView(name="metrics", origin="/metrics"),
                rrb.TextLogView(name="events", origin="/log"),
                row_shares=[3, 2],
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def robot_labels(frame: Frame, port_names: tuple[str, ...]) -> list[str]:
    """One label per robot: index, state, and per port type in/out state and gradient."""
    ps = np.asarray(frame.port_states)
    grad = np.asarray(frame.gradients)
    names = [STATE_NAMES[s] if 0 <= s < 3 else str(s) for s in np.asarray(frame.robot_state)]
    out = []
    for i, name in enumerate(names):
        parts = [f"r{i} {name}"]
        for p, port in enumerate(port_names):
            if ps.ndim == 3 and p < ps.shape[1]:
                pin = _PORT_STATE.get(int(ps[i, p, 0]), "?")
                pout = _PORT_STATE.get(int(ps[i, p, 1]), "?")
                g = int(grad[i, p]) if grad.ndim == 2 and p < grad.shape[1] else -1
                parts.append(f"{port}: in {pin} out {pout} g={g}")
        out.append("\n".join(parts))
    return out


class RerunObserver:
    """Logs every tick to a rerun recording.

    Args:
        mode: "save", "spawn" or "serve".
        path: the .rrd file for "save" (required there).
        grpc_port: the port for "serve" (and the viewer "spawn" starts).
        linger: in "serve" mode, keep serving after the run until Ctrl-C (so a viewer can
            still connect); the factory sets it when stdin is a terminal.
        labels: log per-robot labels (port states, gradients); "auto" = only up to 200 robots.
        force_scale: arrow length per newton of spring force, m; default one robot radius.
        recording_id: fixed id (tests, reproducible files); default a random uuid.
    """

    def __init__(
        self,
        mode: str,
        path: str | Path | None = None,
        *,
        grpc_port: int = 9876,
        linger: bool = False,
        labels: bool | str = "auto",
        force_scale: float | None = None,
        recording_id: str | None = None,
        application_id: str = "swarm_mj",
    ):
        if mode not in MODES:
            raise ValueError(f"rerun mode {mode!r}: expected one of {', '.join(MODES)}")
        if mode == "save" and path is None:
            raise ValueError("rerun mode 'save' needs a path")
        self.mode = mode
        self.path = Path(path) if path is not None else None
        self.grpc_port = int(grpc_port)
        self.linger = linger
        self.labels = labels
        self.force_scale = force_scale
        self.recording_id = recording_id
        self.application_id = application_id
        self.rec = None
        self.url: str | None = None

    # ------------------------------------------------------------------ start
    def start(self, scene: SceneInfo) -> None:
        import rerun as rr

        self.rr = rr
        self.scene = scene
        self.port_names = tuple(scene.port_names)
        if self.force_scale is None:
            self.force_scale = scene.robot_radius
        self._labels = self.labels if self.labels != "auto" else scene.n_robots <= 200
        rec = rr.RecordingStream(self.application_id, recording_id=self.recording_id)
        bp = default_blueprint()
        try:
            if self.mode == "save":
                self.path.parent.mkdir(parents=True, exist_ok=True)
                rec.save(self.path, default_blueprint=bp)
            elif self.mode == "spawn":
                rec.spawn(port=self.grpc_port, default_blueprint=bp)
            else:
                rec.set_sinks(rr.GrpcServerSink(bind_ip="127.0.0.1", port=self.grpc_port))
                rec.send_blueprint(bp, make_active=True, make_default=True)
                self.url = f"rerun+http://127.0.0.1:{self.grpc_port}/proxy"
                print(f"rerun: serving on {self.url} (loopback only)", file=sys.stderr)
        except Exception as err:  # viewer binary missing, port taken, unwritable file
            raise RunError(f"--rerun {self.mode}: {type(err).__name__}: {err}") from err
        self.rec = rec
        self._log_static(scene)

    def _log_static(self, scene: SceneInfo) -> None:
        rr, rec = self.rr, self.rec
        rec.log(
            "world",
            rr.AnnotationContext(
                [(i, STATE_NAMES[i], tuple(int(c) for c in colors.STATE_RGB[i])) for i in range(3)]
            ),
            rr.Transform3D(scale=[1.0, -1.0, 1.0]),
            static=True,
        )
        hx, hy = (float(v) / 2.0 for v in scene.arena_size)
        walls = [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy]]
        rec.log(
            "world/arena",
            rr.LineStrips2D([walls], colors=[colors.WALL_RGB], radii=rr.Radius.ui_points(2.0)),
            static=True,
        )
        boxes = [o for o in scene.obstacles if o.get("kind") == "box"]
        cyls = [o for o in scene.obstacles if o.get("kind") != "box"]
        if boxes:
            rec.log(
                "world/obstacles/boxes",
                rr.Boxes2D(
                    centers=[o["pos"][:2] for o in boxes],
                    half_sizes=[np.broadcast_to(o["size"], (2,))[:2] for o in boxes],
                    colors=[colors.OBSTACLE_RGB],
                ),
                static=True,
            )
        if cyls:
            rec.log(
                "world/obstacles/cylinders",
                rr.Points2D(
                    [o["pos"][:2] for o in cyls],
                    radii=[float(np.ravel(o["size"])[0]) for o in cyls],
                    colors=[colors.OBSTACLE_RGB],
                ),
                static=True,
            )
        info = {
            "n_robots": scene.n_robots,
            "robot_radius": scene.robot_radius,
            "arena_size": list(scene.arena_size),
            "port_names": list(scene.port_names),
            "control_period": scene.control_period,
            "seed_robot": scene.seed_robot,
        }
        rec.log("scene", rr.TextDocument(json.dumps(info, indent=2)), static=True)

    # ----------------------------------------------------------------- record
    def record(self, frame: Frame) -> None:
        rr, rec = self.rr, self.rec
        rec.set_time("step", sequence=int(frame.step))
        rec.set_time("sim_time", duration=float(frame.sim_time))
        r = self.scene.robot_radius
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        xy = poses[:, :2]
        state = np.asarray(frame.robot_state, dtype=np.uint16)
        rec.log(
            "world/robots",
            rr.Points2D(
                xy,
                radii=r,
                class_ids=state,
                labels=robot_labels(frame, self.port_names) if self._labels else None,
                show_labels=False,
            ),
        )
        heading = np.stack(
            [xy, xy + r * np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=1)], axis=1
        )
        rec.log(
            "world/robots/heading",
            rr.LineStrips2D(heading, colors=[colors.HEADING_RGB], radii=0.08 * r),
        )
        e = np.asarray(frame.connections, dtype=np.int64).reshape(-1, 2)
        rec.log(
            "world/connections",
            rr.LineStrips2D(
                np.stack([xy[e[:, 0]], xy[e[:, 1]]], axis=1),
                colors=[colors.CONNECTION_RGB],
                radii=rr.Radius.ui_points(1.0),
            ),
        )
        links = np.asarray(frame.links, dtype=np.int64).reshape(-1, 3)
        rec.log(
            "world/links",
            rr.AnyValues(  # pyarrow arrays: rerun drops empty numpy batches
                parent=pa.array(links[:, 0], pa.int64()),
                child=pa.array(links[:, 1], pa.int64()),
                port=pa.array(links[:, 2], pa.int64()),
            ),
        )
        for p, name in enumerate(self.port_names):
            sel = links[links[:, 2] == p]
            rec.log(
                f"world/links/{name}",
                rr.LineStrips2D(
                    np.stack([xy[sel[:, 0]], xy[sel[:, 1]]], axis=1),
                    colors=[colors.port_rgb(p)],
                    radii=0.2 * r,
                ),
            )
        forces = np.asarray(frame.forces, dtype=np.float64).reshape(-1, 2)
        rec.log(
            "world/forces",
            rr.Arrows2D(
                origins=xy,
                vectors=forces * self.force_scale,
                colors=[colors.FORCE_RGB],
                radii=0.05 * r,
            ),
        )
        self._log_ir(frame, xy, poses[:, 2])
        if frame.events:
            n = len(frame.events)
            rec.send_columns(
                "log/events",
                indexes=[
                    rr.TimeColumn("step", sequence=[int(frame.step)] * n),
                    rr.TimeColumn("sim_time", duration=[float(frame.sim_time)] * n),
                ],
                columns=rr.TextLog.columns(text=list(frame.events), level=["INFO"] * n),
            )
        for name, value in frame.metrics.items():
            rec.log(f"metrics/{name}", rr.Scalars(float(value)))

    def _log_ir(self, frame: Frame, xy: np.ndarray, yaw: np.ndarray) -> None:
        angles = self.scene.ir_angles
        ir = np.asarray(frame.ir, dtype=np.float64)
        if angles is None or ir.size == 0:
            return
        angles = np.asarray(angles, dtype=np.float64)
        ir = ir.reshape(len(xy), len(angles))
        seen = (ir >= 0) & (ir < self.scene.ir_range * 0.999)
        i, k = np.nonzero(seen)
        a = yaw[i] + angles[k]
        d = np.stack([np.cos(a), np.sin(a)], axis=1)
        start = xy[i] + self.scene.robot_radius * d
        end = start + ir[i, k][:, None] * d
        self.rec.log(
            "world/ir",
            self.rr.LineStrips2D(
                np.stack([start, end], axis=1),
                colors=[colors.IR_RGB],
                radii=self.rr.Radius.ui_points(1.0),
            ),
        )

    # ------------------------------------------------------------------ close
    def close(self, summary: dict) -> None:
        if self.rec is None:
            return
        rr, rec = self.rr, self.rec
        rec.log("summary", rr.TextDocument(json.dumps(summary, indent=2, default=str)), static=True)
        rec.flush()
        if self.mode == "serve" and self.linger:
            print(f"rerun: run done, still serving on {self.url}; Ctrl-C to stop", file=sys.stderr)
            try:
                while True:
                    time.sleep(1.0)
            except KeyboardInterrupt:
                pass
        rec.disconnect()
        self.rec = None
