"""What one tab's panel is built with: the typed registry of its buttons, the callbacks its
widgets call, and the builder that its folders share.

A control (a slider, a dropdown, a checkbox) is :class:`~explorer.tab.controls.Controls`'s,
by its :class:`~explorer.scenario.params.Params` key; a button is a field of
:class:`Buttons`, named for what it does: no string keys.
"""

from __future__ import annotations

from typing import Any, Protocol

import viser

from .controls import Controls
from .worker import Action, Request


class Handlers(Protocol):
    """What the panel's buttons and selectors call (the session)."""

    def request(self, request: Request | Action | str | None = None) -> None: ...

    def on_tab(self, name: str) -> None: ...

    def on_preset(self) -> None: ...

    def reload(self, default: bool) -> None: ...

    def reset_camera(self) -> None: ...

    def on_upload(self, handle: Any) -> None: ...

    def present(self, on: bool) -> None: ...

    def on_css_size(self, value: str) -> None: ...


class Buttons:
    """Every button of one tab's panel, by what it does (each sends its request)."""

    torque: viser.GuiButtonHandle
    play: viser.GuiButtonHandle
    plan: viser.GuiButtonHandle
    walk: viser.GuiButtonHandle
    """Start the walk-through."""
    next: viser.GuiButtonHandle
    back: viser.GuiButtonHandle
    end: viser.GuiButtonHandle
    reseed: viser.GuiButtonHandle
    """A new sample of the readings' noise."""
    dispersion: viser.GuiButtonHandle
    export: viser.GuiButtonHandle
    torque_stars: viser.GuiButtonHandle
    reseed_stars: viser.GuiButtonHandle
    """A new sample of the sighting noise."""
    scenario: viser.GuiButtonGroupHandle
    """"Reset to default" and "Reload the preset"."""


class Builder:
    """What the panel's folders are built with: the GUI, the controls, the buttons, and the
    docked panel's widgets that the walk-through hides while it runs."""

    def __init__(self, gui: viser.GuiApi, controls: Controls, handlers: Handlers) -> None:
        self.gui = gui
        self.controls = controls
        self.handlers = handlers
        self.buttons = Buttons()
        self.outside_walk: list[Any] = []

    def folder(self, label: str, **kwargs: Any) -> Any:
        """A folder of the docked panel that the walk-through hides while it runs."""
        handle = self.gui.add_folder(label, **kwargs)
        self.outside_walk.append(handle)
        return handle

    def button(self, label: str, request: Request, hint: str) -> viser.GuiButtonHandle:
        """A button that sends ``request``."""
        handle = self.gui.add_button(label, hint=hint)
        handle.on_click(lambda _event: self.handlers.request(request))
        return handle
