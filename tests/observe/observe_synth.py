"""Synthetic runs for the observer tests: a chain growing through a small flock."""

from __future__ import annotations

import numpy as np

from swarm_mj.observe.base import (
    ACCEPTING,
    BUSY,
    CLOSED,
    INTEGRATED,
    OPEN,
    RECRUITING,
    Frame,
    SceneInfo,
)

IR_ANGLES = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)


def make_scene(n: int = 10, world=None, arena: float | None = None) -> SceneInfo:
    side = arena if arena is not None else max(2.0, 0.6 * np.sqrt(n))
    return SceneInfo(
        n_robots=n,
        robot_radius=0.05,
        arena_size=(side, side * 0.8),
        obstacles=[
            {"kind": "box", "pos": (0.6 * side / 2, 0.0), "size": (0.05, 0.2)},
            {"kind": "cylinder", "pos": (-0.6 * side / 2, 0.2), "size": 0.08},
        ],
        port_names=("X", "Y"),
        control_period=0.1,
        seed_robot=0,
        ir_angles=IR_ANGLES,
        ir_range=0.05,
        world=world,
    )


def make_frames(scene: SceneInfo, steps: int = 30, seed: int = 0) -> list[Frame]:
    """``steps`` ticks; links appear along the way: X chain 0-1-2-3, Y legs 1-4, 3-5."""
    n = scene.n_robots
    rng = np.random.default_rng(seed)
    w, h = scene.arena_size
    home = np.stack(
        [rng.uniform(-0.35 * w, 0.35 * w, n), rng.uniform(-0.35 * h, 0.35 * h, n)], axis=1
    )
    # robots 0..5 take a branched shape spaced 0.18 m apart
    shape = np.array([[0, 0], [0.18, 0], [0.36, 0], [0.54, 0], [0.18, 0.18], [0.54, 0.18]])
    k = min(6, n)
    home[:k] = shape[:k] - [0.27, 0.05]
    schedule = [(0, 1, 0), (1, 2, 0), (1, 4, 1), (2, 3, 0), (3, 5, 1)]
    schedule = [s for s in schedule if s[1] < n]
    frames = []
    for t in range(steps):
        poses = np.zeros((n, 3))
        poses[:, :2] = home + 0.01 * np.sin(0.2 * t + np.arange(n))[:, None]
        poses[:, 2] = 0.1 * t + np.arange(n)
        made = schedule[: min(len(schedule), t // 4)]
        links = np.array(made, dtype=np.int64).reshape(-1, 3)
        state = np.full(n, ACCEPTING, dtype=np.int8)
        in_structure = {0} | {c for _, c, _ in made}
        for i in in_structure:
            state[i] = RECRUITING
        for i in in_structure:
            if i in {p for p, _, _ in made}:
                state[i] = INTEGRATED
        ports = np.full((n, 2, 2), CLOSED, dtype=np.int8)
        ports[:, :, 0] = OPEN
        for p, c, port in made:
            ports[p, port, 1] = BUSY
            ports[c, port, 0] = BUSY
        grads = np.full((n, 2), -1, dtype=np.int64)
        grads[0, 0] = 0
        for p, c, port in made:
            grads[c, port] = grads[p, port] + 1
        d = np.linalg.norm(poses[:, None, :2] - poses[None, :, :2], axis=2)
        i, j = np.nonzero(np.triu(d < 0.3, 1))
        ir = np.full((n, 8), scene.ir_range)
        ir[: n // 2, 0] = 0.02
        new = schedule[len(made) - 1] if made and t % 4 == 0 else None
        events = [f"link {new[1]} <- {new[0]} on {scene.port_names[new[2]]}"] if new else []
        if t == 5:
            events.append("port opened")
        frames.append(
            Frame(
                step=t,
                sim_time=(t + 1) * scene.control_period,
                poses=poses,
                connections=np.stack([i, j], axis=1),
                links=links,
                robot_state=state,
                port_states=ports,
                gradients=grads,
                forces=rng.normal(0.0, 0.1, (n, 2)),
                ir=ir,
                events=events,
                metrics={
                    "links": float(len(links)),
                    "structure_size": float(len(in_structure)),
                    "kinetic_energy": float(0.01 / (t + 1)),
                    "messages_sent": float(3 * t),
                    "messages_dropped": float(t // 5),
                },
            )
        )
    return frames


def summary_of(frames: list[Frame], port_names=("X", "Y")) -> dict:
    """A metrics.json-like summary (links name their port type, as the run loop writes)."""
    last = frames[-1]
    return {
        "n_robots": len(last.poses),
        "links": [
            {"parent": int(p), "child": int(c), "port": port_names[int(k)]}
            for p, c, k in last.links
        ],
        "phenotype": "test",
        "completed": True,
    }


def run_observer(obs, scene, frames):
    obs.start(scene)
    for f in frames:
        obs.record(f)
    obs.close(summary_of(frames))
    return obs


class TinyWorld:
    """A stand-in for ``swarm_mj.world.World``: N mocap discs, walls, a "top" camera."""

    def __init__(self, scene: SceneInfo):
        import mujoco

        w, h = scene.arena_size
        r = scene.robot_radius
        bodies = "".join(
            f'<body name="r{i}" mocap="true" pos="0 0 {r}">'
            f'<geom type="cylinder" size="{r} {r / 2}" rgba=".3 .3 .3 1"/></body>'
            for i in range(scene.n_robots)
        )
        walls = (
            f'<geom type="box" size="{w / 2} .01 .05" pos="0 {h / 2} .05"/>'
            f'<geom type="box" size="{w / 2} .01 .05" pos="0 {-h / 2} .05"/>'
            f'<geom type="box" size=".01 {h / 2} .05" pos="{w / 2} 0 .05"/>'
            f'<geom type="box" size=".01 {h / 2} .05" pos="{-w / 2} 0 .05"/>'
        )
        xml = (
            '<mujoco><visual><global offwidth="800" offheight="800"/></visual><worldbody>'
            '<light pos="0 0 5" dir="0 0 -1" directional="true"/>'
            f'<camera name="top" pos="0 0 {1.2 * max(w, h)}" xyaxes="1 0 0 0 1 0"/>'
            f'<geom type="plane" size="{w} {h} .1" rgba=".9 .9 .9 1"/>{walls}{bodies}'
            "</worldbody></mujoco>"
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self._mujoco = mujoco

    def visual(self):
        """(model, data) to draw, as ``World.visual``."""
        return self.model, self.data

    def set_poses(self, poses: np.ndarray) -> None:
        self.data.mocap_pos[:, :2] = poses[:, :2]
        yaw = poses[:, 2]
        self.data.mocap_quat[:] = np.stack(
            [np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)], axis=1
        )
        self._mujoco.mj_forward(self.model, self.data)
