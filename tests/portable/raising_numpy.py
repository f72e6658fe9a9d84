"""numpy's CPU-dispatched functions made to raise (tests only).

:func:`install` replaces, on the ``numpy`` module, every float transcendental ufunc whose
code numpy picks by CPU (SVML on AVX-512) and every BLAS / LAPACK entry point by a function
that raises :class:`DispatchedMathCalled`; the simulation path must call
:mod:`swarm_mj.fpmath` instead. The ``@`` operator and ``ndarray.dot`` cannot be patched:
``tests/test_portable.py`` forbids them in the source.
"""

from __future__ import annotations

import numpy as np

#: numpy functions whose float64 results may depend on the CPU.
NUMPY = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh",
         "arcsinh", "arccosh", "arctanh", "exp", "exp2", "expm1", "log", "log2", "log10",
         "log1p", "power", "float_power", "cbrt", "angle", "dot", "vdot", "inner", "matmul",
         "einsum", "tensordot")
#: numpy.linalg functions (LAPACK / BLAS).
LINALG = ("norm", "eigh", "eig", "eigvals", "eigvalsh", "svd", "solve", "inv", "det",
          "slogdet", "lstsq", "qr", "cholesky", "pinv", "matrix_power", "multi_dot")


class DispatchedMathCalled(AssertionError):
    """A CPU-dispatched numpy function was called on the simulation path."""


def _raiser(name: str):
    def raise_(*args, **kwargs):
        raise DispatchedMathCalled(f"{name} called while a trial ticks: its bits depend on the "
                                   "CPU; use swarm_mj.fpmath")

    return raise_


def install() -> None:
    """Make every function of :data:`NUMPY` and :data:`LINALG` raise, for this process."""
    for name in NUMPY:
        setattr(np, name, _raiser(f"np.{name}"))
    for name in LINALG:
        setattr(np.linalg, name, _raiser(f"np.linalg.{name}"))


def warm_up() -> None:
    """Compile the numba kernels (both fidelities, a few ticks) before :func:`install`, so
    that numba's compiler runs with numpy intact."""
    from swarm_mj.commands.bench import model_trial

    for fidelity in ("planar", "wheeled"):
        trial, _ = model_trial(12, overrides=(f"world.fidelity={fidelity}",))
        for _ in range(3):
            trial.tick()


def start_worker() -> None:
    """Pool initializer: warm up, then install the raising functions."""
    warm_up()
    install()


def fingerprint_case(name: str) -> list:
    """``[name, ticks, phenotype, sha256]`` of the fingerprint case ``name``."""
    from swarm_mj.commands.fingerprint import CASES, run_case

    return list(run_case(next(c for c in CASES if c.name == name)))
