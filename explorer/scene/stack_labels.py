"""The docked scene's labels: each shown object named beside the tips of its axes (or
along its axis), and the one exaggeration caption beside the LM IMU.

:class:`~explorer.scene.label_layer.LabelLayer` then finds each label its room on screen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..scenario.tour import EIGEN_AXES, Obj
from ..scenario.view import DockedView
from .exaggeration import EXAGGERATION_CAP_DEG
from .label_layer import LabelLayer
from .stack_objects import AXIS_ARROWS, Vehicle

FloatArray = npt.NDArray[np.float64]

CAPTION = "caption"
"""The exaggeration caption's label key (beside the LM IMU)."""
AXIS_LABEL_AT = (13.0, 11.5, 10.0, 8.5, 7.0, 5.5, 4.0)
"""Where along an eigen axis (m from the stack's centre) its label may sit, best first."""
TRIAD_LENGTH = {
    Obj.CSM_PLATFORM: 3.6,
    Obj.LM_PLATFORM: 3.6,
    Obj.LM_DESIRED: 4.6,
    Obj.EIGEN_RESULT: 5.2,
    Obj.CONVENTIONAL_RESULT: 5.2,
    Obj.FRAME: 8.0,
}
"""Axis length of each labelled triad, m: its label sits beside an axis tip."""


def _fixed(a: FloatArray) -> FloatArray:
    a.flags.writeable = False  # every draw shares it
    return a


_TIPS = {obj: _fixed(n * np.eye(3)[[2, 0, 1]]) for obj, n in TRIAD_LENGTH.items()}
"""Each triad's tips, Z first (where its label may sit), in its own frame."""
_ALONG = {
    sign: _fixed(np.array([(sign * t, 0.0, 0.0) for t in AXIS_LABEL_AT])) for sign in (1.0, -1.0)
}
"""Where along an eigen axis its label may sit: the head (+1) or the tail (-1)."""
_ORIGIN, _WORLD, _NB_TIPS = _fixed(np.zeros(3)), _fixed(np.eye(3)), _fixed(1.6 * np.eye(3))


@dataclass(frozen=True)
class StackPose:
    """Where the stack stands: each IMU's position (m, world) and each vehicle's NB
    matrix (inertial to body, 3x3)."""

    p_csm: FloatArray
    p_lm: FloatArray
    b_csm: FloatArray
    b_lm: FloatArray


class StackLabels:
    """The docked scene's labels, by :class:`Obj` and :class:`Vehicle` key, in ``layer``."""

    def __init__(self, layer: LabelLayer) -> None:
        self.layer = layer
        # The labels, in the order they get the best places on screen.
        for key, parent in (
            (Obj.CSM_PLATFORM.value, "/docked/platform/csm"),
            (Obj.LM_PLATFORM.value, "/docked/platform/lm"),
            (Obj.LM_DESIRED.value, "/docked/platform/lm_desired"),
            (Obj.EIGEN_RESULT.value, "/docked/platform/eigen_result"),
            (Obj.CONVENTIONAL_RESULT.value, "/docked/platform/conventional_result"),
            (CAPTION, "/docked/caption"),
            *((a.obj.value, f"/docked/eigen/{a.obj.value}") for a in AXIS_ARROWS),
            (Obj.FRAME.value, "/docked/eigen/frame"),
            (Vehicle.CSM_NB.value, "/docked/nb/csm"),
            (Vehicle.LM_NB.value, "/docked/nb/lm"),
        ):
            layer.add(key, parent)

    def objects(
        self,
        shown: set[Obj],
        frames: dict[Obj, FloatArray],
        view: DockedView,
        lm_label: str,
        show_nb: bool,
        pose: StackPose,
    ) -> None:
        """Each shown object's label, beside the tips of its axes (or along its axis)."""
        at = {Obj.CSM_PLATFORM: pose.p_csm, Obj.FRAME: 0.5 * (pose.p_csm + pose.p_lm)}
        texts = {
            Obj.CSM_PLATFORM: "CSM platform",
            Obj.LM_PLATFORM: lm_label,
            Obj.LM_DESIRED: "desired",
            Obj.EIGEN_RESULT: "eigen result",
            Obj.CONVENTIONAL_RESULT: "conventional result",
            Obj.FRAME: "eigen frame (N in CSM axes, M in LM axes; eqs 8-11)",
        }
        for arrow in AXIS_ARROWS:
            who = "LM" if arrow.lm else "CSM"
            second = arrow.index == 1 and view.mode == 2  # mode 2: the docked X axis
            texts[arrow.obj] = f"docked X ({who})" if second else arrow.label
        for obj, text in texts.items():
            if obj not in shown:
                self.layer.hide(obj.value)
                continue
            if obj in EIGEN_AXES:
                # Along the axis, as far out as the window allows: CSM's at the head, LM's
                # at the tail, so the two never start at the same point.
                tips = _ALONG[-1.0 if obj in (Obj.RV1_LM, Obj.RV2_LM) else 1.0]
                self.layer.show(obj.value, text, frames[obj], _ORIGIN, tips)
            else:
                self.layer.show(obj.value, text, frames[obj], at.get(obj, pose.p_lm), _TIPS[obj])
        for v, name, b, p in (
            (Vehicle.CSM_NB, "CSM NB", pose.b_csm, pose.p_csm),
            (Vehicle.LM_NB, "LM NB", pose.b_lm, pose.p_lm),
        ):
            if show_nb:
                self.layer.show(v.value, name, b.T, p, _NB_TIPS)
            else:
                self.layer.hide(v.value)

    def caption(
        self,
        exaggeration: float,
        factors: dict[str, float],
        flown: bool,
        shown: bool,
        pose: StackPose,
    ) -> None:
        """One caption beside the LM IMU: the exaggeration, and every factor the cap cut."""
        if not shown:
            self.layer.hide(CAPTION)
            return
        what = "turns and splits" if flown else "errors"  # flown: no truth, so no errors
        if exaggeration == 1:
            text = f"{what} drawn at true size"
        else:
            text = f"{what} drawn x{exaggeration:g}"
            capped = [f"{name} x{k:.0f}" for name, k in factors.items() if k < exaggeration - 0.5]
            if capped:
                text += f"\n{', '.join(capped)}: capped at {EXAGGERATION_CAP_DEG:.0f} deg"
        self.layer.show(CAPTION, text, _WORLD, _ORIGIN, pose.p_lm[None])
