"""The default layout of a run's rerun recording (its blueprint): the top view, the
metrics plots (one per scale), the event log and the legend.

Sent by :class:`~swarm_mj.observe.rerun_sink.RerunObserver` with the first frame, once the
names of the run's metrics are known.
"""

from __future__ import annotations

#: The metrics a run logs by default (the blueprint of a recording without frames).
METRICS = ("links", "structure_size", "kinetic_energy", "messages_sent", "messages_dropped")
#: The metrics plots of the default blueprint: (title, metric names). Series in one plot
#: share a scale (links and structure size are both at most N; the cumulative message counts
#: reach thousands, the kinetic energy is of order 1e-4 J), so none is flattened by another.
#: Metrics not named here are plotted together in "other metrics".
METRIC_VIEWS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("structure (links, robots)", ("links", "structure_size")),
    ("robots done (local stop)", ("robots_done",)),
    ("link crossings", ("link_crossings",)),
    ("body extension (0-1)", ("body_extension",)),
    ("kinetic energy (J)", ("kinetic_energy",)),
    ("messages sent (cumulative)", ("messages_sent",)),
    ("messages dropped (cumulative)", ("messages_dropped",)),
)


def default_blueprint(metric_names=None):
    """Top view (2D) on the left; on the right one time series per scale (METRIC_VIEWS,
    stacked) above the event log; the time panel follows the latest data (a finished
    recording opens at its end). ``metric_names``: the metrics the run logs (default the
    METRICS); those of no METRIC_VIEWS entry share an "other metrics" plot, which exists
    only when there are some."""
    import rerun.blueprint as rrb

    names_logged = list(METRICS if metric_names is None else metric_names)
    known = [name for _, names in METRIC_VIEWS for name in names]
    plots = [
        rrb.TimeSeriesView(name=title, origin="/metrics", contents=[f"/metrics/{n}" for n in names])
        for title, names in METRIC_VIEWS
        if set(names) & set(names_logged)
    ]
    if set(names_logged) - set(known):
        plots.append(
            rrb.TimeSeriesView(
                name="other metrics",
                origin="/metrics",
                contents=["+ /metrics/**"] + [f"- /metrics/{n}" for n in known],
            )
        )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(name="top view", origin="/", contents=["/world/**"]),
            rrb.Vertical(
                rrb.Vertical(*plots),
                rrb.Horizontal(rrb.TextLogView(name="events", origin="/log"),
                               rrb.TextDocumentView(name="legend", origin="/legend"),
                               column_shares=[3, 2]),
                row_shares=[4, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline="sim_time", play_state="following", state="collapsed"),
        collapse_panels=True,
    )
