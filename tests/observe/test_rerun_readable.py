"""The recording is readable in rerun's dark and light themes, labels are shown for a small
flock, and no metrics plot mixes series of different scales (read back from the .rrd)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from observe_synth import make_frames, make_scene, run_observer

from swarm_mj.observe import colors
from swarm_mj.observe.base import STATE_NAMES
from swarm_mj.observe.rerun_sink import SHOW_LABELS_MAX, RerunObserver

pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402
from rrd_rows import blueprint_views, query_matches, rows_of  # noqa: E402

#: Every entity drawn with a colour of its own: the top view's, and the metrics' curves
#: (robots take theirs from the annotation context on /world).
DRAWN = {
    "/world/arena": "LineStrips2D:colors",
    "/world/obstacles/boxes": "Boxes2D:colors",
    "/world/obstacles/cylinders": "Points2D:colors",
    "/world/robots/heading": "LineStrips2D:colors",
    "/world/connections": "LineStrips2D:colors",
    "/world/links/X": "LineStrips2D:colors",
    "/world/links/Y": "LineStrips2D:colors",
    "/world/forces": "Arrows2D:colors",
    "/world/ir": "LineStrips2D:colors",
    "/metrics/links": "SeriesLines:colors",
    "/metrics/structure_size": "SeriesLines:colors",
    "/metrics/kinetic_energy": "SeriesLines:colors",
    "/metrics/messages_sent": "SeriesLines:colors",
    "/metrics/messages_dropped": "SeriesLines:colors",
}


def unpack(rgba: int) -> tuple[int, int, int]:
    """rerun's packed 0xRRGGBBAA colour -> (r, g, b)."""
    return (rgba >> 24) & 255, (rgba >> 16) & 255, (rgba >> 8) & 255


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    scene = make_scene(10)
    frames = make_frames(scene, 12)
    path = tmp_path_factory.mktemp("rr") / "small.rrd"
    run_observer(RerunObserver("save", path, recording_id="small"), scene, frames)
    return path


def drawn_colours(path) -> dict[str, set[tuple[int, int, int]]]:
    out: dict[str, set] = {}
    for entity, column in DRAWN.items():
        rows = rows_of(path, entity)
        assert rows, f"{entity} not logged"
        out[entity] = {unpack(c) for r in rows for c in (r.get(column) or [])}
        assert out[entity], f"{entity} has no colour"
    (ctx,) = rows_of(path, "/world")
    (classes,) = ctx["AnnotationContext:context"]
    out["/world/robots"] = {unpack(c["class_description"]["info"]["color"]) for c in classes}
    assert {c["class_description"]["info"]["label"] for c in classes} == set(STATE_NAMES)
    return out


def test_every_drawn_entity_contrasts_with_both_themes(small):
    for entity, rgbs in drawn_colours(small).items():
        for rgb, (theme, bg) in itertools.product(rgbs, colors.RERUN_BACKGROUNDS.items()):
            ratio = float(colors.contrast_ratio(rgb, bg))
            assert ratio >= colors.MIN_CONTRAST, f"{entity} {rgb} on {theme}: {ratio:.2f}"


def test_contrast_measure_is_wcag():
    assert colors.contrast_ratio((0, 0, 0), (255, 255, 255)) == pytest.approx(21.0)
    assert colors.contrast_ratio((118, 118, 118), (255, 255, 255)) == pytest.approx(4.54, abs=0.01)
    # the old colours fail: black walls on the dark theme, light green on the light theme
    assert colors.contrast_ratio(colors.WALL_RGB, colors.RERUN_BACKGROUNDS["dark"]) < 1.1
    assert colors.contrast_ratio(colors.STATE_RGB[2], colors.RERUN_BACKGROUNDS["light"]) < 3


