"""The documentation site at 1280 px: the navbar is one row and no table scrolls sideways.

The site is built here with the command of ``.ci/run`` (warnings are errors, offline), into
a temporary folder, then opened in Chromium at 1280 x 800.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WIDTH = 1280
PAGES = ["api.html", "index.html", "getting-started.html", "generated/solver.dispersion.html"]

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            "docs",
            str(out),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return out


MEASURE = """() => {
  const header = document.querySelector('.bd-header');
  const items = [...header.querySelectorAll('.navbar-nav > li, .navbar-persistent--container, .search-button, .theme-switch-button')]
    .filter(e => e.offsetParent !== null).map(e => e.getBoundingClientRect());
  const tables = [...document.querySelectorAll('article table')].map(t => {
    const box = t.closest('.pst-scrollable-table-container') || t.parentElement;
    return {over: box.scrollWidth - box.clientWidth, cls: t.className};
  });
  return {header: header.getBoundingClientRect().height, tops: items.map(r => Math.round(r.top)), tables};
}"""


@pytest.mark.parametrize("page", PAGES)
def test_the_navbar_is_one_row_and_tables_fit(site, browser, page):
    tab = browser.new_page(viewport={"width": WIDTH, "height": 800})
    tab.goto((site / page).as_uri())
    got = tab.evaluate(MEASURE)
    assert len(got["tops"]) >= 4, got
    assert max(got["tops"]) - min(got["tops"]) < 20, f"the navbar wraps: item tops {got['tops']}"
    assert got["header"] < 90, f"the header is {got['header']} px high (one row is about 60)"
    wide = [t for t in got["tables"] if t["over"] > 1]
    assert not wide, f"{page}: tables scroll sideways: {wide}"
    if page == "api.html":
        assert any("autosummary" in t["cls"] for t in got["tables"])
