"""What one tab's worker thread does for each :class:`~explorer.tab.worker.Request`.

:meth:`Actions.serve` takes the tab's parameters, lets the request's action change them once
(a plan, a new noise sample), computes the tab's views once (:class:`~.state.TabState`),
runs the action (study, torque, walk-through step, play, export), draws in one wake-up of
viser's event loop, then lets the labels find room; :meth:`Actions.idle` draws what is shown
at rest (the predicted error, the map) once the controls rest.  Data goes one way: from the
controls through the scenario to the drawing; nothing here sets a widget to make its
callback ask for another update.
"""

from __future__ import annotations

import threading
import time

from ..scenario import study
from ..scenario.gimbal_pose import gimbal_pose
from ..scenario.params import GIMBAL_KEYS, Method, Params
from ..scenario.plan import plan_for
from ..scenario.tour import Kind
from ..scenario.view import DockedView
from ..scene.closeup_layout import layout
from .parts import Parts
from .worker import Action, Request


class _StudyStopped(Exception):
    """A newer request came while the plan's dispersion ran: the study gives way to it."""


class Actions:
    """The worker's side of one tab: every request served on its thread."""

    def __init__(self, parts: Parts) -> None:
        self.parts = parts
        self.drawn = 0
        """How many updates have reached the scene and the readout (the latency benchmark's
        end point; the predicted error and the accuracy map follow)."""
        self._drawn = threading.Condition()
        self._closeup_key: tuple[object, ...] | None = None

    def wait_drawn(self, count: int, timeout: float = 10.0) -> bool:
        """Block until more than ``count`` updates have reached the scene and the readout."""
        deadline = time.monotonic() + timeout
        with self._drawn:
            while self.drawn <= count:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._drawn.wait(left)
        return True

    def serve(self, request: Request) -> bool:
        """Serve one request; True when the predicted error is still to come (at rest)."""
        t, action = self.parts, request.action
        state = t.state
        p = t.controls.params()
        if action is Action.PLAN:
            p = self.plan(p)
        if action is Action.DISPERSION:
            self.study(p)
        if action is Action.RESEED and request.stars:  # the sightings' own sample
            t.controls.bump("star_seed")
            p = p.with_(star_seed=p.star_seed + 1)
        elif action is Action.RESEED:
            t.controls.bump("seed")
            p = p.with_(seed=p.seed + 1)
        if action is Action.STEP:
            state.walk(request.step, p)
        # The flown preset shows the crew's readings as measured; any other, a simulation.
        view = state.docked(p, t.presets.flown())
        star = state.stars(p, t.catalog)
        if action is Action.TORQUE and request.stars:
            t.draw.star_moved()
            if t.motion.torque_stars(star):
                state.star_torqued_for = star
        elif action is Action.TORQUE:
            self.torque(view, p, view.conventional_selected)
        step = state.step_of(view)
        if action is Action.STEP and step is not None:
            if step.kind is Kind.MANEUVER:
                t.motion.maneuver_leg(view, step)
            elif step.kind is Kind.TORQUE:
                self.torque(view, p, conventional=p.method is Method.CONVENTIONAL)
        with t.atomic():  # one wake-up of viser's event loop for the whole draw
            t.panel.enable(p)
            t.draw.plans.staleness(p)
            t.draw.docked(view, p)
            self.show_closeup(view, p)
            t.draw.star_tab(star, p)
        with self._drawn:
            self.drawn += 1  # the scene and the readout's angles are up to date
            self._drawn.notify_all()
        # Let the threads just woken (viser's event loop, which sends the scene, and any
        # waiter) take the GIL before the labels' pure-Python placement holds it for
        # milliseconds: else they wait for its 5 ms switch interval or a numpy call.
        time.sleep(0)
        with t.atomic():  # then the labels find room on screen, in one wake-up too
            t.stack.labels.place(t.camera.label_view())
            if t.sky.root.visible:  # the names the page's camera puts under labels
                t.sky.thin_names(t.camera.page_view())
        if action is Action.PLAY and view.eigen is not None:
            t.motion.play(view)
            t.draw.docked(view, p)  # back to the shown attitude, torque state and all
        if action is Action.EXPORT:
            self.export(view)
        # The predicted error and the accuracy map follow, once the controls rest.
        return state.unpredicted(view) and view.eigen is not None

    def show_closeup(self, view: DockedView, p: Params) -> None:
        """Show the close-up (or the stack); lay it out and frame it afresh when it is turned
        on, or the attitude or the preset changes (not while a slider moves within them)."""
        t = self.parts
        t.camera.show_scenes(p.closeup)
        if not p.closeup:
            self._closeup_key = None
            return
        shown = t.state.good_view or view
        key = (p.attitude, t.panel.preset.value, t.state.step)
        if key != self._closeup_key:
            self._closeup_key = key
            r = shown.readings
            j = min(p.attitude, len(r.csm_gimbals)) - 1
            t.closeup.place(layout(gimbal_pose(r.csm_attitudes[j], r.csm_gimbals[j])))
            t.camera.reset()
        t.draw.imus(view, p)

    def idle(self) -> None:
        view = self.parts.state.view
        if view is not None and view.eigen is not None and self.parts.state.unpredicted(view):
            self.parts.draw.predicted(view)

    def torque(self, view: DockedView, p: Params, conventional: bool) -> None:
        """Torque the LM platform; the torque state holds until the scenario changes (and
        only for the method the readout shows)."""
        if self.parts.motion.torque(view, p, conventional) and (
            view.conventional_selected == conventional
        ):
            self.parts.state.torqued_for = view.readings

    def plan(self, p: Params) -> Params:
        """Plan from attitude 1, and return the scenario with the planned attitudes: the
        controls take it at once (their widgets show it), and the preset is left as for a
        student's own change; this request then computes and draws it, once."""
        t = self.parts
        t.draw.plans.started()
        try:
            pv = plan_for(p)
        except ValueError as exc:
            t.state.plan = None
            t.draw.plans.refused(str(exc))
            return p
        t.state.plan = pv
        planned = p.with_(**pv.changes)
        if p.method is Method.MODE2:
            planned = planned.with_(x_axis_attitude=1)  # the planner's mode 2 reads X at 1
        moved = [k for k in (*GIMBAL_KEYS, "x_axis_attitude") if p.value(k) != planned.value(k)]
        t.controls.apply(planned)
        if moved:
            t.presets.control_set(moved[0])
        t.draw.plans.plan(pv)
        return planned

    def study(self, p: Params) -> None:
        """The dispersion of the last plan, on this tab's worker; a newer request (a control
        moved, the tab closed) stops it between blocks."""
        t = self.parts
        pv = t.state.plan
        if pv is None:
            return

        def progress(done: int, total: int) -> None:
            if t.busy():
                raise _StudyStopped
            t.draw.plans.study_progress(done, total)

        t.draw.plans.study_progress(0, study.CASES)
        try:
            result = study.run(pv, p, progress)
        except _StudyStopped:
            t.draw.plans.study_stopped()
            return
        t.draw.plans.study(result)

    def export(self, view: DockedView) -> None:
        text = self.parts.draw.export(view)
        if self.parts.download is not None:
            self.parts.download("readings.json", (text + "\n").encode())
