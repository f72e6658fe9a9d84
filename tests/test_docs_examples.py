"""The manual's examples run: every ```bash or ```python block that a page marks with
``<!-- test: run -->`` on the line before it runs here, page by page, in order, in one
scratch folder per page (with ``experiments/`` and ``scripts/`` of the repository), and
must exit 0. So the tutorial and the how-to guides cannot rot.

Mark only what runs on one machine in seconds; the rest of a page's commands are shown, not
run (their outputs were pasted from real runs, with the date and machine said on the page).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MARK = "<!-- test: run -->"
BLOCK = re.compile(r"<!-- test: run -->\n```(bash|python)[^\n]*\n(.*?)\n```", re.DOTALL)


def examples(page: Path) -> list[tuple[str, str]]:
    """(language, code) of every marked block of ``page``, in order."""
    text = page.read_text(encoding="utf-8")
    found = BLOCK.findall(text)
    assert len(found) == text.count(MARK), f"{page}: a {MARK} not followed by a code block"
    return found


PAGES = sorted(p for p in (ROOT / "docs").rglob("*.md") if MARK in p.read_text("utf-8"))


def test_pages_have_examples():
    names = {p.relative_to(ROOT / "docs").as_posix() for p in PAGES}
    assert {"tutorial.md", "how-to/genome.md", "how-to/sweeps.md"} <= names


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT / "docs").as_posix())
def test_examples_run(page, tmp_path):
    for name in ("experiments", "scripts"):
        (tmp_path / name).symlink_to(ROOT / name)
    bindir = str(Path(sys.executable).parent)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg",
           "PATH": bindir + os.pathsep + os.environ.get("PATH", "")}
    for k, (lang, code) in enumerate(examples(page)):
        cmd = (["bash", "-euo", "pipefail", "-c", code] if lang == "bash"
               else [sys.executable, "-c", code])
        done = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True,
                              timeout=600)
        assert done.returncode == 0, (f"{page.name} example {k} ({lang}) exited "
                                      f"{done.returncode}:\n{code}\n{done.stderr[-2000:]}")
