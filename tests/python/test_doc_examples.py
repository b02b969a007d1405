"""Every ```python block of docs/*.md and README.md runs as written (issue: the Python
pages' examples are tested). Each runs in a fresh namespace, from a temporary folder that
holds the project's worlds/ (so "worlds/paper.yaml" and "out/..." work as the pages
write them)."""
import os
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]


def blocks():
    for page in PAGES:
        text = page.read_text()
        for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
            line = text.count("\n", 0, m.start()) + 1
            yield pytest.param(m.group(1), id="%s:%d" % (page.name, line))


EXAMPLES = list(blocks())


def test_the_pages_have_python_examples():
    assert len(EXAMPLES) >= 5


@pytest.mark.parametrize("code", EXAMPLES)
def test_example_runs(code, tmp_path, monkeypatch):
    os.symlink(ROOT / "worlds", tmp_path / "worlds")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "<docs example>", "exec"), {"__name__": "__doc_example__"})

