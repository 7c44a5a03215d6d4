"""The README is a front door: short, the two commands, and a way to every docs page.

Its examples run in tests/test_docs.py with the pages'.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_quick_start_is_the_explorer_and_the_tests():
    block = README.split("## Quick start", 1)[1]
    commands = re.findall(r"```sh\n(.*?)```", block, re.S)[0].strip().splitlines()
    # The explorer with its runtime dependencies only, then the tests' tools and the suite,
    # exactly as CI runs it; the fast subset is named in the prose after them.
    assert commands == ["uv run --no-dev imu-explorer", "uv run pytest"]
    ci_tests = re.findall(
        r'^"\$\{UV\[@\]\}" run (pytest.*)$', (ROOT / ".ci" / "run").read_text(), re.M
    )
    assert ci_tests == ["pytest"], "CI runs the README's test command"
    prose = block.split("```", 3)[2]
    assert 'uv run pytest -m "not browser and not slow"' in prose, "the fast subset is named"
    assert (ROOT / "docs" / "explorer-1280x800.png").stat().st_size > 20_000


def test_readme_is_at_most_200_lines_and_its_links_reach_pages():
    assert len(README.splitlines()) <= 200
    linked = re.findall(r"\]\(docs/([\w.-]+\.(?:md|rst))", README)
    assert len(set(linked)) >= 12  # "Where things are": one row per topic
    for name in linked:
        assert (ROOT / "docs" / name).is_file(), name


def test_readme_library_example_is_ten_lines_or_fewer():
    blocks = re.findall(r"^```pycon\n(.*?)^```", README, re.S | re.M)
    assert len(blocks) == 1, "one library example"
    inputs = [line for line in blocks[0].splitlines() if line.startswith((">>> ", "... "))]
    assert 5 <= len(inputs) <= 10, inputs


def test_readme_says_how_to_build_the_docs():
    ci = (ROOT / ".ci" / "run").read_text()
    build = re.findall(r"^uv run (sphinx-build .*)$", README, re.M)
    assert build and build[0] in ci
    assert "docs/_build/html/index.html" in README


def test_nothing_points_at_the_shared_folder():
    """Users clone the repository alone: no file may refer to the sibling shared folder."""
    files = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    needle = ".." + "/shared"  # spelled so that this file does not match itself
    hits = [f for f in files if needle in (ROOT / f).read_text(errors="ignore")]
    assert hits == [], hits
