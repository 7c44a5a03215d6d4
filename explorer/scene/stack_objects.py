"""The docked scene's objects by name: the eigen-axis arrows, the nodes only the stack's
attitude moves (enums, never parsed strings).  What a walk-through step shows is the
scenario's :class:`~explorer.scenario.tour.Obj`."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from ..scenario.tour import Obj
from .colours import RV1_CSM, RV1_LM, RV2_CSM, RV2_LM


@dataclass(frozen=True)
class AxisArrow:
    """One eigen-axis arrow: which axis (0: RV1, 1: RV2) as which vehicle measures it."""

    obj: Obj
    index: int
    lm: bool  # measured by the LM (else the CSM)
    colour: tuple[int, int, int]
    radius: float
    label: str


AXIS_ARROWS = (
    AxisArrow(Obj.RV1_CSM, 0, False, RV1_CSM, 0.06, "RV1 (CSM)"),
    AxisArrow(Obj.RV2_CSM, 1, False, RV2_CSM, 0.06, "RV2 (CSM)"),
    AxisArrow(Obj.RV1_LM, 0, True, RV1_LM, 0.035, "RV1 (LM)"),
    AxisArrow(Obj.RV2_LM, 1, True, RV2_LM, 0.035, "RV2 (LM)"),
)
AT_LM_IMU = (Obj.LM_PLATFORM, Obj.LM_DESIRED, Obj.EIGEN_RESULT, Obj.CONVENTIONAL_RESULT)
"""The triads drawn at the LM IMU (they move with the LM)."""
EXAGGERATED = frozenset({Obj.EIGEN_RESULT, Obj.CONVENTIONAL_RESULT, Obj.RV1_LM, Obj.RV2_LM})
"""The objects drawn with their errors exaggerated (the caption says by how much)."""


class Vehicle(Enum):
    """The docked scene's nodes that only the stack's attitude moves."""

    CSM = "csm"
    LM = "lm"
    CSM_NB = "csm_nb"
    LM_NB = "lm_nb"
