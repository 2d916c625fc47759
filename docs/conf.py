"""Sphinx configuration of the ansmc documentation (build: see docs/README.md)."""

from __future__ import annotations

import os
import re
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))
sys.path.insert(0, str(HERE / "_ext"))

from docutils.nodes import make_id  # noqa: E402

import ansmc  # noqa: E402  (after the path, so that the tree being documented is imported)

project = "ansmc"
author = "the ansmc authors"
copyright = "the ansmc authors"
release = version = ansmc.__version__

extensions = [
    "ansmc_api",  # docs/_ext: fails the build when a public name is missing from the API reference
    "myst_nb",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]

# Pages: Markdown (MyST), notebooks from ../notebooks (the symlink docs/notebooks).
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}  # .rst first: autosummary writes its stubs with the first
root_doc = "index"
exclude_patterns = ["_build", "README.md", "notebooks/README.md", "notebooks/_output", "**/.ipynb_checkpoints",
                    "reproduction/report.md"]
templates_path = ["_templates"]

# MyST: the generated reports start their tables at ####, the mcu report at # inside a page.
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header"]

# Notebooks: executed at build time from a clean kernel, cached between builds; what they write
# goes to a temporary folder removed after the build, never into the repository.
nb_execution_mode = os.environ.get("ANSMC_DOCS_EXECUTE", "cache")
nb_execution_cache_path = str(HERE / "_build" / ".jupyter_cache")
nb_execution_timeout = 900
nb_execution_raise_on_error = True
nb_merge_streams = True
# Markdown that a cell displays (Table III, the Lyapunov table) is MyST like the pages, so its pipe
# tables render as tables (the default, CommonMark, has none and shows the pipes as text).
nb_render_markdown_format = "myst"
_NOTEBOOK_OUTPUT = tempfile.TemporaryDirectory(prefix="ansmc-docs-notebooks-")
os.environ.setdefault("ANSMC_NOTEBOOK_OUTPUT", _NOTEBOOK_OUTPUT.name)

# API reference: one page per public module, one per public name, from ``__all__``.
autosummary_generate = True
autosummary_ignore_module_all = False
autosummary_imported_members = True
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "signature"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

html_theme = "pydata_sphinx_theme"
html_title = f"ansmc {release}"
html_theme_options = {"header_links_before_dropdown": 4, "navigation_depth": 2, "show_toc_level": 2, "secondary_sidebar_items": ["page-toc"]}
html_static_path: list[str] = []


# Docstrings are written for help() as much as for this site: |x| there is an absolute value
# or a norm, which reStructuredText would read as a substitution reference. Escape the bars in
# running text (not in inline literals and roles, doctest blocks or literal blocks), so that the
# text shows as written; and make each "conventions §N" a link to that section of the page.
_LITERAL = re.compile(r"(``.*?``|:\w+:`[^`]*`|`[^`]*`)")
_CITATION = re.compile(r"conventions §(\d+)")
_SECTIONS = {int(n): make_id(title) for n, title in
             re.findall(r"^## (\d+)\. (.+)$", (HERE / "conventions.md").read_text(encoding="utf-8"), re.M)}


def _running_text(part: str) -> str:
    part = part.replace("|", r"\|")
    return _CITATION.sub(lambda m: (f"`conventions §{m.group(1)} <../conventions.html#{_SECTIONS[int(m.group(1))]}>`__"
                                    if int(m.group(1)) in _SECTIONS else m.group(0)), part)


def _docstring_text(app, what, name, obj, options, lines: list[str]) -> None:
    literal_indent = None  # indentation of the paragraph that opened a literal block (::)
    in_doctest = False
    for i, line in enumerate(lines):
        stripped, indent = line.strip(), len(line) - len(line.lstrip())
        if literal_indent is not None and stripped and indent <= literal_indent:
            literal_indent = None
        in_doctest = stripped.startswith(">>>") or (in_doctest and bool(stripped))
        if ("|" in line or "§" in line) and literal_indent is None and not in_doctest:
            parts = _LITERAL.split(line)
            lines[i] = "".join(p if k % 2 else _running_text(p) for k, p in enumerate(parts))
        if stripped.endswith("::") and literal_indent is None:
            literal_indent = indent


# Result files that the commands write without a heading get one here, so that they can be pages.
GENERATED_TITLES = {
    "reproduction/lyapunov": "The Lyapunov table (ansmc report)",
    "robustness/summary": "Robustness study (ansmc sweep --preset robustness)",
    "robustness/digital/summary": "Sample period and delay (ansmc sweep --preset digital)",
}


def _title_generated(app, docname: str, source: list[str]) -> None:
    if docname in GENERATED_TITLES:
        source[0] = f"# {GENERATED_TITLES[docname]}\n\n" + source[0]


def setup(app) -> None:
    app.connect("autodoc-process-docstring", _docstring_text, priority=100)
    app.connect("source-read", _title_generated)
