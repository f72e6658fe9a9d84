"""Pixel checks shared by the picture and video tests."""

from __future__ import annotations

import numpy as np


def count_near(img: np.ndarray, rgb, tol: float = 40.0) -> int:
    """Pixels of (H, W, 3) ``img`` within ``tol`` (euclidean, 0-255) of ``rgb``."""
    d = np.linalg.norm(img[..., :3].astype(np.float64) - np.asarray(rgb, dtype=np.float64), axis=-1)
    return int((d < tol).sum())


def not_blank(img: np.ndarray) -> bool:
    return float(img.std()) > 5.0 and len(np.unique(img.reshape(-1, img.shape[-1]), axis=0)) > 8
