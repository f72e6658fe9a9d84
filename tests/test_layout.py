"""The layout of the package shows its design: no import circle, short modules, boundaries.

- (a) The import graph of ``swarm_mj`` has no circle. Every ``import`` / ``from ... import``
  anywhere in a module counts, lazy ones inside functions included; importing a package
  (``import swarm_mj.world``, ``from swarm_mj.world import robot``) counts as importing its
  ``__init__``, which imports its own modules: so a module of a package imports its siblings
  by their own names (``from swarm_mj.world.robot import add_robot``), never through the
  package. ``from a.b import c`` counts as importing ``a.b`` and ``a.b.c``; ``import a.b.c``
  as importing ``a.b.c`` (the parents Python runs first are not counted: else every module
  of a package whose ``__init__`` imports anything would be on a circle with it).
- (b) No module of ``swarm_mj`` is over :data:`MAX_LINES` lines.
- (c) Loading and validating an experiment imports no MuJoCo.
- (d) The growth core imports nothing of the world, the pictures, the trial (``swarm_mj.sim``:
  its loop, stages and shape metrics), the controller, nor MuJoCo; the controller nothing of
  the trial, the world, the pictures, nor MuJoCo; the config none of the MuJoCo builders.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[1]
PACKAGE = ROOT / "swarm_mj"
MAX_LINES = 400


def module_files() -> dict[str, Path]:
    """``{dotted module name: file}`` of every module of the package (a package under its
    own name for its ``__init__.py``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def imported_names(name: str, path: Path) -> set[str]:
    """Every module name that module ``name`` (file ``path``) imports anywhere (top level,
    functions, branches), relative imports resolved; for ``from a import b``, both ``a`` and
    ``a.b`` (``b`` may be a module or a name in ``a``)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                parts = parts[:len(parts) - node.level + 1]
                base = ".".join(parts + ([base] if base else []))
            out.add(base)
            out.update(f"{base}.{alias.name}" for alias in node.names)
    return out


def import_graph() -> dict[str, set[str]]:
    """``{module: the modules of the package it imports}``."""
    files = module_files()
    return {name: {t for t in imported_names(name, path) if t in files and t != name}
            for name, path in files.items()}


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm,
    iterative), each sorted, sorted by their first module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[v])
                if low[v] == index[v]:
                    component = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        component.append(w)
                        if w == v:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return sorted(found)


def test_the_circle_finder_finds_a_circle_and_only_that():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"e", "d"}}
    assert circles(graph) == [["a", "b", "c"]]


def test_no_import_circle():
    found = circles(import_graph())
    for component in found:
        print("import circle:", ", ".join(component))
    assert not found, "import circles: " + "; ".join(", ".join(c) for c in found)


def test_no_module_over_400_lines():
    long = {name: len(path.read_text(encoding="utf-8").splitlines())
            for name, path in module_files().items()}
    long = {name: n for name, n in sorted(long.items()) if n > MAX_LINES}
    for name, n in long.items():
        print(f"{name}: {n} lines")
    assert not long, f"modules over {MAX_LINES} lines: " + ", ".join(
        f"{name} ({n})" for name, n in long.items())


def test_loading_an_experiment_imports_no_mujoco():
    code = ("import sys\n"
            "import swarm_mj.config as c\n"
            "c.load_experiment('experiments/fig5_creature.toml')\n"
            "c.load_experiment('experiments/push_box.toml')\n"
            "assert 'mujoco' not in sys.modules, 'mujoco imported'\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT)
    assert res.returncode == 0, res.stderr


#: (package, what its modules must not import): a name and everything under it.
BOUNDARIES = {
    "swarm_mj.growth": ("swarm_mj.world", "swarm_mj.observe", "swarm_mj.sim",
                        "swarm_mj.controller", "mujoco"),
    "swarm_mj.controller": ("swarm_mj.sim", "swarm_mj.world", "swarm_mj.observe", "mujoco"),
    "swarm_mj.config": ("swarm_mj.world.world", "swarm_mj.world.objects",
                        "swarm_mj.world.robot", "mujoco"),
}


def test_growth_and_controller_keep_to_their_side():
    crossings = []
    for name, path in module_files().items():
        for package, forbidden in BOUNDARIES.items():
            if name != package and not name.startswith(package + "."):
                continue
            targets = imported_names(name, path)
            for target in sorted(targets):
                if target.rpartition(".")[0] in targets - {"swarm_mj"}:
                    continue  # a name of a module already listed (from a.b import c)
                if any(target == f or target.startswith(f + ".") for f in forbidden):
                    crossings.append(f"{name} imports {target}")
    for line in crossings:
        print(line)
    assert not crossings, "; ".join(crossings)


#: The one module of compiled code not named ``*kernels``: the portable math ufuncs that
#: every stage calls (``swarm_mj/fpmath.py``).
COMPILED_ELSEWHERE = {"swarm_mj.fpmath"}


def _compiles(path: Path) -> bool:
    """The module defines a numba-compiled function (``@numba.njit``, ``@numba.vectorize``,
    ``@njit``, ...)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.FunctionDef):
            for dec in node.decorator_list:
                text = ast.unparse(dec)
                if any(w in text for w in ("njit", "numba.jit", "vectorize", "guvectorize")):
                    return True
    return False


def test_compiled_code_lives_in_kernels_modules():
    """One naming rule for compiled code: a module with numba-compiled functions is named
    ``kernels.py`` or ``<topic>_kernels.py``."""
    misplaced = [name for name, path in module_files().items()
                 if _compiles(path) and not path.stem.endswith("kernels")
                 and name not in COMPILED_ELSEWHERE]
    assert misplaced == []
