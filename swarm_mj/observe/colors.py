"""The colour code shared by every sink (the paper's Figs. 2-4).

Robots: recruiting blue, accepting grey, integrated green. Connections thin grey. Links: X
blue, Y vermillion, the third port type bluish green (the Okabe-Ito colours, told apart with
every common colour-blindness, where the paper's green and red are not), further port types
distinct colours. Link colours are darker and more
saturated than the robot fills, so a link stays visible on top of an integrated (green) robot.

The pictures and videos are drawn on white; rerun's viewer draws on near-black (dark theme)
or white (light theme). :func:`for_both_themes` moves a colour's luminance into the band
that contrasts with both (WCAG 2 contrast ratio >= :data:`MIN_CONTRAST` against each of
:data:`RERUN_BACKGROUNDS`), keeping its hue; :func:`viewer_rgb` applies it to every colour
the recording uses, derived from the tables here (a new state or port colour is covered
without another table).
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth.ports import DEAD
from swarm_mj.observe.base import ACCEPTING, INTEGRATED, RECRUITING, STATE_NAMES

#: (S, 3) uint8 RGB fill per robot state, indexed by ACCEPTING / RECRUITING / INTEGRATED /
#: DEAD (black).
STATE_RGB = np.zeros((len(STATE_NAMES), 3), dtype=np.uint8)
STATE_RGB[ACCEPTING] = (170, 170, 170)
STATE_RGB[RECRUITING] = (60, 120, 230)
STATE_RGB[INTEGRATED] = (120, 205, 120)
STATE_RGB[DEAD] = (30, 30, 30)

#: The same code for lit 3D scenes (MuJoCo renders): darker and more saturated, so bright
#: scene lights do not wash the fills out to white.
STATE_RGB_LIT = np.zeros((len(STATE_NAMES), 3), dtype=np.uint8)
STATE_RGB_LIT[ACCEPTING] = (70, 70, 70)
STATE_RGB_LIT[RECRUITING] = (10, 50, 220)
STATE_RGB_LIT[INTEGRATED] = (20, 150, 20)
STATE_RGB_LIT[DEAD] = (5, 5, 5)

#: Link colours per port index: X, Y, then further port types.
PORT_RGB = np.array(
    [
        (0, 114, 178),  # X  blue (Okabe-Ito)
        (213, 94, 0),  # Y  vermillion (Okabe-Ito)
        (0, 158, 115),  # bluish green (Okabe-Ito)
        (150, 0, 190),  # purple
        (0, 170, 190),  # cyan
        (200, 0, 140),  # magenta
        (120, 80, 20),  # brown
        (0, 0, 130),  # navy
    ],
    dtype=np.uint8,
)

CONNECTION_RGB = np.array((150, 150, 150), dtype=np.uint8)
OUTLINE_RGB = np.array((40, 40, 40), dtype=np.uint8)
HEADING_RGB = np.array((0, 0, 0), dtype=np.uint8)
WALL_RGB = np.array((0, 0, 0), dtype=np.uint8)
OBSTACLE_RGB = np.array((110, 90, 70), dtype=np.uint8)
BACKGROUND_RGB = np.array((255, 255, 255), dtype=np.uint8)
FORCE_RGB = np.array((230, 120, 0), dtype=np.uint8)
IR_RGB = np.array((255, 60, 160), dtype=np.uint8)


#: Backgrounds of rerun's 2D views (rerun 0.41 design tokens ``viewport_background``):
#: dark theme Gray.100 ``#0d0d0d``, light theme Gray.1000 ``#ffffff``.
RERUN_BACKGROUNDS = {"dark": (13, 13, 13), "light": (255, 255, 255)}
#: Minimum WCAG 2 contrast ratio of a recording's colours against both backgrounds (the
#: WCAG level for graphical objects and large text).
MIN_CONTRAST = 3.0


def relative_luminance(rgb) -> np.ndarray:
    """WCAG 2 relative luminance (0 black .. 1 white) of (..., 3) sRGB 0-255 colours."""
    c = np.asarray(rgb, dtype=np.float64)[..., :3] / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return lin @ np.array([0.2126, 0.7152, 0.0722])


def contrast_ratio(a, b) -> np.ndarray:
    """WCAG 2 contrast ratio (1 .. 21) between sRGB colours ``a`` and ``b`` (..., 3)."""
    la, lb = relative_luminance(a), relative_luminance(b)
    return (np.maximum(la, lb) + 0.05) / (np.minimum(la, lb) + 0.05)


def _to_srgb(lin: np.ndarray) -> np.ndarray:
    lin = np.clip(lin, 0.0, 1.0)
    c = np.where(lin <= 0.0031308, lin * 12.92, 1.055 * lin ** (1 / 2.4) - 0.055)
    return np.rint(c * 255.0)


def for_both_themes(rgb, min_contrast: float = MIN_CONTRAST) -> np.ndarray:
    """(..., 3) uint8: ``rgb`` with its luminance moved into the band where its contrast
    ratio against every colour of :data:`RERUN_BACKGROUNDS` is at least ``min_contrast``
    (about 0.11 to 0.30 for ratio 3); colours already inside are unchanged. Too bright: the
    linear RGB is scaled down (hue kept) to the luminance that contrasts equally with both
    backgrounds (about 0.18; rerun's white label text then stays readable on it too); too
    dark: mixed with white in linear light up to the band."""
    bg = relative_luminance(np.array(list(RERUN_BACKGROUNDS.values())))
    lo = min_contrast * (min(b for b in bg if b < 0.5) + 0.05) - 0.05
    hi = (max(b for b in bg if b >= 0.5) + 0.05) / min_contrast - 0.05
    lo, hi = lo + 0.005, hi - 0.005  # margin for rounding to 8 bits
    dark = min(b for b in bg if b < 0.5)
    light = max(b for b in bg if b >= 0.5)
    middle = float(np.sqrt((dark + 0.05) * (light + 0.05)) - 0.05)  # equal ratio to both
    rgb = np.asarray(rgb, dtype=np.float64)
    c = rgb[..., :3] / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    lum = (lin @ np.array([0.2126, 0.7152, 0.0722]))[..., None]
    scaled = lin * min(middle, hi) / np.maximum(lum, 1e-9)
    t = (lo - lum) / np.maximum(1.0 - lum, 1e-9)
    mixed = lin + t * (1.0 - lin)
    out = np.where(lum > hi, scaled, np.where(lum < lo, mixed, lin))
    return _to_srgb(out).astype(np.uint8)


#: Walls and heading noses in rerun: a mid grey, contrast ratio 4.9 on the dark theme and
#: 4.0 on the light one (black, as in the pictures, is invisible on the dark theme).
VIEWER_WALL_RGB = np.array((128, 128, 128), dtype=np.uint8)
VIEWER_HEADING_RGB = np.array((128, 128, 128), dtype=np.uint8)


def viewer_rgb(name: str) -> np.ndarray:
    """A colour of this module (e.g. ``"STATE_RGB"``, ``"WALL_RGB"``), readable in rerun's
    dark and light themes (:func:`for_both_themes`); same shape as the table."""
    return for_both_themes(globals()[name])


def port_rgb(port_index: int) -> np.ndarray:
    """(3,) uint8 link colour for port type ``port_index`` (cycles past 8 types)."""
    return PORT_RGB[int(port_index) % len(PORT_RGB)]


def state_rgb(states: np.ndarray, palette: np.ndarray = STATE_RGB) -> np.ndarray:
    """(N, 3) uint8 fills for (N,) robot states; unknown values are drawn as accepting."""
    s = np.asarray(states, dtype=np.int64)
    s = np.where((s >= 0) & (s < len(STATE_NAMES)), s, ACCEPTING)
    return palette[s]


__all__ = [
    "STATE_RGB",
    "STATE_RGB_LIT",
    "PORT_RGB",
    "CONNECTION_RGB",
    "OUTLINE_RGB",
    "HEADING_RGB",
    "WALL_RGB",
    "OBSTACLE_RGB",
    "BACKGROUND_RGB",
    "FORCE_RGB",
    "IR_RGB",
    "RERUN_BACKGROUNDS",
    "MIN_CONTRAST",
    "relative_luminance",
    "contrast_ratio",
    "for_both_themes",
    "viewer_rgb",
    "VIEWER_WALL_RGB",
    "VIEWER_HEADING_RGB",
    "port_rgb",
    "state_rgb",
    "RECRUITING",
    "INTEGRATED",
]
