"""Pixel primitives of the top-down drawings, in numpy: anti-aliased discs and line
segments, filled rectangles, drawn into (H, W, 3) uint8 images.

Every primitive draws a whole batch (all the robots, all the links) in one vectorised call,
each pixel mixed with the colour by its exact coverage (:func:`draw_discs`,
:func:`draw_segments`); :func:`fill_rect` fills without anti-aliasing. Used by the 2D video's
canvas (:mod:`.draw2d`) and the locomotion layer (:mod:`.move_layer`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """(width, height) rounded down to even numbers, at least 2 x 2."""
    w, h = (int(v) for v in size)
    if w < 2 or h < 2:
        raise ValueError(f"image size {size}: expected at least 2 x 2 pixels")
    return w - w % 2, h - h % 2


@lru_cache(maxsize=64)
def _disc_offsets(radius_px: float) -> np.ndarray:
    """(K, 2) int (drow, dcol) offsets of the pixels within ``radius_px`` + 1.5 of a centre
    (the disc and the ring its anti-aliased edge may touch)."""
    r = max(float(radius_px), 0.5) + 1.5
    n = int(np.ceil(r))
    d = np.arange(-n, n + 1)
    dr, dc = np.meshgrid(d, d, indexing="ij")
    keep = dr**2 + dc**2 <= r * r + 1e-9
    off = np.stack([dr[keep], dc[keep]], axis=1)
    off.setflags(write=False)
    return off


def _blend(img: np.ndarray, rows: np.ndarray, cols: np.ndarray, cover: np.ndarray,
           rgb: np.ndarray) -> None:
    """Mix ``rgb`` ((3,) or one row per pixel) into pixels (rows, cols) by ``cover`` in
    [0, 1]; pixels outside the image or with no coverage are skipped. A pixel listed twice
    gets one of its entries (the drawing functions give both the same coverage)."""
    h, w = img.shape[:2]
    ok = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w) & (cover > 0.0)
    flat = img.reshape(-1, 3)  # a view: flat indices are cheaper than (row, col) pairs
    idx = rows[ok] * w + cols[ok]
    a = cover[ok]
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = rgb[ok]
    full = a >= 1.0  # the inside: copied, no arithmetic
    flat[idx[full]] = rgb[full] if rgb.ndim == 2 else rgb
    part = ~full
    idx, a = idx[part], a[part, None].astype(np.float32)
    colour = (rgb[part] if rgb.ndim == 2 else rgb).astype(np.float32)
    old = flat[idx].astype(np.float32)
    flat[idx] = (old + a * (colour - old) + 0.5).astype(np.uint8)


_SUBPIXEL = 4  # disc centres are placed to 1/4 px: coverage tables per fraction


@lru_cache(maxsize=64)
def _disc_cover_table(radius_px: float) -> np.ndarray:
    """(SUBPIXEL^2, K) float32 coverage of the offsets ``_disc_offsets(radius_px)`` for a
    centre at each quarter-pixel fraction (fy, fx) in [-0.5, 0.5): the disc's pixels are
    looked up instead of computing a distance per pixel per frame."""
    off = _disc_offsets(radius_px).astype(np.float64)
    frac = (np.arange(_SUBPIXEL) + 0.5) / _SUBPIXEL - 0.5
    fy, fx = np.meshgrid(frac, frac, indexing="ij")
    dist = np.hypot(off[None, :, 0] - fy.reshape(-1, 1), off[None, :, 1] - fx.reshape(-1, 1))
    table = np.clip(max(float(radius_px), 0.5) + 0.5 - dist, 0.0, 1.0).astype(np.float32)
    table.setflags(write=False)
    return table


def draw_discs(img: np.ndarray, centers: np.ndarray, radius_px: float, rgb: np.ndarray) -> None:
    """Filled anti-aliased discs at (M, 2) pixel centres (col, row); ``rgb`` (3,) or (M, 3).

    Coverage of a pixel = clip(radius + 0.5 - distance of its centre, 0, 1), the centre
    rounded to a quarter pixel (coverage tables, :func:`_disc_cover_table`)."""
    if len(centers) == 0:
        return
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 2)
    radius_px = round(float(radius_px), 2)
    off = _disc_offsets(radius_px)
    c = np.rint(centers).astype(np.int64)
    q = np.clip(np.floor((centers - c + 0.5) * _SUBPIXEL).astype(np.int64), 0, _SUBPIXEL - 1)
    cover = _disc_cover_table(radius_px)[q[:, 1] * _SUBPIXEL + q[:, 0]].ravel()
    rows = (c[:, 1:2] + off[None, :, 0]).ravel()
    cols = (c[:, 0:1] + off[None, :, 1]).ravel()
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb, len(off), axis=0)
    _blend(img, rows, cols, cover, rgb)


def draw_segments(
    img: np.ndarray, p0: np.ndarray, p1: np.ndarray, width_px: float, rgb: np.ndarray
) -> None:
    """Anti-aliased line segments (round caps) between (M, 2) pixel points (col, row);
    ``rgb`` (3,) or (M, 3). Coverage of a pixel = clip(width / 2 + 0.5 - its distance to the
    segment, 0, 1), so the pixels one segment touches twice get one value."""
    if len(p0) == 0:
        return
    p0 = np.asarray(p0, dtype=np.float64).reshape(-1, 2)
    p1 = np.asarray(p1, dtype=np.float64).reshape(-1, 2)
    half = max(float(width_px), 1.0) / 2.0
    if half <= 1.0:
        _thin_segments(img, p0, p1, half, rgb)
        return
    d = p1 - p0
    length = np.linalg.norm(d, axis=1)
    # samples 2 (half + 1) apart, each with a stamp of radius sqrt(2) (half + 1): the stamps
    # cover the band out to half + 1 px, where the coverage reaches 0
    reach = half + 1.0
    step = 2.0 * reach
    n = np.ceil(length / step).astype(np.int64) + 1
    seg = np.repeat(np.arange(len(p0)), n)
    start = np.cumsum(n) - n
    k = np.arange(seg.size) - start[seg]
    t = (k / np.maximum(n[seg] - 1, 1))[:, None]
    pts = np.rint(p0[seg] + t * d[seg]).astype(np.int64)
    off = _disc_offsets(np.sqrt(2.0) * reach - 1.5 + 0.5)
    rows = (pts[:, 1:2] + off[None, :, 0]).ravel()
    cols = (pts[:, 0:1] + off[None, :, 1]).ravel()
    sid = np.repeat(seg, len(off))
    # exact distance from each pixel centre to its segment (float32: half the memory traffic)
    p0f, df = p0.astype(np.float32), d.astype(np.float32)
    qx = cols.astype(np.float32) - p0f[sid, 0]
    qy = rows.astype(np.float32) - p0f[sid, 1]
    dx, dy = df[sid, 0], df[sid, 1]
    inv = (1.0 / np.maximum(df[:, 0] ** 2 + df[:, 1] ** 2, 1e-12))[sid]
    t = np.clip((qx * dx + qy * dy) * inv, 0.0, 1.0)
    qx -= t * dx
    qy -= t * dy
    cover = np.clip(np.float32(half + 0.5) - np.sqrt(qx * qx + qy * qy), 0.0, 1.0)
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = rgb[sid]
    _blend(img, rows, cols, cover, rgb)


def _thin_segments(img: np.ndarray, p0: np.ndarray, p1: np.ndarray, half: float,
                   rgb: np.ndarray) -> None:
    """Segments at most 2 px wide: one sample per pixel along the major axis, and across it
    only the pixels the line can cover (2 * ceil(half + 0.5) + 1), each by its distance to
    the line (a Wu-style line; 2 to 3 times fewer pixels than round stamps)."""
    d = p1 - p0
    steep = np.abs(d[:, 1]) > np.abs(d[:, 0])  # major axis: rows (y) for steep segments
    major = np.where(steep, np.abs(d[:, 1]), np.abs(d[:, 0]))
    n = np.ceil(major).astype(np.int64) + 1
    seg = np.repeat(np.arange(len(p0)), n)
    start = np.cumsum(n) - n
    k = np.arange(seg.size) - start[seg]
    t = (k / np.maximum(n[seg] - 1, 1)).astype(np.float32)
    pts = p0[seg].astype(np.float32) + t[:, None] * d[seg].astype(np.float32)
    m = int(np.ceil(half + 0.5))
    off = np.arange(-m, m + 1, dtype=np.float32)
    st = steep[seg]
    along = np.where(st, pts[:, 1], pts[:, 0])
    across = np.where(st, pts[:, 0], pts[:, 1])
    base = np.rint(along)
    cross = np.rint(across)[:, None] + off[None, :]
    # distance to the line measured across, times cos of the line's angle to the major axis
    length = np.hypot(d[:, 0], d[:, 1]).astype(np.float32)
    cos = (major.astype(np.float32) / np.maximum(length, 1e-6))[seg]
    dist = np.abs(cross - across[:, None]) * cos[:, None]
    cover = np.clip(np.float32(half + 0.5) - dist, 0.0, 1.0).ravel()
    base = np.repeat(base, len(off))
    cross = cross.ravel()
    stw = np.repeat(st, len(off))
    rows = np.where(stw, base, cross).astype(np.int64)
    cols = np.where(stw, cross, base).astype(np.int64)
    rgb = np.asarray(rgb, dtype=np.uint8)
    if rgb.ndim == 2:
        rgb = np.repeat(rgb[seg], len(off), axis=0)
    _blend(img, rows, cols, cover, rgb)


def fill_rect(img: np.ndarray, x0: float, y0: float, x1: float, y1: float, rgb) -> None:
    """Fill columns [x0, x1) and rows [y0, y1) (pixels, clipped) with ``rgb``."""
    h, w = img.shape[:2]
    c0, c1 = max(int(round(x0)), 0), min(int(round(x1)), w)
    r0, r1 = max(int(round(y0)), 0), min(int(round(y1)), h)
    if c0 < c1 and r0 < r1:
        img[r0:r1, c0:c1] = rgb
