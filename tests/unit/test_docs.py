"""Everything the code, the case files and the docs cite lives in the repository (issue 17): each
`docs/*.md` named anywhere exists, and each section of `docs/theory.md` cited by number is one of
its headings."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CITING = [
    "README.md",
    "cases",
    "python/slosh",
    "tests",
    "docs",
    "benchmarks",
    "crates/mps-core/src",
    "crates/mps-py/src",
]
SUFFIXES = {".md", ".py", ".pyi", ".rs", ".yaml"}


def citing_texts():
    for entry in CITING:
        path = ROOT / entry
        for f in [path] if path.is_file() else sorted(path.rglob("*")):
            if f.suffix in SUFFIXES and f.is_file():
                yield f, f.read_text(encoding="utf-8")


def test_every_cited_doc_exists():
    missing = {
        f"{f.relative_to(ROOT)}: {name}"
        for f, text in citing_texts()
        for name in re.findall(r"\bdocs/[A-Za-z0-9_]+\.md\b", text)
        if not (ROOT / name).is_file()
    }
    assert not missing, sorted(missing)


def test_every_cited_theory_section_is_a_heading():
    headings = set(
        re.findall(
            r"^#{2,3} (\d+(?:\.\d+)?)[. ]", (ROOT / "docs" / "theory.md").read_text(encoding="utf-8"), re.MULTILINE
        )
    )
    cited = re.compile(r"theory\.md,? (?:sections? )?(\d+(?:\.\d+)?)(?: and (\d+(?:\.\d+)?))?")
    missing = {
        f"{f.relative_to(ROOT)}: {number}"
        for f, text in citing_texts()
        for m in cited.finditer(text)
        for number in m.groups()
        if number and number.rstrip(".") not in headings
    }
    assert headings >= {"1", "2", "3", "1.2", "2.7", "3.4"}, sorted(headings)
    assert not missing, sorted(missing)


def test_the_licence_and_the_citation_ship_and_cite_the_seed_paper():
    # Issue 20: a LICENSE for the MIT the metadata names, and a CITATION.cff that cites the method's paper.
    import yaml

    assert "MIT License" in (ROOT / "LICENSE").read_text(encoding="utf-8")
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert citation["license"] == "MIT" and citation["cff-version"] == "1.2.0"
    paper = citation["references"][0]
    assert paper["title"] == "Numerical simulations of multi-layer-liquid sloshing by multiphase MPS method"
    assert [a["family-names"] for a in paper["authors"]] == ["Wen", "Zhao", "Wan"] and paper["year"] == 2021


def nav_pages(entry) -> list[str]:
    """The pages a mkdocs.yml nav entry names, its sections' included."""
    if isinstance(entry, str):
        return [entry]
    values = entry.values() if isinstance(entry, dict) else entry
    return [page for value in values for page in nav_pages(value)]


def test_every_docs_page_is_in_the_sites_nav():
    # A page left out of mkdocs.yml's nav is built but linked from nowhere: every docs/*.md is in it.
    import yaml

    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    pages = sorted(p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md"))
    listed = nav_pages(config["nav"])
    assert sorted(listed) == pages and len(set(listed)) == len(listed), listed


SNIPPET = re.compile(r'^--8<-- "([^":]+)(?::([a-z]+))?"$', re.MULTILINE)
"""A docs page's inclusion of a file, or of one section of it (pymdownx.snippets)."""


def test_every_readme_section_is_on_the_site_and_every_included_section_is_marked():
    # The site includes the README's sections rather than copying them: each section it asks for is
    # marked in the README, start and end, and each section marked there is on some page.
    included = {
        m.groups() for page in (ROOT / "docs").glob("*.md") for m in SNIPPET.finditer(page.read_text(encoding="utf-8"))
    }
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    starts = re.findall(r"^<!-- --8<-- \[start:([a-z]+)\] -->$", readme, re.MULTILINE)
    ends = re.findall(r"^<!-- --8<-- \[end:([a-z]+)\] -->$", readme, re.MULTILINE)
    assert starts == ends and len(set(starts)) == len(starts), (starts, ends)
    assert {section for file, section in included if file == "README.md"} == set(starts)
    assert all((ROOT / file).is_file() for file, _ in included), included
