"""MkDocs hook: turn the Sphinx roles of rvcomp's docstrings into API cross-references.

The docstrings use Sphinx roles (``:func:`simulate```, ``:class:`~rvcomp.errors.SolverError```)
that mkdocstrings leaves as text (":func: simulate"). After a page's Markdown is rendered,
each role becomes an optional mkdocs-autorefs reference, qualified with the module whose
documentation it sits in (the nearest preceding module heading), so that it links to the
object's entry when the API reference has one and stays plain code text when not.
"""

from __future__ import annotations

import importlib.util
import re

ROLE = re.compile(
    r":(?:py:)?(func|class|mod|meth|data|attr|exc|obj):<code>~?([\w.]+)(?:\(\))?</code>")
HEADING_ID = re.compile(r'id="(rvcomp(?:\.\w+)*)"')


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False


def _module_positions(html: str) -> list[tuple[int, str]]:
    seen = {}
    positions = []
    for match in HEADING_ID.finditer(html):
        name = match.group(1)
        if name not in seen:
            seen[name] = _is_module(name)
        if seen[name]:
            positions.append((match.start(), name))
    return positions


def _qualified(target: str, module: str | None) -> tuple[str, str | None]:
    if target.startswith("rvcomp"):
        return target, None
    if module is None:
        return f"rvcomp.{target}", None
    # "trajectory.Earth" written inside rvcomp.targeting means rvcomp.models.trajectory.Earth;
    # a bare name is the current module's.
    return f"{module}.{target}", f"rvcomp.{target}"


def on_page_content(html, page, config, files):
    if ":<code>" not in html:
        return html
    modules = _module_positions(html)

    def replace(match: re.Match) -> str:
        target = match.group(2)
        module = None
        for position, name in modules:
            if position > match.start():
                break
            module = name
        identifier, alternative = _qualified(target, module)
        title = target.rsplit(".", 1)[-1] if match.group(0).find("~") >= 0 else target
        slug = f' slug="{alternative}"' if alternative else ""
        return f'<autoref identifier="{identifier}"{slug} optional><code>{title}</code></autoref>'

    return ROLE.sub(replace, html)