def test_any_colour_can_be_made_readable_in_both_themes():
    grid = np.array(list(itertools.product(range(0, 256, 15), repeat=3)), dtype=np.uint8)
    fixed = colors.for_both_themes(grid)
    for bg in colors.RERUN_BACKGROUNDS.values():
        assert colors.contrast_ratio(fixed, bg).min() >= colors.MIN_CONTRAST
    ok = colors.for_both_themes(colors.PORT_RGB[:2])  # already readable: unchanged
    np.testing.assert_array_equal(ok, colors.PORT_RGB[:2])


def test_labels_shown_for_a_small_flock_in_one_line(small):
    row = rows_of(small, "/world/robots")[-1]
    assert row["Points2D:show_labels"] == [True]
    labels = row["Points2D:labels"]
    assert len(labels) == 10 and all("\n" not in lab for lab in labels)
    assert labels[0].startswith("r0 X:")
    assert row["state"][0] in STATE_NAMES
    assert row["port_X"][0].startswith("in ") and "gradient" in row["port_X"][0]


def test_labels_hidden_for_a_big_flock(tmp_path):
    n = SHOW_LABELS_MAX + 1
    scene = make_scene(n)
    path = tmp_path / "big.rrd"
    run_observer(RerunObserver("save", path, recording_id="big"), scene, make_frames(scene, 3))
    row = rows_of(path, "/world/robots")[-1]
    assert row["Points2D:show_labels"] == [False] and len(row["Points2D:labels"]) == n


def metric_plots(path) -> dict[str, list[str]]:
    """Time-series view name -> the metric entities it plots (from the stored blueprint)."""
    metrics = {
        c.entity_path for c in RrdReader(path).stream() if c.entity_path.startswith("/metrics/")
    }
    return {
        name: sorted(m for m in metrics if query_matches(queries, m))
        for name, (kind, queries) in blueprint_views(path).items()
        if kind == "TimeSeries"
    }


def assert_no_plot_mixes_scales(path) -> dict[str, list[str]]:
    plots = metric_plots(path)
    shown = [m for ms in plots.values() for m in ms]
    assert len(shown) == len(set(shown)) and shown, "each metric in exactly one plot"
    for name, series in plots.items():
        spans = {}
        for m in series:
            values = np.array([r["Scalars:scalars"][0] for r in rows_of(path, m)
                               if "Scalars:scalars" in r])
            spans[m] = max(float(np.abs(values).max()), 1e-12)
        if len(spans) > 1:
            ratio = max(spans.values()) / min(spans.values())
            assert ratio <= 100.0, f"plot {name!r}: {spans} differ {ratio:.0f}x"
    return plots


def test_metrics_split_by_scale(small):
    plots = assert_no_plot_mixes_scales(small)
    assert sum(1 for ms in plots.values() if ms) >= 3
    assert plots["structure (links, robots)"] == ["/metrics/links", "/metrics/structure_size"]


def test_unknown_metric_gets_the_other_plot(tmp_path):
    import dataclasses

    scene = make_scene(4)
    frames = [
        dataclasses.replace(f, metrics={**f.metrics, "custom_count": 3.0})
        for f in make_frames(scene, 3)
    ]
    path = tmp_path / "other.rrd"
    run_observer(RerunObserver("save", path, recording_id="o"), scene, frames)
    assert metric_plots(path)["other metrics"] == ["/metrics/custom_count"]


def test_the_recording_has_a_legend_of_every_mark(small):
    """The legend names every robot state, every port type's link, the connections, the
    force arrows and the IR rays, each with the colour the recording draws it in."""
    (row,) = rows_of(small, "/legend")
    text = next(v for k, v in row.items() if k.endswith(":text"))
    text = text[0] if isinstance(text, list) else text
    for name in STATE_NAMES:
        assert name in text
    drawn = drawn_colours(small)
    for entity, words in (("/world/links/X", "X link"), ("/world/links/Y", "Y link"),
                          ("/world/forces", "spring force"), ("/world/ir", "IR rays"),
                          ("/world/connections", "connections")):
        (rgb,) = drawn[entity]
        line = next(line for line in text.splitlines() if words in line)
        assert "#{:02x}{:02x}{:02x}".format(*rgb) in line, (entity, line)
    views = blueprint_views(small)
    assert "legend" in views
