"""What a rerun recording says about each robot in words: a one-line label (index and
gradients) and the hover tooltip's details (state name, in/out state and gradient per port
type).
"""

from __future__ import annotations

import numpy as np

from swarm_mj.observe.base import BUSY, CLOSED, OPEN, STATE_NAMES, Frame

_PORT_STATE = {OPEN: "open", BUSY: "busy", CLOSED: "closed"}


def state_name(code: int) -> str:
    """The growth core's name of robot state ``code`` (the code itself if unknown)."""
    return STATE_NAMES[code] if 0 <= code < len(STATE_NAMES) else str(code)


def _gradient(grad: np.ndarray, i: int, p: int) -> int:
    return int(grad[i, p]) if grad.ndim == 2 and p < grad.shape[1] else -1


def robot_labels(frame: Frame, port_names: tuple[str, ...]) -> list[str]:
    """One single-line label per robot: index and, per port type, the gradient ("-" when
    undefined), e.g. ``"r3 X:2 Y:-"``. The state is the colour; the details are in
    :func:`robot_details`."""
    grad = np.asarray(frame.gradients)
    out = []
    for i in range(len(np.asarray(frame.robot_state))):
        parts = [f"r{i}"]
        for p, port in enumerate(port_names):
            g = _gradient(grad, i, p)
            parts.append(f"{port}:{g if g >= 0 else '-'}")
        out.append(" ".join(parts))
    return out


def robot_details(frame: Frame, port_names: tuple[str, ...]) -> dict[str, list[str]]:
    """Per robot, for the hover tooltip (one component = one line there): ``state`` (its
    name) and ``port_<name>`` (``"in open, out busy, gradient 0"``)."""
    ps = np.asarray(frame.port_states)
    grad = np.asarray(frame.gradients)
    states = [state_name(int(s)) for s in np.asarray(frame.robot_state)]
    out = {"state": states}
    for p, port in enumerate(port_names):
        col = []
        for i in range(len(states)):
            if ps.ndim == 3 and p < ps.shape[1]:
                pin = _PORT_STATE.get(int(ps[i, p, 0]), "?")
                pout = _PORT_STATE.get(int(ps[i, p, 1]), "?")
                col.append(f"in {pin}, out {pout}, gradient {_gradient(grad, i, p)}")
            else:
                col.append("")
        out[f"port_{port}"] = col
    return out
