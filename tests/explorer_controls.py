"""Setting an explorer tab's controls as a client would (the in-process explorer tests;
their ``server`` and ``session`` fixtures are in conftest.py)."""

from __future__ import annotations

from enum import Enum

from explorer.session import Session


def set_values(s: Session, **values: object) -> None:
    """Set controls by key (dropdowns by their label) and wait until the tab has caught up."""
    for key, value in values.items():
        if key in ("attitude", "x_axis_attitude", "lsq_attitudes"):
            value = str(value)
        if isinstance(value, Enum):
            value = value.value  # the dropdown's label
        s.handles[key].value = value
    assert s.wait_idle()
