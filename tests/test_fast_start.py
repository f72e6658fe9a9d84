"""A trial that starts fast (issue 30, part 4): what a plain run imports, and the portable
math functions behaving as the numpy ufuncs they replaced (shapes, scalars, broadcasting,
``out=``)."""

import subprocess
import sys
from pathlib import Path

import numpy as np

from swarm_mj import fpmath

ROOT = Path(__file__).parents[1]


def test_elementwise_functions_keep_ufunc_shapes_and_types():
    m = np.arange(12.0).reshape(3, 4)[:, ::2]  # not contiguous
    for name in ("sin", "cos", "tan", "arctan", "exp", "log"):
        f = getattr(fpmath, name)
        assert type(f(0.5)) is np.float64 and type(f(np.float64(0.5))) is np.float64
        assert type(f(np.array(0.5))) is np.float64  # a 0-d array gives a scalar, as a ufunc
        assert f(m).shape == (3, 2) and f(m).dtype == np.float64
        assert f(np.arange(3)).dtype == np.float64  # integers are cast, as by the ufunc
        assert f(np.zeros((0, 2))).shape == (0, 2)
        assert f([0.5, 1.5]).tolist() == [f(0.5), f(1.5)]
    for name in ("arctan2", "power"):
        f = getattr(fpmath, name)
        assert type(f(1.0, 2.0)) is np.float64
        got = f(m, np.array([1.0, 2.0]))  # (3, 2) with (2,): broadcast
        assert got.shape == (3, 2)
        assert got[2, 1] == f(m[2, 1], 2.0)
        assert f(m[:, :1], 2.0).shape == (3, 1)
    out = np.full((3, 2), 7.0)
    assert fpmath.arctan2(m, 1.0, out=out) is out and out[1, 1] == fpmath.arctan2(m[1, 1], 1.0)


def test_a_plain_run_leaves_unused_packages_unimported(tmp_path):
    """``swarm-mj run --quiet`` of the Fig. 5 creature imports no rerun, pandas, imageio
    (Pillow writes final.png) or matplotlib's pyplot (the Agg canvas draws it)."""
    code = ("import sys; from swarm_mj.cli import main; "
            f"rc = main(['run', 'experiments/fig5_creature.toml', '--quiet', '--out', "
            f"{str(tmp_path)!r}, '--set', 'stop.max_time=2.0']); "
            "print(sorted(m for m in ('rerun', 'pandas', 'matplotlib.pyplot', 'imageio', "
            "'av', 'mujoco.viewer') if m in sys.modules)); sys.exit(rc)")
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip().splitlines()[-1] == "[]"
    assert (tmp_path / "final.png").is_file()
