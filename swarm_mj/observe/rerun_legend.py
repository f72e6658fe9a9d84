"""The legend of a run's rerun recording: what each colour and mark of the top view means,
as a Markdown document (``legend``) that the default blueprint shows beside the event log.

Generated from the colours the recording uses (:func:`swarm_mj.observe.colors.viewer_rgb`),
so a new state or port colour is in it without another table.
"""

from __future__ import annotations

import swarm_mj.observe.colors as colors
from swarm_mj.observe.base import STATE_NAMES
from swarm_mj.observe.style import hex_rgb


def legend_markdown(port_names, rgb: dict) -> str:
    """Markdown: one line per mark of the top view. ``port_names`` (P,) the genome's port
    types; ``rgb`` the viewer colours by table name (``"STATE_RGB"``, ``"PORT_RGB"``,
    ``"CONNECTION_RGB"``, ``"FORCE_RGB"``, ``"IR_RGB"``)."""
    def swatch(c) -> str:
        return f"`{hex_rgb(c)}`"

    lines = ["# Legend", "", "**Robots** (discs, filled by state):", ""]
    lines += [f"- {swatch(rgb['STATE_RGB'][i])} {name}" for i, name in enumerate(STATE_NAMES)
              if i < len(rgb["STATE_RGB"])]
    lines += ["", "**Links** (thick lines, by port type):", ""]
    ports = rgb["PORT_RGB"]
    lines += [f"- {swatch(ports[i % len(ports)])} {name} link"
              for i, name in enumerate(port_names)]
    lines += ["", "**Other marks:**", "",
              f"- {swatch(rgb['CONNECTION_RGB'])} thin lines: connections (pruned Delaunay "
              "neighbours within D)",
              f"- {swatch(rgb['FORCE_RGB'])} arrows: each robot's spring force (length per "
              "newton: the observer's force_scale)",
              f"- {swatch(rgb['IR_RGB'])} short rays: IR rays that see something, from the "
              "robot's rim to the hit point",
              f"- {swatch(colors.VIEWER_WALL_RGB)} walls"]
    return "\n".join(lines) + "\n"
