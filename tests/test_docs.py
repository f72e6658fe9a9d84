"""The manual builds, strictly, and its generated reference pages say what the code says.

``make test`` builds the site before pytest; these tests build it again into a temporary
folder so that ``pytest`` alone catches a broken link, and check the generated pages
against the code.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))

mkdocs = pytest.importorskip(
    "mkdocs", reason="mkdocs is not installed (pip install -e '.[dev]' installs it)")
ENV = {**os.environ, "NO_MKDOCS_2_WARNING": "1", "DISABLE_MKDOCS_2_WARNING": "true",
       "PYTHONPATH": str(ROOT)}


def _build(config: Path, site: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                           str(config), "-d", str(site)], capture_output=True, text=True,
                          env=ENV, cwd=config.parent, timeout=300)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    done = _build(ROOT / "mkdocs.yml", out)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


def test_site_builds_strictly(site):
    for page in ("index.html", "tutorial.html", "reference/keys.html", "reference/cli.html",
                 "reference/metrics.html", "reference/genome.html",
                 "reference/api/sim.html"):
        assert (site / page).is_file(), page


def test_a_broken_link_fails_the_build(tmp_path):
    """The strict build turns a link to a missing page into a failure (what CI sees)."""
    shutil.copytree(ROOT / "docs", tmp_path / "docs")
    shutil.copy(ROOT / "mkdocs.yml", tmp_path / "mkdocs.yml")
    for name in ("scripts", "swarm_mj", "experiments"):
        (tmp_path / name).symlink_to(ROOT / name)
    with open(tmp_path / "docs" / "index.md", "a", encoding="utf-8") as fh:
        fh.write("\nSee [a page that does not exist](no-such-page.md).\n")
    done = _build(tmp_path / "mkdocs.yml", tmp_path / "site")
    assert done.returncode != 0
    assert "no-such-page.md" in done.stderr


def test_key_reference_page_equals_the_code(tmp_path, site):
    from swarm_mj.config.reference import key_reference_markdown
    from swarm_mj.config.schema import SCHEMA

    subprocess.run([sys.executable, str(ROOT / "scripts" / "gen_docs.py"), str(tmp_path)],
                   check=True, env=ENV, cwd=ROOT)
    page = (tmp_path / "reference" / "keys.md").read_text(encoding="utf-8")
    assert page == key_reference_markdown() + "\n"
    html = (site / "reference" / "keys.html").read_text(encoding="utf-8")
    for section, keys in SCHEMA.items():
        for name in keys:
            assert f"<code>{name}</code>" in html, f"{section}.{name}"


def test_cli_reference_lists_every_command_and_option(site):
    import argparse

    from swarm_mj.cli import build_parser

    html = (site / "reference" / "cli.html").read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        assert f'id="{name}"' in html, name
        for action in parser._actions:
            if action.dest == "help":
                continue
            for opt in action.option_strings:
                assert f"<code>{opt}</code>" in html, f"{name} {opt}"


def test_every_metrics_field_of_a_run_is_documented(tmp_path):
    """A short push_box run (goal, object, faults lists) writes every kind of field."""
    from docs_fields import SHAPE_FIELDS, documented

    out = tmp_path / "run"
    done = subprocess.run(
        [sys.executable, "-m", "swarm_mj.cli", "run", "experiments/push_box.toml", "--quiet",
         "--set", "stop.max_time=1", "--out", str(out)],
        capture_output=True, text=True, env=ENV, cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert "centroid_travel_m" in metrics and "killed" in metrics
    assert [k for k in metrics if not documented(k)] == []
    assert [k for k in metrics["shape"] if k not in SHAPE_FIELDS] == []


def test_readme_links_resolve(site):
    """Every relative link of README.md names a file of the repository; a link into the
    manual with an anchor names a heading that the built page has."""
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    assert links
    for link in links:
        if "://" in link:
            continue
        path, _, anchor = link.partition("#")
        assert (ROOT / path).exists(), link
        if anchor and path.startswith("docs/") and path.endswith(".md"):
            html = (site / path[len("docs/"):-3]).with_suffix(".html").read_text("utf-8")
            assert f'id="{anchor}"' in html, link


def test_readme_is_short():
    assert len((ROOT / "README.md").read_text(encoding="utf-8").splitlines()) <= 150
