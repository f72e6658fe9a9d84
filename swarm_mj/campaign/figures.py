"""New matplotlib figures for the campaign report's plots (:mod:`.report`, :mod:`.scaling`):
the Agg backend (files only, no display), the house style of
:func:`swarm_mj.observe.style.apply_matplotlib_style`, a constrained layout."""

from __future__ import annotations


def new_figure(width: float = 6.4, height: float = 4.0):
    """``(pyplot, figure, axes)`` of a new figure of ``width`` x ``height`` inches with one
    axes; the caller saves it and closes it with ``pyplot.close(figure)``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swarm_mj.observe.style import apply_matplotlib_style

    apply_matplotlib_style()
    fig, ax = plt.subplots(figsize=(width, height), layout="constrained")
    return plt, fig, ax
