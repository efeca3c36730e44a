"""docs/api.md's Python blocks run as written (the worked example is a test)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOC = Path(__file__).parents[2] / "docs" / "api.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)


def test_docs_have_python_blocks() -> None:
    """The worked example is there to run."""
    assert len(BLOCKS) >= 2


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_docs_block_runs(index: int, capsys) -> None:
    """Each block runs without error (its own asserts check the numbers it prints)."""
    exec(compile(BLOCKS[index], f"{DOC}:block{index}", "exec"), {})
    printed = capsys.readouterr().out
    if "baseline" in BLOCKS[index]:
        # the printed lines quoted below the block in the docs
        for line in printed.splitlines():
            assert line in DOC.read_text(encoding="utf-8")
