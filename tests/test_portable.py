"""Same bits on every machine: the simulation path calls no CPU-dispatched math.

- Every fingerprint case (``swarm-mj fingerprint``: the paper's scenarios, morph_ring,
  push_box, move_creature, a faulted run with repair, three bench trials) runs with numpy's
  transcendental ufuncs, ``np.dot`` / ``matmul`` / ``einsum`` and ``np.linalg`` made to raise,
  and hashes the whole state after every tick as ``tests/golden/fingerprint.json`` says.
- The simulation path's source has no ``@``, no ``.dot(`` and no ``**`` of an array by a
  non-constant (numpy's ``power``), which no patch can catch.
- On a CPU with AVX-512, the fingerprint with ``NPY_DISABLE_CPU_FEATURES`` (numpy then
  computes what it does on an AVX2-only CPU) equals the fingerprint without it.
"""

import ast
import json
import math
import multiprocessing
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarm_mj import fpmath

ROOT = Path(__file__).parents[1]
sys.path.insert(0, str(ROOT / "tests" / "golden"))
sys.path.insert(0, str(ROOT / "tests" / "portable"))
from golden_check import require_comparable  # noqa: E402

GOLDEN = json.loads((ROOT / "tests" / "golden" / "fingerprint.json").read_text())
#: Packages of swarm_mj that are not on the simulation path (they read results).
OFF_PATH = {"observe", "campaign", "commands"}


def simulation_modules() -> list[Path]:
    pkg = ROOT / "swarm_mj"
    return sorted(p for p in pkg.rglob("*.py")
                  if p.relative_to(pkg).parts[0] not in OFF_PATH)


def test_fingerprint_cases_tick_without_dispatched_math():
    require_comparable(GOLDEN, "tests/golden/fingerprint.json")
    import raising_numpy

    names = [row[0] for row in GOLDEN["cases"]]
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(2, initializer=raising_numpy.start_worker) as pool:
        got = pool.map(raising_numpy.fingerprint_case, names)
    assert got == GOLDEN["cases"]


def test_the_raising_patch_catches_a_call():
    """The patch of the test above is live: a numpy sine in a worker raises there."""
    import raising_numpy

    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1, initializer=raising_numpy.install) as pool:
        with pytest.raises(raising_numpy.DispatchedMathCalled, match="np.sin"):
            pool.apply(np.sin, (0.5,))  # pickled by name: the worker's (patched) np.sin
        with pytest.raises(raising_numpy.DispatchedMathCalled, match="np.linalg.norm"):
            pool.apply(np.linalg.norm, (np.ones(2),))


def _unpatchable_uses(source: str, name: str) -> list[str]:
    """``@``, ``.dot(``, ``from numpy... import`` and ``x ** y`` with y not the constant 2
    (nor a power of an int constant) in one module's ``source``: ``name:line what``."""
    out = []
    for node in ast.walk(ast.parse(source)):
        where = f"{name}:{getattr(node, 'lineno', 0)}"
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
            out.append(f"{where} @")
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            square = isinstance(node.right, ast.Constant) and node.right.value == 2
            int_base = isinstance(node.left, ast.Constant) and isinstance(node.left.value, int)
            if not (square or int_base):
                out.append(f"{where} ** {ast.unparse(node.right)}")
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "dot" and ast.unparse(node.func.value) != "fpmath"):
            out.append(f"{where} .dot(")
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("numpy"):
            out.append(f"{where} from {node.module} import ...")
    return out


def test_simulation_source_has_no_unpatchable_dispatched_math():
    found = [use for path in simulation_modules()
             for use in _unpatchable_uses(path.read_text(), str(path.relative_to(ROOT)))]
    assert found == []


def test_source_check_finds_each_form():
    bad = ("import numpy as np\nfrom numpy.linalg import norm\n"
           "def f(a, b, y):\n"
           "    return a @ b + a.dot(b) + a ** y + a ** 2 + 10 ** y + fpmath.dot(a, b)\n")
    found = sorted(_unpatchable_uses(bad, "bad.py"))
    assert found == ["bad.py:2 from numpy.linalg import ...", "bad.py:4 ** y", "bad.py:4 .dot(",
                     "bad.py:4 @"]


def test_fpmath_is_the_c_librarys_math():
    rng = np.random.default_rng(7)
    x = np.concatenate([rng.uniform(-20, 20, 20000), rng.normal(0, 1e-3, 2000),
                        [0.0, -0.0, np.pi, -np.pi, 1e300, -1e-300]])
    y = rng.uniform(-20, 20, len(x))
    for name, ref in (("sin", math.sin), ("cos", math.cos), ("tan", math.tan),
                      ("arctan", math.atan)):
        got = getattr(fpmath, name)(x)
        assert all(g == ref(v) for g, v in zip(got, x, strict=True)), name
    assert all(g == math.atan2(b, a) for g, b, a in zip(fpmath.arctan2(y, x), y, x, strict=True))
    small = x[np.abs(x) < 700]
    assert all(g == math.exp(v) for g, v in zip(fpmath.exp(small), small, strict=True))
    pos = np.abs(x[x != 0])
    assert all(g == math.log(v) for g, v in zip(fpmath.log(pos), pos, strict=True))
    assert all(g == math.pow(a, b) for g, a, b in zip(fpmath.power(pos, y[:len(pos)]), pos,
                                                      y[:len(pos)], strict=True))
    assert fpmath.log(0.0) == -math.inf and math.isnan(fpmath.log(-1.0))
    assert fpmath.exp(1000.0) == math.inf
    assert not fpmath.SVML  # numba's Intel SVML would vectorise these loops by CPU


def test_fpmath_products_and_angles():
    a = np.array([[1.0, 2.0], [3.0, -4.0]])
    assert fpmath.dot(a, [0.5, 0.25]).tolist() == [1.0, 0.5]
    assert fpmath.matvec(a, [0.5, 0.25]).tolist() == [1.0, 0.5]
    assert fpmath.matmul(a, np.eye(2)).tolist() == a.tolist()
    assert fpmath.matmul(a, [[0.0, 1.0], [1.0, 0.0]]).tolist() == [[2.0, 1.0], [-4.0, 3.0]]
    w = fpmath.wrap_angle(np.array([0.0, 3 * np.pi / 2, -3 * np.pi / 2, 7.0]))
    assert np.allclose(w, [0.0, -np.pi / 2, np.pi / 2, 7.0 - 2 * np.pi], atol=1e-12)
    out = np.empty(2)
    fpmath.cos(np.array([0.0, np.pi]), out=out)  # a ufunc: out= works
    assert out.tolist() == [1.0, -1.0]


def _has_avx512() -> bool:
    from numpy._core._multiarray_umath import __cpu_features__

    return bool(__cpu_features__.get("AVX512F")) and bool(__cpu_features__.get("AVX512_SKX"))


@pytest.mark.skipif(not _has_avx512(),
                    reason="this CPU has no AVX-512 (numpy's X86_V4 not found): numpy already "
                           "computes here what an AVX2-only CPU does, nothing to compare")
def test_same_fingerprint_with_and_without_avx512():
    def fingerprint(extra: dict) -> str:
        env = {**os.environ, **extra}
        res = subprocess.run([sys.executable, "-m", "swarm_mj.cli", "fingerprint"], env=env,
                             cwd=ROOT, capture_output=True, text=True, check=True)
        return res.stdout

    avx2 = fingerprint({"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"})
    assert fingerprint({}) == avx2
