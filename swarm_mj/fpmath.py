"""Floating-point math of the simulation path: the same bits on every x86-64 CPU.

numpy picks the code of its float64 transcendental ufuncs (``np.sin``, ``np.cos``,
``np.arctan2``, ``np.exp``, ``np.log``, ``np.power``, ``np.tan``, ...) by CPU: on a CPU with
AVX-512 they run Intel's SVML kernels, which differ from the C library's in the last bit;
OpenBLAS picks its ``dot`` / ``gemv`` / ``eigh`` kernels by CPU too, with other summation
orders and fused multiply-adds. A trial's result must not depend on the CPU, so the
simulation path (``swarm_mj`` outside ``observe``, ``campaign`` and ``commands``) calls
none of them: it uses this module instead.

- :func:`sin`, :func:`cos`, :func:`tan`, :func:`arctan`, :func:`arctan2`, :func:`exp`,
  :func:`log`, :func:`power`: numpy ufuncs (broadcasting, ``out=``, scalars) compiled by
  numba, each element one call of the C library's function (glibc's libm, as numba's
  ``math.*`` and Python's ``math`` module call it): the same values as ``math.sin`` etc.
  On an AVX2-only CPU they are also numpy's values bit for bit. Each is built (from numba's
  on-disk cache) on its first use, so a run pays only for the ones it calls.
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

_ONE = ["float64(float64)"]
_TWO = ["float64(float64, float64)"]

#: The ufuncs' Python bodies and signatures by name, compiled on first use (see
#: :func:`__getattr__`): each compiled ufunc costs about 80 ms to build even from numba's
#: cache (its loop wrapper is compiled anew), and a run calls three of the eight.
_LAZY: dict[str, tuple] = {}


def _ufunc(signatures):
    """Register the decorated scalar function as a lazily built ufunc of ``signatures``."""
    def register(py_func):
        _LAZY[py_func.__name__] = (py_func, signatures)
        return py_func
    return register


def _build(name: str):
    """The ufunc ``name``, compiled (from numba's on-disk cache) on the first call."""
    ufunc = globals().get(name)
    if isinstance(ufunc, np.ufunc):
        return ufunc
    py_func, signatures = _LAZY[name]
    ufunc = numba.vectorize(signatures, cache=True)(py_func)
    globals()[name] = ufunc
    return ufunc


def build_all() -> None:
    """Build every ufunc now (``python -m swarm_mj.precompile`` fills numba's cache)."""
    for name in _LAZY:
        _build(name)


def __getattr__(name: str):
    """``fpmath.sin`` etc.: the ufunc, built on first access (PEP 562)."""
    if name in _LAZY:
        return _build(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@_ufunc(_ONE)
def sin(x):
    """sin(x), x rad; the C library's value."""
    return math.sin(x)


@_ufunc(_ONE)
def cos(x):
    """cos(x), x rad; the C library's value."""
    return math.cos(x)


@_ufunc(_ONE)
def tan(x):
    """tan(x), x rad; the C library's value."""
    return math.tan(x)


@_ufunc(_ONE)
def arctan(x):
    """atan(x) rad in [-pi/2, pi/2]; the C library's value."""
    return math.atan(x)


@_ufunc(_TWO)
def arctan2(y, x):
    """atan2(y, x) rad in [-pi, pi]; the C library's value."""
    return math.atan2(y, x)


@_ufunc(_ONE)
def exp(x):
    """e**x; the C library's value (inf on overflow)."""
    return math.exp(x) if x < 709.8 else math.inf


@_ufunc(_ONE)
def log(x):
    """ln(x); the C library's value (-inf at 0, nan below)."""
    if x > 0.0:
        return math.log(x)
    return -math.inf if x == 0.0 else math.nan


@_ufunc(_TWO)
def power(x, y):
    """x**y; the C library's ``pow``."""
    return math.pow(x, y)


for _name in _LAZY:  # the names resolve through __getattr__ until first use
    del globals()[_name]
del _name


def wrap_angle(a):
    """``a`` (any shape, rad) wrapped to (-pi, pi]: ``atan2(sin a, cos a)``, the value of
    ``np.angle(np.exp(1j * a))``."""
    return _build("arctan2")(_build("sin")(a), _build("cos")(a))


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
