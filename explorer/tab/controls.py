"""The controls of one tab: widgets built from :data:`~explorer.scenario.params.SPECS`, and the checks
on every value a client sends.

Values from a client are not trusted: a number that is not finite is refused
(the control goes back to its last good value), one out of range is clamped,
and an unknown dropdown option is refused; each refusal becomes a note for the
readout.  Choices are enums (or indices); the GUI's labels are only labels.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import Any

import viser

from ..scenario.params import SPECS, Params, Spec
from ..text.words import clip


@dataclass(frozen=True)
class Choice:
    """A dropdown's options and the value each stands for."""

    labels: tuple[str, ...]
    values: tuple[Any, ...]

    @classmethod
    def of_enum(cls, enum: type[Enum]) -> Choice:
        return cls(tuple(str(e.value) for e in enum), tuple(enum))

    @classmethod
    def of_ints(cls, values: tuple[int, ...]) -> Choice:
        return cls(tuple(str(v) for v in values), values)

    def label(self, value: Any) -> str:
        return self.labels[self.values.index(value)]


class Controls:
    """The checked values of one tab's widgets.  ``on_set(key)`` runs after a value changed
    (not while :meth:`apply` sets many at once)."""

    def __init__(self, gui: viser.GuiApi, on_set: Callable[[str], None]) -> None:
        self.gui = gui
        self._on_set = on_set
        self._params = Params()
        self._notes: list[str] = []
        self._lock = threading.Lock()
        self.suspended = 0
        self.handles: dict[str, Any] = {}
        """The widget of each control, by its key (a :class:`~explorer.scenario.params.Params`
        field, or a gimbal slider such as ``"mga2"``)."""
        self._choices: dict[str, Choice] = {}
        self._labels: dict[str, str] = {}

    # Building ---------------------------------------------------------------------------------

    def slider(self, key: str, label: str | None = None) -> Any:
        spec = SPECS[key]
        handle = self.gui.add_slider(
            label or spec.label,
            min=spec.lo,
            max=spec.hi,
            step=spec.step,
            initial_value=float(self._params.value(key)),
            hint=spec.hint,
        )
        handle.on_update(lambda _event: self._on_number(spec, handle))
        self.handles[key] = handle
        self._labels[key] = label or spec.label
        return handle

    def dropdown(self, key: str, label: str, choice: Choice, hint: str) -> Any:
        handle = self.gui.add_dropdown(
            label, choice.labels, initial_value=choice.label(self._params.value(key)), hint=hint
        )
        handle.on_update(lambda _event: self._on_choice(key, handle, choice))
        self.handles[key] = handle
        self._choices[key] = choice
        self._labels[key] = label
        return handle

    def checkbox(self, key: str, label: str, hint: str) -> Any:
        handle = self.gui.add_checkbox(
            label, initial_value=bool(self._params.value(key)), hint=hint
        )
        handle.on_update(lambda _event: self.set(key, bool(handle.value)))
        self.handles[key] = handle
        self._labels[key] = label
        return handle

    def label(self, key: str) -> str:
        """The control's name as the panel shows it, with its attitude for a gimbal slider."""
        name = self._labels.get(key, key)
        if key[:3] in ("iga", "mga", "oga") and key[3:].isdigit():
            return f"{name} of attitude {key[3:]}"
        return name

    # Values -------------------------------------------------------------------------------------

    def params(self) -> Params:
        with self._lock:
            return self._params

    def notes(self) -> tuple[str, ...]:
        with self._lock:
            return tuple(self._notes)

    def note(self, text: str) -> None:
        with self._lock:
            self._notes = [*self._notes[-4:], text]

    def bump(self, key: str, step: int = 1) -> None:
        """Add ``step`` to an integer value no widget shows (the noise seed)."""
        with self._lock:
            self._params = self._params.with_(**{key: self._params.value(key) + step})

    def _on_number(self, spec: Spec, handle: Any) -> None:
        value = handle.value
        clamped = spec.clamp(value)
        if clamped is None:
            good = self.params().value(spec.key)
            self.note(f"{spec.label}: refused {clip(value)} (not a finite number); kept {good}")
            handle.value = good  # fires again with a good value, which is then a no-op
            self._on_set("")
            return
        if clamped != value:
            self.note(
                f"{spec.label}: {clip(value)} is outside {spec.lo:g}..{spec.hi:g}; clamped to {clamped:g}"
            )
            handle.value = clamped
        self.set(spec.key, clamped)

    def _on_choice(self, key: str, handle: Any, choice: Choice) -> None:
        value = handle.value
        if value not in choice.labels:
            self.note(f"{key}: refused {clip(value)} (not one of the options)")
            handle.value = choice.label(self.params().value(key))
            self._on_set("")
            return
        self.set(key, choice.values[choice.labels.index(value)])

    def set(self, key: str, value: Any) -> None:
        with self._lock:
            if self._params.value(key) == value:
                return
            self._params = self._params.with_(**{key: value})
        if self.suspended == 0:
            self._on_set(key)

    def apply(self, params: Params) -> None:
        """Set every control to ``params``, and its widget to show it (no ``on_set`` for
        each: the caller asks for the one update)."""
        values = params.values()
        self.suspended += 1
        try:
            with self._lock:
                self._params = params
            for key, handle in self.handles.items():
                choice = self._choices.get(key)
                handle.value = values[key] if choice is None else choice.label(values[key])
        finally:
            self.suspended -= 1
