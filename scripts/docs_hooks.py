"""MkDocs hooks of the manual (``mkdocs.yml``: ``hooks``).

The package's docstrings use Sphinx roles (``:class:`~swarm_mj.sim.Trial```); mkdocstrings
renders them as text, so ``:class:`` would show before every name. This hook turns each
into plain code, with the ``~`` form shortened to its last name as Sphinx does.
"""

from __future__ import annotations

import re

_ROLE = re.compile(r":(?:class|func|meth|mod|data|attr|exc|obj):<code>(~?)([\w.]+)</code>")


def _plain(match: re.Match) -> str:
    name = match.group(2).rsplit(".", 1)[-1] if match.group(1) else match.group(2)
    return f"<code>{name}</code>"


def on_page_content(html: str, **kwargs) -> str:
    return _ROLE.sub(_plain, html)
