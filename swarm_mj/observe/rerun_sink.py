"""``RerunObserver``: a rerun recording of a run (rerun-sdk 0.41, current API only).

Entities (one batched call per entity per tick; timelines ``step`` and ``sim_time``):

=========================  ==================================================================
``world`` (static)         AnnotationContext: class id = robot state -> name and colour;
                           Transform3D scale (1, -1, 1): rerun's 2D views are y-down, the
                           arena is y-up, so the view matches the videos
``world/arena`` (static)   walls as one closed LineStrips2D
``world/obstacles/...``    boxes (Boxes2D) and cylinders (Points2D with radii), static
``world/robots``           Points2D: positions, radii = robot radius, ``class_ids`` = state
                           (the growth core's state codes, coloured by the annotation
                           context), one-line labels (index and gradient per port type,
                           shown for up to SHOW_LABELS_MAX robots), and per robot AnyValues
                           ``state`` and ``port_<name>`` (in/out state, gradient): one row
                           each in the hover tooltip
``world/robots/heading``   LineStrips2D, a nose from the rim outwards (half a radius)
``world/connections``      LineStrips2D, thin grey: the pruned Delaunay graph
``world/links``            AnyValues ``parent``, ``child``, ``port`` (the link list, to read
                           back), one row per tick
``world/links/<port>``     LineStrips2D per port type (X blue, Y vermillion, ...)
``world/forces``           Arrows2D, spring force x ``force_scale`` (m per N)
``world/ir``               LineStrips2D, the IR rays that see something (rim to hit point)
``log/events``             TextLog, all events of a tick in one ``send_columns`` call
``metrics/<name>``         Scalars: links, structure_size, kinetic_energy, messages_sent,
                           messages_dropped (and any other metric given); the blueprint
                           (:mod:`.rerun_blueprint`) plots them in METRIC_VIEWS, one plot
                           per scale
``legend`` (static)        TextDocument (Markdown): what each colour and mark means
``summary`` (static)       TextDocument: the run's metrics.json, at close
=========================  ==================================================================

Modes: ``save`` (an .rrd file), ``spawn`` (a local viewer, needs the ``rerun`` binary of
rerun-sdk on PATH) and ``serve`` (a gRPC server bound to 127.0.0.1 only; connect with
``rerun rerun+http://127.0.0.1:PORT/proxy``, through an SSH tunnel from another machine).
``rr.serve_grpc`` and the web viewer bind 0.0.0.0 in 0.41, so neither is used.

The robots' labels and tooltip details are made by :mod:`.robot_labels`.

Colours: :func:`swarm_mj.observe.colors.viewer_rgb`, contrast ratio >= 3 on the dark and
the light theme's background.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa

import swarm_mj.observe.colors as colors
import swarm_mj.observe.move_layer as move_layer
from swarm_mj.errors import RunError
from swarm_mj.observe.base import STATE_NAMES, Frame, SceneInfo
from swarm_mj.observe.rerun_blueprint import default_blueprint
from swarm_mj.observe.rerun_legend import legend_markdown
from swarm_mj.observe.robot_labels import robot_details, robot_labels

MODES = ("save", "spawn", "serve")

#: rerun's 2D draw order: points (robots) are drawn at 30, lines at 20 by default; links go
#: on top of the robots they join.
LINK_DRAW_ORDER = 35.0
#: Labels are drawn next to the robots (not only in the tooltip) up to this many robots.
SHOW_LABELS_MAX = 40


class RerunObserver:
    """Logs every tick to a rerun recording.

    Args:
        mode: "save", "spawn" or "serve".
        path: the .rrd file for "save" (required there).
        grpc_port: the port for "serve" (and the viewer "spawn" starts).
        linger: in "serve" mode, keep serving after the run until Ctrl-C (so a viewer can
            still connect); the factory sets it when stdin is a terminal.
        labels: log per-robot labels and tooltip details (port states, gradients); "auto" =
            only up to 200 robots.
        show_labels: draw the labels next to the robots (else only on hover); "auto" = up to
            SHOW_LABELS_MAX robots. The viewer can toggle it per entity.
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
        show_labels: bool | str = "auto",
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
        self.show_labels = show_labels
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
        show = self.show_labels
        self._show_labels = bool(show if show != "auto" else scene.n_robots <= SHOW_LABELS_MAX)
        self._rgb = {
            name: colors.viewer_rgb(name)
            for name in ("STATE_RGB", "PORT_RGB", "CONNECTION_RGB", "OBSTACLE_RGB", "FORCE_RGB",
                         "IR_RGB")
        }
        rec = rr.RecordingStream(self.application_id, recording_id=self.recording_id)
        try:
            if self.mode == "save":
                self.path.parent.mkdir(parents=True, exist_ok=True)
                rec.save(self.path)
            elif self.mode == "spawn":
                rec.spawn(port=self.grpc_port)
            else:
                rec.set_sinks(rr.GrpcServerSink(bind_ip="127.0.0.1", port=self.grpc_port))
                self.url = f"rerun+http://127.0.0.1:{self.grpc_port}/proxy"
                print(f"rerun: serving on {self.url} (loopback only)", file=sys.stderr)
        except Exception as err:  # viewer binary missing, port taken, unwritable file
            raise RunError(f"--rerun {self.mode}: {type(err).__name__}: {err}") from err
        self.rec = rec
        self._blueprint_sent = False
        self._series_styled: set[str] = set()
        from swarm_mj.observe.style import SERIES

        self._series_rgb = colors.for_both_themes(
            np.array([[int(h[i : i + 2], 16) for i in (1, 3, 5)] for h in SERIES])
        )
        self._log_static(scene)

    def _log_static(self, scene: SceneInfo) -> None:
        rr, rec = self.rr, self.rec
        state_rgb = self._rgb["STATE_RGB"]
        rec.log(
            "world",
            rr.AnnotationContext(
                [
                    (i, STATE_NAMES[i], tuple(int(c) for c in state_rgb[i]))
                    for i in range(min(len(STATE_NAMES), len(state_rgb)))
                ]
            ),
            rr.Transform3D(scale=[1.0, -1.0, 1.0]),
            static=True,
        )
        hx, hy = (float(v) / 2.0 for v in scene.arena_size)
        walls = [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy]]
        rec.log(
            "world/arena",
            rr.LineStrips2D(
                [walls], colors=[colors.VIEWER_WALL_RGB], radii=rr.Radius.ui_points(2.0)
            ),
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
                    colors=[self._rgb["OBSTACLE_RGB"]],
                ),
                static=True,
            )
        if cyls:
            rec.log(
                "world/obstacles/cylinders",
                rr.Points2D(
                    [o["pos"][:2] for o in cyls],
                    radii=[float(np.ravel(o["size"])[0]) for o in cyls],
                    colors=[self._rgb["OBSTACLE_RGB"]],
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
        rec.log("legend", rr.TextDocument(legend_markdown(scene.port_names, self._rgb),
                                          media_type=rr.MediaType.MARKDOWN), static=True)
        move_layer.log_rerun(rr, rec, scene, None, static=True)  # goal zones

    # ----------------------------------------------------------------- record
    def record(self, frame: Frame) -> None:
        rr, rec = self.rr, self.rec
        if not self._blueprint_sent:  # now the metric names are known
            rec.send_blueprint(default_blueprint(frame.metrics), make_active=True,
                               make_default=True)
            self._blueprint_sent = True
        rec.set_time("step", sequence=int(frame.step))
        rec.set_time("sim_time", duration=float(frame.sim_time))
        r = self.scene.robot_radius
        poses = np.asarray(frame.poses, dtype=np.float64).reshape(-1, 3)
        xy = poses[:, :2]
        state = np.asarray(frame.robot_state, dtype=np.uint16)
        if self._labels:
            rec.log(
                "world/robots",
                rr.Points2D(
                    xy,
                    radii=r,
                    class_ids=state,
                    labels=robot_labels(frame, self.port_names),
                    show_labels=self._show_labels,
                ),
                rr.AnyValues(**robot_details(frame, self.port_names)),
            )
        else:
            rec.log("world/robots", rr.Points2D(xy, radii=r, class_ids=state))
        if frame.roles is not None or frame.objects is not None:
            move_layer.log_rerun(rr, rec, self.scene, frame, static=False)  # roles, objects
        direction = np.stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])], axis=1)
        heading = np.stack([xy + r * direction, xy + 1.5 * r * direction], axis=1)
        rec.log(
            "world/robots/heading",
            rr.LineStrips2D(heading, colors=[colors.VIEWER_HEADING_RGB], radii=0.12 * r),
        )
        e = np.asarray(frame.connections, dtype=np.int64).reshape(-1, 2)
        rec.log(
            "world/connections",
            rr.LineStrips2D(
                np.stack([xy[e[:, 0]], xy[e[:, 1]]], axis=1),
                colors=[self._rgb["CONNECTION_RGB"]],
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
                    colors=[self._rgb["PORT_RGB"][p % len(self._rgb["PORT_RGB"])]],
                    radii=0.2 * r,
                    draw_order=LINK_DRAW_ORDER,
                ),
            )
        forces = np.asarray(frame.forces, dtype=np.float64).reshape(-1, 2)
        rec.log(
            "world/forces",
            rr.Arrows2D(
                origins=xy,
                vectors=forces * self.force_scale,
                colors=[self._rgb["FORCE_RGB"]],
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
            if name not in self._series_styled:  # a colour that reads on both themes
                k = len(self._series_styled)
                rec.log(f"metrics/{name}", rr.SeriesLines(colors=[self._series_rgb[k % 8]],
                                                          names=[name], widths=[2.0]),
                        static=True)
                self._series_styled.add(name)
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
                colors=[self._rgb["IR_RGB"]],
                radii=self.rr.Radius.ui_points(1.0),
            ),
        )

    # ------------------------------------------------------------------ close
    def close(self, summary: dict) -> None:
        if self.rec is None:
            return
        rr, rec = self.rr, self.rec
        if not self._blueprint_sent:
            rec.send_blueprint(default_blueprint(), make_active=True, make_default=True)
            self._blueprint_sent = True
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
