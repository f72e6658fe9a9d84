"""Floating-point math of the simulation path: the same bits on every x86-64 CPU.

numpy picks the code of its float64 transcendental ufuncs (``np.sin``, ``np.cos``,
``np.arctan2``, ``np.exp``, ``np.log``, ``np.power``, ``np.tan``, ...) by CPU: on a CPU with
AVX-512 they run Intel's SVML kernels, which differ from the C library's in the last bit;
OpenBLAS picks its ``dot`` / ``gemv`` / ``eigh`` kernels by CPU too, with other summation
orders and fused multiply-adds. A trial's result must not depend on the CPU, so the
simulation path (``swarm_mj`` outside ``observe``, ``campaign`` and ``commands``) calls
none of them: it uses this module instead.

- :func:`sin`, :func:`cos`, :func:`tan`, :func:`arctan`, :func:`arctan2`, :func:`exp`,
  :func:`log`, :func:`power`: element-wise like numpy's ufuncs (broadcasting, ``out=``,
  a numpy float64 scalar for scalars) over loops compiled by numba (cached njit loops, not
  ``numba.vectorize`` ufuncs, whose loop wrappers are compiled anew in every process, about
  80 ms each), each element one call of the C library's function (glibc's libm, as numba's
  ``math.*`` and Python's ``math`` module call it): the same values as ``math.sin`` etc.
  On an AVX2-only CPU they are also numpy's values bit for bit. Unlike the ufuncs they
  raise no numpy floating-point warnings (``sin(inf)`` is nan, silently).
- :func:`dot`: the dot product over the last axis, as explicit multiplies and adds in index
  order (no BLAS); :func:`matvec` of a (..., K) array and a (K,) vector likewise.
- :func:`wrap_angle`: an angle wrapped to (-pi, pi], as ``np.angle(np.exp(1j * a))`` gives.

``np.hypot`` and ``np.sqrt`` stay in numpy: ``hypot`` is the C library's on every CPU and
``sqrt`` is correctly rounded. numpy's float sums (``np.sum``, ``mean``) add in an order fixed
by its source, not by the CPU's vector width. ``tests/test_portable.py`` makes numpy's
dispatched functions raise while trials tick, so that one slipping back in fails the suite.

numba's intel SVML, when installed (``intel-cmplr-lib-rt``), would vectorise these loops with
SVML too: :data:`SVML` records whether it is on, and results are portable only without it.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: Whether numba vectorises math with Intel's SVML here (results then depend on the CPU).
SVML = bool(numba.config.USING_SVML)

def _one(loop, x, out):
    """``loop`` (a compiled loop over a flat float64 array) applied to ``x`` as a ufunc of
    one argument is: float64 values of ``x``'s shape, a numpy scalar for a scalar, or
    written into ``out``."""
    a = np.asarray(x, dtype=np.float64)
    r = np.empty(a.shape, dtype=np.float64)
    loop(np.ascontiguousarray(a).reshape(-1), r.reshape(-1))
    return _result(r, out)


def _two(loop, x, y, out):
    """``loop`` applied to ``x`` and ``y`` broadcast together, as :func:`_one`."""
    a, b = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
    r = np.empty(a.shape, dtype=np.float64)
    loop(np.ascontiguousarray(a).reshape(-1), np.ascontiguousarray(b).reshape(-1),
         r.reshape(-1))
    return _result(r, out)


def _result(r, out):
    if out is not None:
        out[...] = r
        return out
    return r if r.ndim else r[()]


# The compiled loops: one call of the C library's function per element (numba lowers
# ``math.*`` to it). Compiled njit loops rather than ``numba.vectorize`` ufuncs because a
# ufunc's loop wrapper is compiled anew in every process, cache or not (about 80 ms each);
# a cached njit loop loads in a few ms.

@numba.njit(cache=True)
def _sin_loop(x, out):
    for i in range(x.size):
        out[i] = math.sin(x[i])


@numba.njit(cache=True)
def _cos_loop(x, out):
    for i in range(x.size):
        out[i] = math.cos(x[i])


@numba.njit(cache=True)
def _tan_loop(x, out):
    for i in range(x.size):
        out[i] = math.tan(x[i])


@numba.njit(cache=True)
def _arctan_loop(x, out):
    for i in range(x.size):
        out[i] = math.atan(x[i])


@numba.njit(cache=True)
def _arctan2_loop(y, x, out):
    for i in range(y.size):
        out[i] = math.atan2(y[i], x[i])


@numba.njit(cache=True)
def _exp_loop(x, out):
    for i in range(x.size):
        out[i] = math.exp(x[i]) if x[i] < 709.8 else math.inf


@numba.njit(cache=True)
def _log_loop(x, out):
    for i in range(x.size):
        v = x[i]
        if v > 0.0:
            out[i] = math.log(v)
        else:
            out[i] = -math.inf if v == 0.0 else math.nan


@numba.njit(cache=True)
def _power_loop(x, y, out):
    for i in range(x.size):
        out[i] = math.pow(x[i], y[i])


def sin(x, out=None):
    """sin(x), x rad; the C library's value."""
    return _one(_sin_loop, x, out)


def cos(x, out=None):
    """cos(x), x rad; the C library's value."""
    return _one(_cos_loop, x, out)


def tan(x, out=None):
    """tan(x), x rad; the C library's value."""
    return _one(_tan_loop, x, out)


def arctan(x, out=None):
    """atan(x) rad in [-pi/2, pi/2]; the C library's value."""
    return _one(_arctan_loop, x, out)


def arctan2(y, x, out=None):
    """atan2(y, x) rad in [-pi, pi]; the C library's value."""
    return _two(_arctan2_loop, y, x, out)


def exp(x, out=None):
    """e**x; the C library's value (inf on overflow)."""
    return _one(_exp_loop, x, out)


def log(x, out=None):
    """ln(x); the C library's value (-inf at 0, nan below)."""
    return _one(_log_loop, x, out)


def power(x, y, out=None):
    """x**y; the C library's ``pow``."""
    return _two(_power_loop, x, y, out)


#: The element-wise functions above, by name (``python -m swarm_mj.precompile`` calls each).
ELEMENTWISE = {"sin": sin, "cos": cos, "tan": tan, "arctan": arctan, "arctan2": arctan2,
               "exp": exp, "log": log, "power": power}


def build_all() -> None:
    """Compile (or load from numba's cache) every loop now."""
    for name, f in ELEMENTWISE.items():
        f(*([1.0] * (2 if name in ("arctan2", "power") else 1)))


def wrap_angle(a):
    """``a`` (any shape, rad) wrapped to (-pi, pi]: ``atan2(sin a, cos a)``, the value of
    ``np.angle(np.exp(1j * a))``."""
    return arctan2(sin(a), cos(a))


def dot(a, b):
    """Dot product over the last axis of ``a`` (..., K) and ``b`` (..., K) (broadcast), as
    ``a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + ...`` in index order: (...)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    out = a[..., 0] * b[..., 0]
    for k in range(1, a.shape[-1]):
        out = out + a[..., k] * b[..., k]
    return out


def matvec(m, v):
    """``m @ v`` for ``m`` (..., K) and ``v`` (K,), without BLAS: :func:`dot` of each row."""
    return dot(m, np.asarray(v, dtype=float))


def matmul(a, m):
    """``a @ m`` for ``a`` (..., K) and ``m`` (K, J), without BLAS: (..., J), each column
    a :func:`dot` in index order."""
    a, m = np.asarray(a, dtype=float), np.asarray(m, dtype=float)
    return np.stack([dot(a, m[:, j]) for j in range(m.shape[1])], axis=-1)
