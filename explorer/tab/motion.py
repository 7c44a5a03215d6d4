"""One tab's animations on screen: the maneuver, the torquing, a walk-through step's move.

:mod:`explorer.scenario.animations` yields the poses; :class:`Motion` puts them on the scene one a
frame and stops as soon as a newer request waits (``busy``), so a slider is
never kept waiting by an animation.  Each method says whether it ran to the end.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from typing import Any

from ..scenario import animations
from ..scenario.gimbal_pose import pose_in_flight
from ..scenario.params import Params
from ..scenario.stars import StarView
from ..scenario.tour import Kind, Step
from ..scenario.view import DockedView
from ..scene.exaggeration import exaggerated
from ..scene.gimbal_scene import GimbalScene, Imu
from ..scene.sky_scene import SkyScene
from ..scene.stack import StackScene


class Motion:
    def __init__(
        self,
        stack: StackScene,
        stars: SkyScene,
        closeup: GimbalScene,
        busy: Callable[[], bool],
    ) -> None:
        self.stack = stack
        self.stars = stars
        self.closeup = closeup
        self.busy = busy

    def _fly(self, view: DockedView, b_csm: Any, b_lm: Any) -> None:
        """One frame of a maneuver: the stack, and the close-up's gimbals when it is shown."""
        self.stack.pose_stack(b_csm, b_lm)
        if self.closeup.root.visible:
            r = view.readings
            poses = {
                Imu.CSM: pose_in_flight(b_csm, r.refsmmat_csm),
                Imu.LM: pose_in_flight(b_lm, r.refsmmat_lm),
            }
            self.closeup.show(poses, None)

    def _paced(self, poses: Iterator[Any]) -> Iterator[Any]:
        """One pose a frame; stops early when a newer request waits."""
        for pose in poses:
            if self.busy():
                return
            yield pose
            time.sleep(animations.FRAME_SECONDS)

    def play(self, view: DockedView) -> None:
        """Fly the stack from attitude 1 to 2 (to 3, or to k for least squares), each leg
        about its own axis, and pause at the end."""
        r = view.readings
        legs = len(r.csm_gimbals) - 1 if view.lsq_selected else 2 if view.mode == 1 else 1
        for b_csm, b_lm in self._paced(animations.maneuver(r, legs)):
            self._fly(view, b_csm, b_lm)
        if not self.busy():
            time.sleep(0.5)

    def maneuver_leg(self, view: DockedView, step: Step) -> None:
        """A walk-through maneuver step: fly the stack to its attitude."""
        assert step.kind is Kind.MANEUVER
        for b_csm, b_lm in self._paced(animations.maneuver(view.readings, 1, step.index - 2)):
            self._fly(view, b_csm, b_lm)

    def torque(self, view: DockedView, p: Params, conventional: bool) -> bool:
        """Turn the LM triad about its Y, then Z, then X gyro axis by the chosen solution,
        then grow its error to the drawn exaggeration.  True if it ran to the end."""
        if conventional:
            angles = None if view.conventional is None else view.conventional.torquing
        else:
            angles = view.eigen_torquing  # least squares' when it is the method
        if angles is None:
            return False
        r = view.readings
        self.stack.pose_lm_platform(r.refsmmat_lm)
        last = r.refsmmat_lm
        for m in self._paced(animations.torque(r.refsmmat_lm, angles)):
            self.stack.pose_lm_platform(m)
            last = m
        if self.busy():
            return False
        des = r.refsmmat_lm_desired
        for f in self._paced(animations.frames(0.5)):
            self.stack.pose_lm_platform(exaggerated(last, des, 1 + f * (p.exaggeration - 1))[0])
        return True

    def torque_stars(self, star: StarView) -> bool:
        """Turn the two-star tab's present platform by the 1972 solution."""
        if star.solution is None:
            return False
        for m in self._paced(animations.torque(star.refsmmat_present, star.solution.torquing)):
            self.stars.pose_present(m)
        return not self.busy()
