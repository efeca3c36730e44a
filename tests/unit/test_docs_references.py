"""Every theory reference points at the project's own docs/theory.md.

The code and docs cite sections as ``docs/theory.md, "Section"``; a citation of a heading
that does not exist (renamed or mistyped) or of a file the project does not ship is a dead
reference a user cannot follow.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
THEORY = ROOT / "docs" / "theory.md"
#: a citation may wrap over lines (docstrings, ``#`` comments): whitespace and comment
#: markers between the file name and the closing quote are allowed
CITATION = re.compile(r'docs/theory\.md,\s*(?:#:?\s*)?"([^"]+)"')
#: the same citation inside docs/: a relative link, then the section
DOCS_CITATION = re.compile(r'\[theory\.md\]\(theory\.md\),\s*"([^"]+)"')


def _sources() -> list[Path]:
    files = [p for p in (ROOT / "src").rglob("*") if p.suffix in {".py", ".toml", ".json"}]
    files += sorted((ROOT / "docs").glob("*.md"))
    files.append(ROOT / "README.md")
    return sorted(files)


def _headings() -> set[str]:
    text = THEORY.read_text(encoding="utf-8")
    return {m.group(1).strip() for m in re.finditer(r"^#{2,4} (.+)$", text, re.MULTILINE)}


def _normalise(title: str) -> str:
    return " ".join(re.sub(r"\s*#:?\s*", " ", title).split())


@pytest.mark.parametrize("forbidden", ["PHYSICS.md", "../shared"])
def test_no_file_cites_documents_the_project_does_not_ship(forbidden: str) -> None:
    offenders = [
        str(p.relative_to(ROOT)) for p in _sources() if forbidden in p.read_text(encoding="utf-8")
    ]
    assert offenders == []


def test_every_theory_citation_in_src_names_an_existing_heading() -> None:
    headings = _headings()
    cited: dict[str, list[str]] = {}
    for path in (ROOT / "src").rglob("*"):
        if path.suffix not in {".py", ".toml"}:
            continue
        for match in CITATION.finditer(path.read_text(encoding="utf-8")):
            cited.setdefault(_normalise(match.group(1)), []).append(path.name)
    assert cited, "no docs/theory.md citations found: the pattern no longer matches the code"
    missing = {title: files for title, files in cited.items() if title not in headings}
    assert missing == {}


def test_every_theory_citation_in_docs_names_an_existing_heading() -> None:
    headings = _headings()
    missing = {}
    for path in sorted((ROOT / "docs").glob("*.md")):
        for match in DOCS_CITATION.finditer(path.read_text(encoding="utf-8")):
            title = _normalise(match.group(1))
            if title not in headings:
                missing[title] = path.name
    assert missing == {}


def test_theory_cites_the_paper_by_author_title_and_doi() -> None:
    text = THEORY.read_text(encoding="utf-8")
    assert "Haddadpour" in text
    assert "Aeroservoelastic Stability of Supersonic Slender-Body Flight Vehicles" in text
    assert "10.2514/1.13591" in text


def test_the_citation_pattern_rejects_an_unknown_heading() -> None:
    """The checker itself: a made-up section is reported as missing."""
    match = CITATION.search('see docs/theory.md, "No such section" for details')
    assert match is not None
    assert _normalise(match.group(1)) not in _headings()
