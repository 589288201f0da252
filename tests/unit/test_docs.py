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
