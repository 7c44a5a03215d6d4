"""The walk-through's folder of one tab's panel: Next, Back and End above the step's text."""

from __future__ import annotations

from ..text.legends import WALK_IDLE
from .widgets import Builder
from .worker import Action, Request


class WalkPanel:
    """The walk-through's folder: Next, Back and End above the step's text.

    While it runs, the rest of the docked panel (``outside``) is hidden, so the buttons
    sit at the top of the panel at every step, whatever the text's length, and come back
    as they were when it ends.
    """

    def __init__(self, build: Builder) -> None:
        self.buttons = b = build.buttons
        self._outside = build.outside_walk
        self._shown: tuple[int | None, int] | None = None
        self._visible_before: list[bool] = []
        with build.gui.add_folder("Walk through the method"):
            b.next = build.button("Next", Request(Action.STEP, step=+1), "the next step")
            b.back = build.button("Back", Request(Action.STEP, step=-1), "the previous step")
            b.end = build.button(
                "End the walk-through",
                Request(Action.STEP, step=None),
                "show the whole panel and scene again",
            )
            self.text = build.gui.add_markdown(WALK_IDLE)
        self.show(None, 1)

    def show(self, step: int | None, count: int) -> None:
        """Back, Next and End enabled where they do something; the rest of the panel hidden
        while a step is shown."""
        if self._shown == (step, count):
            return
        was = None if self._shown is None else self._shown[0]
        self._shown = (step, count)
        b = self.buttons
        b.back.disabled = step is None or step == 0
        b.next.disabled = step is not None and step >= count - 1
        b.end.disabled = step is None
        if (was is None) == (step is None):
            return
        if step is not None:
            self._visible_before = [w.visible for w in self._outside]
            for w in self._outside:
                w.visible = False
        else:
            for w, v in zip(self._outside, self._visible_before, strict=True):
                w.visible = v
