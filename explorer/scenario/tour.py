""" "Walk through the method": the chosen method's steps, as data.  No solver here.

:func:`steps` lists the steps of the chosen method (mode 1, mode 2, least squares, the
conventional transfer); each says which attitude the stack is drawn at, which scene
objects (:class:`Obj`) it shows, and which animation (if any) leads into it.  The numbers
of each step are :mod:`.walk`'s, their words :mod:`explorer.text.walk`'s.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from enum import Enum

from .params import Method, Params
from .view import DockedView


class Obj(Enum):
    """The docked scene's objects a walk-through step can show (the others are hidden)."""

    CSM_PLATFORM = "csm_platform"
    LM_PLATFORM = "lm_platform"
    LM_DESIRED = "lm_desired"
    EIGEN_RESULT = "eigen_result"
    CONVENTIONAL_RESULT = "conventional_result"
    RV1_CSM = "rv1_csm"
    RV1_LM = "rv1_lm"
    RV2_CSM = "rv2_csm"
    RV2_LM = "rv2_lm"
    FRAME = "frame"


OBJECTS = tuple(Obj)
EIGEN_AXES = frozenset({Obj.RV1_CSM, Obj.RV2_CSM, Obj.RV1_LM, Obj.RV2_LM})
"""The eigen-axis arrows, as each vehicle measures them."""


class Kind(Enum):
    READ = "read"  # read both IMUs at an attitude
    MANEUVER = "maneuver"  # maneuver to the next attitude and read
    AXIS = "axis"  # an eigen axis in each platform
    XAXIS = "xaxis"  # mode 2: the docked X axis as the second axis
    FRAMES = "frames"  # N and M
    A = "a"  # A = N^T M
    ANGLES = "angles"  # the torquing angles
    TORQUE = "torque"  # torque the platform
    OBSERVATIONS = "observations"  # least squares: the k - 1 eigen axes in both platforms
    WEIGHTS = "weights"  # least squares: each observation's weight
    FIT = "fit"  # least squares: B, its SVD, A
    DOCKING = "docking"  # conventional: the nominal docking matrix D
    LM_GIMBALS = "lm_gimbals"  # conventional: the LM gimbals it predicts, and A1


@dataclass(frozen=True)
class Step:
    kind: Kind
    attitude: int  # the attitude the stack is drawn at
    objects: frozenset[Obj]  # the scene objects shown
    index: int = 0  # which attitude or axis (1-based) the step is about


_PLATFORMS = frozenset({Obj.CSM_PLATFORM, Obj.LM_PLATFORM})
_RV1 = frozenset({Obj.RV1_CSM, Obj.RV1_LM})
_LM = frozenset({Obj.LM_PLATFORM, Obj.LM_DESIRED})


TITLES = {
    Method.MODE1: "mode 1",
    Method.MODE2: "mode 2",
    Method.LSQ: "least squares",
    Method.CONVENTIONAL: "conventional transfer",
}
"""How a step's heading names the method walked."""
_RESULTS = _LM | {Obj.EIGEN_RESULT, Obj.CONVENTIONAL_RESULT}


@functools.cache  # a handful of tours, asked for at every draw
def steps(method: Method, lsq_attitudes: int = 3, x_axis_attitude: int = 1) -> tuple[Step, ...]:
    """The tour of the chosen method (least squares: over ``lsq_attitudes`` attitudes; mode
    2: the docked X axis read at ``x_axis_attitude``)."""
    if method is Method.LSQ:
        k = lsq_attitudes
        return (
            Step(Kind.READ, 1, _PLATFORMS, k),
            Step(Kind.OBSERVATIONS, 2, _PLATFORMS | EIGEN_AXES, k),
            Step(Kind.WEIGHTS, 2, _PLATFORMS | EIGEN_AXES, k),
            Step(Kind.FIT, 1, _LM),
            Step(Kind.ANGLES, 1, _LM | {Obj.EIGEN_RESULT}),
            Step(Kind.TORQUE, 1, _RESULTS),
        )
    if method is Method.CONVENTIONAL:
        return (
            Step(Kind.READ, 1, _PLATFORMS, 1),
            Step(Kind.DOCKING, 1, _PLATFORMS),
            Step(Kind.LM_GIMBALS, 1, _LM),
            Step(Kind.ANGLES, 1, _LM | {Obj.CONVENTIONAL_RESULT}),
            Step(Kind.TORQUE, 1, _RESULTS),
        )
    return _eigen_steps(1 if method is Method.MODE1 else 2, x_axis_attitude)


def tour(p: Params) -> tuple[Step, ...]:
    """The walk-through of scenario ``p``'s chosen method."""
    return steps(p.method, p.lsq_attitudes, p.x_axis_attitude)


def _eigen_steps(mode: int, x_axis_attitude: int = 1) -> tuple[Step, ...]:
    """The tour of mode 1 (three attitudes) or mode 2 (two attitudes and the X axis, drawn
    at the attitude it is read at: there the stack lies along it)."""
    out = [
        Step(Kind.READ, 1, _PLATFORMS, 1),
        Step(Kind.MANEUVER, 2, _PLATFORMS, 2),
        Step(Kind.AXIS, 2, _PLATFORMS | _RV1, 1),
    ]
    if mode == 1:
        out += [
            Step(Kind.MANEUVER, 3, _PLATFORMS, 3),
            Step(Kind.AXIS, 3, _PLATFORMS | EIGEN_AXES, 2),
        ]
    else:
        out.append(Step(Kind.XAXIS, x_axis_attitude, _PLATFORMS | EIGEN_AXES, 2))
    last = 3 if mode == 1 else 2
    out += [
        Step(Kind.FRAMES, last, EIGEN_AXES | {Obj.FRAME}),
        Step(Kind.A, last, _LM),
        Step(Kind.ANGLES, last, _LM | {Obj.EIGEN_RESULT}),
        Step(Kind.TORQUE, last, _RESULTS),
    ]
    return tuple(out)


def walk_refusal(view: DockedView) -> str | None:
    """Why the chosen method cannot be walked through for this scenario (None: it can)."""
    p = view.params
    if p.method is Method.CONVENTIONAL:
        return view.conventional_error or (None if view.conventional else "no solution")
    if p.method is Method.LSQ:
        return view.lsq_error or (None if view.lsq else "no solution")
    return view.eigen_error or (None if view.eigen else "no solution")
