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
    "sphinx.ext.intersphinx",
]

# Links to numpy's and Python's documentation, from inventories stored here: never fetched.
intersphinx_mapping = {
    "python": ("https://docs.python.org/3.11/", "inventories/python-3.11.inv"),
    "numpy": ("https://numpy.org/doc/stable/", "inventories/numpy.inv"),
}

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# A bare code block is program output (a CLI display), not Python: no colours in it.
highlight_language = "none"
# The screenshots live beside the pages (tests write them here with --update-screenshots).
exclude_patterns = ["_build", "_templates", "inventories", "**/.ipynb_checkpoints"]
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
# The types of Parameters, Returns and Attributes link to numpy's and Python's pages (and to
# ours); a word with no alias (shape, of, optional) stays text.
numpydoc_xref_param_type = True
numpydoc_xref_ignore = "all"
numpydoc_xref_aliases = {
    "ndarray": "numpy.ndarray",
    "array_like": ":term:`numpy:array_like`",
    "float64": "numpy.float64",
    "int64": "numpy.int64",
    "bool": ":class:`python:bool`",
    "float": ":class:`python:float`",
    "int": ":class:`python:int`",
    "str": ":class:`python:str`",
    "tuple": ":class:`python:tuple`",
    "dict": ":class:`python:dict`",
    "list": ":class:`python:list`",
    "callable": ":func:`python:callable`",
    "Generator": "numpy.random.Generator",
    "Executor": "concurrent.futures.Executor",
    "concurrent.futures.Executor": "concurrent.futures.Executor",
    "DispersionProblem": "solver.DispersionProblem",
    "Dispersion": "solver.Dispersion",
    "Method": "solver.Method",
    "PlanMode": "solver.PlanMode",
    "PredictedError": "solver.PredictedError",
    "StarSolution": "solver.StarSolution",
    "TransferSolution": "solver.TransferSolution",
    "DockedSolution": "solver.DockedSolution",
    "LeastSquaresSolution": "solver.LeastSquaresSolution",
    "ManeuverPlan": "solver.ManeuverPlan",
    "Reason": "solver.Reason",
    "Warn": "solver.Warn",
}

html_theme = "pydata_sphinx_theme"
html_title = "imu-alignment"
# fit.css: the summary tables wrap instead of scrolling at 1280 px (tests/test_site_fit.py).
html_static_path = ["_static"]
html_css_files = ["fit.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    # Four page links, "More" and the search icon fit one row at 1280 px; five and the
    # search field wrapped onto a second row.
    "header_links_before_dropdown": 4,
    "navbar_persistent": ["search-button"],
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False
# The Markdown pages have no sub-pages: no empty left sidebar on them (the API pages keep it).
html_sidebars = {page.stem: [] for page in Path(__file__).parent.glob("*.md")}
