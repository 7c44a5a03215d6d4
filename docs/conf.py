"""Sphinx configuration: pydata-sphinx-theme, numpydoc docstrings, MyST Markdown pages.

Build with ``uv run sphinx-build -W --keep-going -b html docs docs/_build/html`` (what
``.ci/run`` runs); the site is then ``docs/_build/html/index.html``. The build is offline:
no intersphinx, no remote images, no analytics.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # `solver` from this checkout, whatever is installed

import solver  # noqa: E402

project = "imu-alignment"
author = "the imu-alignment authors"
copyright = "the imu-alignment authors, MIT licence"
version = release = solver.__version__

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# A bare code block is program output (a CLI display), not Python: no colours in it.
highlight_language = "none"
# The screenshots live beside the pages (tests write them here with --update-screenshots).
exclude_patterns = ["_build", "_templates", "**/.ipynb_checkpoints"]
templates_path = ["_templates"]

# MyST: headings get anchors so pages can link to a section (`page.md#section`).
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]

# The API reference: one generated page per public name of `solver` (solver.__all__).
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": False}
# The docstrings give each parameter's form; numpy's expanded ArrayLike union would bury it.
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "pydata_sphinx_theme"
html_title = "imu-alignment"
html_static_path: list[str] = []
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 5,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False
# The Markdown pages have no sub-pages: no empty left sidebar on them (the API pages keep it).
html_sidebars = {page.stem: [] for page in Path(__file__).parent.glob("*.md")}
