"""The project's plot style: one palette and one matplotlib look for every figure
(``final.png``, the sweep reports' plots).

    from swarm_mj.observe.style import apply_matplotlib_style, SERIES
    apply_matplotlib_style()            # global rcParams, e.g. in a report script
    with style_context(): ...           # or only inside a block (leaves rcParams as they were)

The robot-state and link colours are those of :mod:`swarm_mj.observe.colors` (the paper's
code); ``SERIES`` is the Okabe-Ito colour-blind-safe cycle for curves and bars.
"""

from __future__ import annotations

import contextlib

import swarm_mj.observe.colors as colors


def hex_rgb(rgb) -> str:
    """(3,) 0-255 -> ``"#rrggbb"``."""
    return "#" + "".join(f"{int(c):02x}" for c in list(rgb)[:3])


#: Curves and bars, in order (Okabe & Ito 2008; distinguishable with colour-blindness).
SERIES = ("#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000",
          "#f0e442")
TEXT = "#222222"
MUTED = "#666666"
GRID = "#dddddd"
BACKGROUND = hex_rgb(colors.BACKGROUND_RGB)


def state_colours() -> list[str]:
    """Hex fill per robot state code (``colors.STATE_RGB``)."""
    return [hex_rgb(c) for c in colors.STATE_RGB]


def port_colours() -> list[str]:
    """Hex link colour per port index (``colors.PORT_RGB``)."""
    return [hex_rgb(c) for c in colors.PORT_RGB]


def matplotlib_rc(dpi: float = 150.0) -> dict:
    """The rcParams of the style: DejaVu Sans (bundled with matplotlib), 10-12 pt text,
    the SERIES cycle, a light grid under the data, no top/right spines, white background,
    ``dpi`` for figures and saved files, tight bounding boxes."""
    from cycler import cycler

    return {
        "font.family": "DejaVu Sans",
        "font.size": 11.0,
        "axes.titlesize": 12.0,
        "axes.titleweight": "bold",
        "axes.labelsize": 11.0,
        "xtick.labelsize": 10.0,
        "ytick.labelsize": 10.0,
        "legend.fontsize": 10.0,
        "legend.frameon": False,
        "figure.titlesize": 13.0,
        "figure.titleweight": "bold",
        "text.color": TEXT,
        "axes.labelcolor": TEXT,
        "axes.edgecolor": MUTED,
        "xtick.color": MUTED,
        "ytick.color": MUTED,
        "axes.prop_cycle": cycler(color=list(SERIES)),
        "axes.grid": True,
        "axes.axisbelow": True,
        "grid.color": GRID,
        "grid.linewidth": 0.6,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "lines.linewidth": 1.8,
        "lines.markersize": 5.0,
        "figure.facecolor": BACKGROUND,
        "axes.facecolor": BACKGROUND,
        "savefig.facecolor": BACKGROUND,
        "figure.dpi": float(dpi),
        "savefig.dpi": float(dpi),
        "savefig.bbox": "tight",
        "image.cmap": "viridis",
    }


def apply_matplotlib_style(dpi: float = 150.0) -> dict:
    """Set the style in matplotlib's global rcParams (see :func:`matplotlib_rc`); returns
    the values set. Backend-neutral: it does not choose a backend."""
    import matplotlib

    rc = matplotlib_rc(dpi)
    matplotlib.rcParams.update(rc)
    return rc


@contextlib.contextmanager
def style_context(dpi: float = 150.0):
    """The style inside a ``with`` block only (``matplotlib.rc_context``)."""
    import matplotlib

    with matplotlib.rc_context(matplotlib_rc(dpi)):
        yield
