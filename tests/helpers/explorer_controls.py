"""Setting an explorer tab's controls as a client would (the in-process explorer tests;
their ``server`` and ``session`` fixtures are in conftest.py)."""

from __future__ import annotations

from enum import Enum

from explorer.tab.session import Session


def set_values(s: Session, **values: object) -> None:
    """Set controls by key (dropdowns by their label) and wait until the tab has caught up."""
    for key, value in values.items():
        if key in ("attitude", "x_axis_attitude", "lsq_attitudes"):
            value = str(value)
        if isinstance(value, Enum):
            value = value.value  # the dropdown's label
        s.controls.handles[key].value = value
    assert s.wait_idle()


def record_stack_poses(s: Session, monkeypatch) -> list:
    """From now on, every CSM attitude the tab draws the stack at (the list fills as it plays)."""
    seen: list = []
    original = s.stack.pose_stack

    def spy(b_csm, b_lm):
        seen.append(b_csm.copy())
        original(b_csm, b_lm)

    monkeypatch.setattr(s.stack, "pose_stack", spy)
    return seen
