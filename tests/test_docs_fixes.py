"""What a new user hit while following the docs (issue 27, section 5), each fixed and held
here: rerun's Composite advice, MuJoCo's viewer framing, the run summary's real-time factor,
the report's counts and axis label."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_mj.campaign.report import count
from swarm_mj.commands import view
from swarm_mj.commands.run import real_time_factor, summary_lines

ROOT = Path(__file__).resolve().parents[1]

#: What rerun 0.41 prints on every start under Xvfb, failing or not (wgpu's surface notice).
ROUTINE_LINE = ("[2026-12-22T10:00:00Z WARN  egui_wgpu] Surface does not support "
                "CompositeAlphaMode::PreMultiplied; using CompositeAlphaMode::Opaque")


def test_routine_composite_alpha_warning_is_not_called_missing_composite():
    log = ROUTINE_LINE + "\nError: failed to open the recording: no such file\n"
    line = view.rerun_failure(3, log)
    assert "Composite" not in line.replace(ROUTINE_LINE, "")
    assert line == "rerun exited with code 3: Error: failed to open the recording: no such file"


def test_a_real_composite_failure_gets_the_xvfb_advice():
    log = ROUTINE_LINE + "\nError: X11 error: the X server's Composite extension refused\n"
    line = view.rerun_failure(1, log)
    assert "-extension Composite" in line and "code 1" in line


def test_gl_fallback_still_gets_the_vulkan_advice():
    log = ROUTINE_LINE + "\nError: Adapter does not support texture format R32Float\n"
    assert "mesa-vulkan-drivers" in view.rerun_failure(1, log)


def test_only_routine_lines_say_so():
    assert view.rerun_failure(1, ROUTINE_LINE + "\n") == "rerun exited with code 1: (no message)"


@pytest.mark.parametrize("arena", [(1.70, 1.80), (3.0, 3.0), (8.0, 2.0), (40.0, 40.0)])
def test_mujoco_viewer_frames_the_whole_arena(arena):
    """Seen from the camera (nearly straight down), the arena's corners lie inside the view,
    and the arena fills most of it (not 310 px of a window beside two panels)."""
    fovy = 45.0
    lookat, distance, elevation, azimuth = view.arena_camera(arena, fovy)
    assert lookat == (0.0, 0.0, 0.0) and -90.0 <= elevation <= -80.0 and azimuth == 90.0
    half_h = distance * math.tan(math.radians(fovy) / 2)  # half the view's height at the floor
    half_w = half_h * view.VIEW_ASPECT
    w, h = arena
    assert w / 2 <= half_w and h / 2 <= half_h
    assert max(w / 2 / half_w, h / 2 / half_h) > 0.85  # framed, not lost in the window


def test_mujoco_viewer_opens_without_side_panels():
    source = Path(view.__file__).read_text(encoding="utf-8")
    assert "show_left_ui=False" in source and "show_right_ui=False" in source


def test_real_time_factor_says_half_when_half():
    assert real_time_factor(16.4, 32.4) == "0.51"
    assert real_time_factor(60.0, 1.0) == "60"
    assert real_time_factor(3.0, 2.0) == "1.5"
    m = {"experiment": "e", "seed": 0, "fidelity": "planar", "n_robots": 9,
         "phenotype": "match", "completed": True, "t_complete_s": 5.0,
         "t_equilibrium_s": 14.0, "sim_time_s": 16.4, "wall_time_s": 32.4, "links": []}
    assert "(0.51 x real time)" in summary_lines(m)[1]


def test_counts_are_singular_for_one():
    assert count(1, "grid point") == "1 grid point"
    assert count(4, "grid point") == "4 grid points"
    assert count(1, "success", "successes") == "1 success"
    assert count(0, "success", "successes") == "0 successes"


def test_one_point_report_wording(tmp_path, monkeypatch):
    """A sweep of one experiment over one seed: "1 grid point x 1 seed = 1 trial", and the
    times plot's axis names the time without the unit doubled."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = tmp_path / "sweep"
    done = subprocess.run(
        [sys.executable, "-m", "swarm_mj.cli", "sweep", "experiments/fig5_creature.toml",
         "--seeds", "0", "--workers", "1", "--quiet", "--set", "stop.max_time=2",
         "--out", str(out)], capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "1 grid point x 1 seed (seed 0) = 1 trial;" in report
    assert "1 grid points" not in report

    import matplotlib.axes

    from swarm_mj.campaign.report import build_report

    labels = []
    real = matplotlib.axes.Axes.set_ylabel
    monkeypatch.setattr(matplotlib.axes.Axes, "set_ylabel",
                        lambda ax, text, *a, **k: (labels.append(text), real(ax, text, *a, **k)))
    build_report(out)
    assert "t_complete_s (s)" not in labels
    assert any("t_complete_s" in text and "simulated s" in text for text in labels) or \
        not (out / "t_complete.png").exists()


def test_a_travel_run_says_how_its_travel_ended():
    base = {"experiment": "e", "seed": 0, "fidelity": "planar", "n_robots": 9,
            "phenotype": "match", "completed": True, "t_complete_s": 5.0,
            "t_equilibrium_s": 14.0, "sim_time_s": 16.4, "wall_time_s": 32.4, "links": []}
    assert summary_lines(base)[0].endswith("match, stopped by the stop rule")
    assert summary_lines({**base, "locomotion_success": True})[0].endswith(
        "match, the travel ended, a success")
    assert summary_lines({**base, "locomotion_success": False})[0].endswith(
        "match, the travel ended, not a success")
    assert summary_lines({**base, "completed": False, "locomotion_success": False})[0] \
        .endswith("match, time limit")


def test_one_trial_run_is_singular(tmp_path):
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "swarm_mj.cli", "sweep",
                          "experiments/fig5h_chain9.toml", "--seeds", "0", "--set",
                          "stop.max_time=2", "--workers", "1", "--out", str(tmp_path / "s"),
                          "--quiet", "--no-report"], capture_output=True, text=True,
                         cwd=Path(__file__).parents[1])
    assert out.returncode == 0, out.stderr
    assert "  1 trial run, 0 reused, in " in out.stdout
