"""The legend of the pictures and videos, generated from the colour tables.

Robot states come from the growth core's state-code table (``STATE_NAMES``) and
``colors.STATE_RGB``; link types from the scene's port names and ``colors.PORT_RGB``. A
state added to the table appears in every legend without a change here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import swarm_mj.observe.colors as colors
from swarm_mj.observe.base import STATE_NAMES


@dataclass(frozen=True)
class LegendEntry:
    """One line of the legend.

    Attributes:
        kind: "state" (a filled disc), "link" (a thick line) or "connection" (a thin line).
        label: the text, e.g. "recruiting", "X link".
        rgb: (3,) uint8 colour.
    """

    kind: str
    label: str
    rgb: tuple[int, int, int]


def state_entries(palette: np.ndarray | None = None) -> list[LegendEntry]:
    """One entry per robot state code, in code order, coloured from ``palette`` (default
    ``colors.STATE_RGB``); a code without a colour row is shown in the outline colour."""
    palette = colors.STATE_RGB if palette is None else palette
    out = []
    for code, name in enumerate(STATE_NAMES):
        rgb = palette[code] if code < len(palette) else colors.OUTLINE_RGB
        out.append(LegendEntry("state", str(name), tuple(int(c) for c in rgb)))
    return out


def link_entries(port_names, with_connection: bool = True) -> list[LegendEntry]:
    """One entry per port type ("X link", ...), then the neighbour connection (thin)."""
    out = [
        LegendEntry("link", f"{name} link", tuple(int(c) for c in colors.port_rgb(p)))
        for p, name in enumerate(port_names)
    ]
    if with_connection:
        rgb = tuple(int(c) for c in colors.CONNECTION_RGB)
        out.append(LegendEntry("connection", "neighbours", rgb))
    return out


def legend_entries(port_names, with_connection: bool = True) -> list[LegendEntry]:
    """Robot states, then link types (see :func:`state_entries`, :func:`link_entries`)."""
    return state_entries() + link_entries(port_names, with_connection)
