"""Choosing MuJoCo's offscreen OpenGL backend on a machine without a display.

MuJoCo reads ``MUJOCO_GL`` once, when ``mujoco`` is first imported, so
:func:`ensure_headless_gl` must run before that import; ``swarm_mj.observe`` calls it
when it is imported, and so does the observer factory. It never overrides a value the user
set. Packages: ``scripts/install-render-deps.sh`` (EGL with software Mesa; OSMesa fallback).
"""

from __future__ import annotations

import ctypes.util
import os
import platform
import sys
from pathlib import Path

_EGL_VENDOR_DIRS = ("/usr/share/glvnd/egl_vendor.d", "/etc/glvnd/egl_vendor.d")


def _egl_usable() -> bool:
    if ctypes.util.find_library("EGL") is None:
        return False
    return any(Path(d).is_dir() and any(Path(d).glob("*.json")) for d in _EGL_VENDOR_DIRS)


def choose_backend() -> str | None:
    """The headless backend to use here: "egl", "osmesa", or None (a display exists)."""
    if platform.system() != "Linux":
        return None
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    if _egl_usable():
        return "egl"
    if ctypes.util.find_library("OSMesa") is not None:
        return "osmesa"
    return "egl"  # fails at Renderer creation with a message naming the install script


def ensure_headless_gl() -> str:
    """Set ``MUJOCO_GL`` (if unset) to a headless backend; return the value in effect.

    Has no effect on a process that already imported ``mujoco`` (too late), apart from
    returning the value that import saw.
    """
    current = os.environ.get("MUJOCO_GL")
    if current is not None or "mujoco" in sys.modules:
        return current or ""
    backend = choose_backend()
    if backend is not None:
        os.environ["MUJOCO_GL"] = backend
        return backend
    return ""
