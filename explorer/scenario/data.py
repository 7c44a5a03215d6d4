"""The explorer's data files, read as the ``explorer`` package's resources.

``explorer/data/`` holds the crews' flown readings (``flown/*.json``, ``imu-solve``
inputs) and the Apollo 11 computer's star catalogue (``apollo_stars.csv``).  They are
package data: the wheel carries them, and :func:`importlib.resources.files` finds them
wherever the package is, installed or in the repository.
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any


def text(*parts: str) -> str:
    """The text of ``explorer/data/<parts...>``."""
    return resources.files("explorer").joinpath("data", *parts).read_text(encoding="utf-8")


def flown_document(name: str) -> dict[str, Any]:
    """The decoded JSON of the flown file ``explorer/data/flown/<name>``."""
    doc = json.loads(text("flown", name))
    assert isinstance(doc, dict), name
    return doc
