"""The preset selector's state: which preset applies, "(custom)" once a control leaves it.

"Default" is a preset like the others and is what the page opens on; "(custom)" is an
option only once a control has left a preset, whose text then gives way to a note
saying what changed.  The selector cannot send the option already selected, so
"Reload the preset" (and "Reset to default") reload it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..scenario.flown import FlownCase
from ..scenario.params import PHYSICS_KEYS, Params
from ..scenario.presets import APOLLO16, CHOICES, DEFAULT, Preset, preset
from ..text.presets import LEFT_FLOWN, LEFT_OPENED, left_note, link_markdown, preset_markdown
from ..text.words import clip, code
from .controls import Controls

CUSTOM = "(custom)"


class PresetSelector:
    """The "Preset" dropdown and its text, kept true to the controls."""

    def __init__(
        self,
        dropdown: Any,
        text: Any,
        controls: Controls,
        apply: Callable[[Params], None],
        *,
        link_text: Any = None,
        base_url: str | None = None,
    ) -> None:
        self.dropdown = dropdown
        self.link_text = link_text
        self.base_url = base_url
        self.text = text
        self.controls = controls
        self._apply = apply
        self.last = DEFAULT.name
        """The preset chosen last ("Reload the preset" reloads it)."""
        self.opened: Preset | None = None
        """Readings opened in this tab, an option of the selector once opened."""

    def choices(self) -> tuple[str, ...]:
        return CHOICES if self.opened is None else (*CHOICES, self.opened.name)

    def _preset(self, name: str) -> Preset:
        return self.opened if self.opened is not None and name == self.opened.name else preset(name)

    def flown(self) -> FlownCase | None:
        """The readings shown as measured, if the selected preset is readings (Apollo 16's,
        or a file's), else None: a simulation."""
        name = self.dropdown.value
        if name == CUSTOM or name not in self.choices():
            return None
        return self._preset(name).flown

    def open(self, readings: Preset) -> None:
        """Add readings opened from a file as an option, and show them."""
        self.opened = readings
        self.load(readings.name)

    def control_set(self, key: str) -> None:
        """A control changed: a scenario control leaves the preset, a view control does not."""
        name = self.dropdown.value
        if key not in PHYSICS_KEYS or name == CUSTOM:
            return
        opened = self.opened is not None and name == self.opened.name
        shown = code(name) if opened else name  # a file's name: shown, never rendered
        text = left_note(self.controls.label(key), shown)
        if name == APOLLO16:  # the flown readings cannot follow a control
            text += " " + LEFT_FLOWN.removeprefix("*(custom):* ")
        elif opened:
            text += " " + LEFT_OPENED.format(name=shown)
        self.text.content = text
        self.last = name
        self._link(None)
        self._select(CUSTOM, (*self.choices(), CUSTOM))

    def chosen(self) -> None:
        """The dropdown's value changed (a client's choice: checked here)."""
        name = self.dropdown.value
        if name not in self.choices():
            if name != CUSTOM:
                self.controls.note(f"preset: refused {clip(name)}")
                self.dropdown.value = CUSTOM if CUSTOM in self.dropdown.options else self.last
            return
        if not self.controls.suspended:
            self.load(name)

    def reload(self, default: bool) -> None:
        """ "Reset to default", or "Reload the preset": the one selected or last left."""
        self.load(DEFAULT.name if default else self.last)

    def load(self, name: str, note: str | None = None) -> None:
        """Set every control to preset ``name``'s scenario and show its text (after
        ``note``, markdown: why this preset and not the one a link named)."""
        p = self._preset(name)
        self.last = name
        self._select(name, self.choices())
        text = preset_markdown(p)
        self.text.content = text if note is None else f"{note}\n\n{text}"
        self._link(p)
        self._apply(p.params())

    def show_link(self) -> None:
        """The link line for the preset selected now."""
        name = self.dropdown.value
        self._link(None if name == CUSTOM else self._preset(name))

    def _link(self, p: Preset | None) -> None:
        if self.link_text is not None:
            self.link_text.content = link_markdown(self.base_url, p if p and p.slug else None)

    def _select(self, name: str, options: tuple[str, ...]) -> None:
        self.controls.suspended += 1  # no callback of ours for this
        try:
            if name in self.dropdown.options:
                self.dropdown.value = name
                self.dropdown.options = options
            else:
                self.dropdown.options = options
                self.dropdown.value = name
        finally:
            self.controls.suspended -= 1
