"""The documentation: a short README, generated sections where their producers write them,
the conventions page that the code cites, and links that resolve."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ansmc.readme import link_prefix, replace_sections

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(DOCS.glob("*.md"))]

#: Where each generated section lives: the page its producer is pointed at
#: (``--readme`` of the command, or the path hard-wired in ``benchmarks/``).
SECTIONS = {
    "verify-figures": "docs/verification.md",      # benchmarks/derive_verify.py --readme
    "bench-derive": "docs/benchmarks.md",          # benchmarks/derive_verify.py --readme
    "bench-generate": "docs/benchmarks.md",        # benchmarks/generate.py --readme
    "bench-backends": "docs/benchmarks.md",        # ansmc bench --readme docs/benchmarks.md
    "bench-commands": "docs/benchmarks.md",        # benchmarks/commands.py --readme
    "bench-timeline": "docs/benchmarks.md",        # benchmarks/timeline.py --readme
    "reproduction-report": "docs/reproduction.md",  # ansmc report --readme ... --readme ...
    "lyapunov": "docs/lyapunov.md",                # ansmc report --readme ... --readme ...
    "certificate": "docs/lyapunov.md",             # ansmc lyapunov-map --readme ... --readme ...
    "lyapunov-map": "docs/lyapunov_map.md",        # ansmc lyapunov-map --readme ... --readme ...
    "certificate-summary": "README.md",            # ansmc lyapunov-map ... --readme README.md (issue 20's side by side)
    "robustness": "docs/robustness.md",            # benchmarks/sweep.py --readme, ansmc sweep --readme
    "mcu": "docs/firmware.md",                     # ansmc mcu --readme docs/firmware.md
    "identification": "docs/identification.md",    # benchmarks/identify.py --readme
    "identification-control": "docs/identification.md",  # benchmarks/identify.py --readme
}

#: Text files that may cite the conventions.
CITING = [ROOT / "README.md", *[p for d in ("src", "tests", "notebooks", "docs", "examples", "benchmarks",
                                            "firmware", "generated")
                                for p in sorted((ROOT / d).rglob("*"))
                                if p.suffix in {".py", ".md", ".ipynb", ".toml", ".c", ".h", ".txt"}
                                and "_build" not in p.parts and "_output" not in p.parts]]


def test_readme_is_short() -> None:
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 200, f"README.md has {len(lines)} lines; move reference text to a page under docs/"


def test_generated_sections_live_on_their_pages() -> None:
    begin = re.compile(r"^<!-- BEGIN ([\w-]+) -->$", re.M)
    found: dict[str, list[str]] = {}
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for name in begin.findall(text):
            found.setdefault(name, []).append(page.relative_to(ROOT).as_posix())
            assert f"<!-- END {name} -->" in text, f"{page}: section {name} has no END marker"
    assert found == {name: [page] for name, page in SECTIONS.items()}


def test_benchmark_scripts_write_the_pages_that_hold_their_sections() -> None:
    for script, names in {"derive_verify.py": ("bench-derive", "verify-figures"),
                          "generate.py": ("bench-generate",), "sweep.py": ("robustness",),
                          "commands.py": ("bench-commands",), "timeline.py": ("bench-timeline",)}.items():
        source = (ROOT / "benchmarks" / script).read_text(encoding="utf-8")
        assert "README.md" not in source, f"benchmarks/{script} still names README.md"
        for name in names:
            page = Path(SECTIONS[name]).name
            assert f'"{page}"' in source, f"benchmarks/{script} does not write {SECTIONS[name]}"


def _conventions_sections() -> dict[int, str]:
    text = (DOCS / "conventions.md").read_text(encoding="utf-8")
    return {int(n): title for n, title in re.findall(r"^## (\d+)\. (.+)$", text, re.M)}


def test_conventions_page_is_numbered() -> None:
    sections = _conventions_sections()
    assert sorted(sections) == list(range(1, len(sections) + 1)) and len(sections) >= 8, sections


def test_citations_point_at_the_conventions_page() -> None:
    """Every "conventions §N" names a section of docs/conventions.md; nothing cites the old developers' file."""
    sections = _conventions_sections()
    old = re.compile(r"\b" + "SP" + r"EC\b")  # spelt in two pieces so that this file does not match
    cited = re.compile(r"[Cc]onventions §(\d+)((?:[-/]§\d+)*)")
    citations = 0
    for path in CITING:
        text = path.read_text(encoding="utf-8", errors="replace")
        hits = [m.group(0) for m in old.finditer(text)]
        assert not hits, f"{path.relative_to(ROOT)} cites {hits[0]!r}: cite docs/conventions.md as 'conventions §N'"
        for m in cited.finditer(text):
            numbers = [int(m.group(1)), *map(int, re.findall(r"\d+", m.group(2)))]
            assert all(n in sections for n in numbers), f"{path.relative_to(ROOT)}: {m.group(0)} has no section"
            citations += 1
    assert citations >= 40


def test_local_links_resolve() -> None:
    link = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
    for page in [*PAGES, ROOT / "benchmarks" / "README.md", ROOT / "notebooks" / "README.md"]:
        for target in link.findall(page.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+://", target):
                continue
            assert (page.parent / target).exists(), f"{page.relative_to(ROOT)} links to missing {target}"


def test_replace_sections_changes_nothing_when_a_section_is_missing(tmp_path: Path) -> None:
    a, b = tmp_path / "a.md", tmp_path / "b.md"
    a.write_text("x\n<!-- BEGIN one -->\nold\n<!-- END one -->\n")
    b.write_text("<!-- BEGIN two -->\nold\n<!-- END two -->\n")
    with pytest.raises(ValueError, match="no section <!-- BEGIN three -->"):
        replace_sections([a, b], {"one": "new", "three": "new"})
    assert "old" in a.read_text()
    assert replace_sections([a, b], {"one": "1", "two": "2"}) == [a, b]
    assert a.read_text() == "x\n<!-- BEGIN one -->\n1\n<!-- END one -->\n"
    assert b.read_text() == "<!-- BEGIN two -->\n2\n<!-- END two -->\n"


def test_link_prefix_is_relative_to_the_page(tmp_path: Path) -> None:
    assert link_prefix(tmp_path / "docs" / "robustness", tmp_path / "docs" / "robustness.md") == "robustness/"
    assert link_prefix(tmp_path / "results" / "sweep", tmp_path / "docs" / "robustness.md") == "../results/sweep/"
