"""The parts of one tab that its worker's actions work with, built by the session.

One frozen record, so that :class:`~explorer.tab.actions.Actions` needs nothing of the
session that builds it (and the session nothing of the actions but their methods).
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from typing import Any

from ..scenario.stars import Star
from ..scene.gimbal_scene import GimbalScene
from ..scene.sky_scene import SkyScene
from ..scene.stack import StackScene
from .camera import TabCamera
from .controls import Controls
from .drawing import Drawing
from .motion import Motion
from .panel import Panel
from .selector import PresetSelector
from .state import TabState


@dataclass(frozen=True)
class Parts:
    """One tab's parts: ``busy()`` says a newer request waits; ``atomic()`` is viser's
    ``atomic`` of whoever receives the tab's messages; ``download(name, data)`` sends a file
    to the tab's browser (None: no browser)."""

    controls: Controls
    state: TabState
    panel: Panel
    presets: PresetSelector
    draw: Drawing
    motion: Motion
    stack: StackScene
    sky: SkyScene
    closeup: GimbalScene
    camera: TabCamera
    catalog: list[Star]
    busy: Callable[[], bool]
    atomic: Callable[[], AbstractContextManager[Any]]
    download: Callable[[str, bytes], None] | None
