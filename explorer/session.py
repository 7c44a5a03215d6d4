"""One browser tab's explorer: its GUI, its scene, and the worker that keeps them consistent.

viser runs GUI callbacks on a thread pool, many at once, and merges nothing.
Here a callback only records the (checked) value and wakes this session's one
worker thread; the worker reads the latest values, computes, and updates the
scene and the readout.  A burst of slider messages therefore costs one or two
computations, and the readout always ends consistent with the final values.

Values from a client are not trusted: a number that is not finite is refused
(the slider goes back to its last good value), one out of range is clamped,
and an unknown dropdown option is refused; each refusal is noted in the
readout.  A failing update is shown as a message and the session keeps
running.
"""

from __future__ import annotations

import json
import threading
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, replace
from typing import Any

import numpy as np
import viser

import solver
from solver import DEG
from solver.rotations import rotation_from_vector, rotation_vector

from . import accuracy_map, model, readout
from .params import METHODS, NOISE_MODES, SPECS, Params, Spec
from .presets import PRESET_NAMES, preset
from .scene import StackScene

PHYSICS_KEYS = tuple(k for k in asdict(Params()) if k not in ("attitude", "show_nb", "extra"))
STAR_KEYS = ("star1", "star2", "smis_x", "smis_y", "smis_z", "ssigma", "seed")
REST_SECONDS = 0.05
"""Quiet time after an update before the predicted error and the accuracy map are drawn."""
CAMERA_POSITION = (17.0, -15.0, 9.0)
CAMERA_LOOK_AT = (0.0, -3.0, -1.0)
FRAME_SECONDS = 1.0 / 30.0
MANEUVER_SECONDS = 2.0
TORQUE_SECONDS = 1.2


class Session:
    """The explorer for one GUI and scene (a browser tab's, or the server's in tests)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        *,
        client: viser.ClientHandle | None = None,
        catalog: list[model.Star] | None = None,
    ) -> None:
        self.gui = gui
        self.client = client
        self.catalog = catalog if catalog is not None else model.load_catalog()
        self._values: dict[str, Any] = asdict(Params())
        self._values.pop("extra")
        self._notes: list[str] = []
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._done = threading.Condition()
        self._requested = 0
        self._finished = 0
        self._action: str | None = None
        self._closed = False
        self._suspend = 0
        self.computations = 0
        """How many times the worker has recomputed (for the coalescing tests)."""
        self.drawn = 0
        """How many updates have reached the scene and the readout (the latency benchmark's
        end point; the predicted error and the accuracy map follow)."""
        self.view: model.DockedView | None = None
        self.good_view: model.DockedView | None = None
        self.star: model.StarView | None = None
        self.star_params: Params | None = None
        self.after_torque: float | None = None
        self.last_error: str | None = None
        self._predicted_for: object | None = None
        self._predicted_text = ""
        self._unpredicted: model.DockedView | None = None
        self._map_key: tuple[int, int] | None = None
        self.predict_seconds = 0.0
        """How long the last predicted error and map took (the latency benchmark reports it)."""

        self.stack = StackScene(scene)
        self.handles: dict[str, Any] = {}
        self._build_gui()
        self._worker = threading.Thread(target=self._loop, name="explorer-session", daemon=True)
        self._worker.start()
        self.request()

    # GUI ---------------------------------------------------------------------------------

    def _slider(self, key: str, label: str | None = None) -> None:
        spec = SPECS[key]
        handle = self.gui.add_slider(
            label or spec.label,
            min=spec.lo,
            max=spec.hi,
            step=spec.step,
            initial_value=float(self._values[key]),
            hint=spec.hint,
        )
        handle.on_update(lambda _event: self._on_number(spec, handle))
        self.handles[key] = handle

    def _dropdown(
        self,
        key: str,
        label: str,
        options: tuple[str, ...],
        to_value: Callable[[str], Any],
        initial: str,
        hint: str,
    ) -> None:
        handle = self.gui.add_dropdown(label, options, initial_value=initial, hint=hint)
        handle.on_update(lambda _event: self._on_choice(key, handle, options, to_value))
        self.handles[key] = handle

    def _checkbox(self, key: str, label: str, hint: str) -> None:
        handle = self.gui.add_checkbox(label, initial_value=bool(self._values[key]), hint=hint)
        handle.on_update(lambda _event: self._set(key, bool(handle.value)))
        self.handles[key] = handle

    def _button(self, label: str, action: str, hint: str) -> None:
        handle = self.gui.add_button(label, hint=hint)
        handle.on_click(lambda _event: self.request(action))
        self.handles[f"button:{action}"] = handle

    def _build_gui(self) -> None:
        gui = self.gui
        tabs = gui.add_tab_group()
        with tabs.add_tab("Docked (1969)"):
            self.readout = gui.add_markdown("**Torquing angles**\n\ncomputing ...")
            self._button(
                "Torque LM platform",
                "torque",
                "animate the LM platform through the Y, Z, X torquing onto the desired one",
            )
            self._button(
                "Play maneuver", "play", "animate attitude 1 to 2 to 3 about the eigen axes"
            )
            with gui.add_folder("Accuracy map"):
                self.map_image = gui.add_image(
                    np.full((60, 60, 3), 235, dtype=np.uint8),
                    format="jpeg",  # a smooth map: JPEG encodes in a fifth of PNG's time
                    jpeg_quality=92,
                    label="predicted error, phi by theta",
                )
                self.map_text = gui.add_markdown("computing the map ...")
            with gui.add_folder("Presets"):
                names = ("(custom)", *PRESET_NAMES)
                self.preset: Any = gui.add_dropdown(
                    "Preset", names, initial_value="(custom)", hint="teaching scenarios"
                )
                self.preset.on_update(lambda _e: self._on_preset())
                self.preset_text = gui.add_markdown("")
            with gui.add_folder("Method"):
                self._dropdown(
                    "method",
                    "Method",
                    METHODS,
                    str,
                    self._values["method"],
                    "the solution the Torque button applies (all are in the readout)",
                )
                self._dropdown(
                    "x_axis_attitude",
                    "X-axis attitude",
                    ("1", "2"),
                    int,
                    "1",
                    "mode 2: the attitude whose readings give the docked X axis",
                )
            with gui.add_folder("Attitudes"):
                self._dropdown(
                    "attitude",
                    "Show attitude",
                    ("1", "2", "3"),
                    int,
                    "1",
                    "the attitude at which the stack is drawn",
                )
                for j in (1, 2, 3):
                    with gui.add_folder(
                        f"Attitude {j} (CSM gimbals, deg)", expand_by_default=j == 1
                    ):
                        for g in ("iga", "mga", "oga"):
                            self._slider(f"{g}{j}")
            with gui.add_folder("Misalignments (deg)", expand_by_default=False):
                for key in ("mis_x", "mis_y", "mis_z", "docking_index", "lmp_x", "lmp_y", "lmp_z"):
                    self._slider(key)
                self._checkbox(
                    "desired_on",
                    "Desired REFSMMAT option",
                    "torque the LM to a desired platform instead of the CSM's",
                )
                for key in ("des_x", "des_y", "des_z", "flex"):
                    self._slider(key)
            with gui.add_folder("Reading noise", expand_by_default=False):
                self._dropdown(
                    "noise",
                    "Noise",
                    NOISE_MODES,
                    str,
                    self._values["noise"],
                    "what is done to every gimbal reading",
                )
                self._slider("sigma")
                self._button("New noise sample", "reseed", "draw the noise again")
            with gui.add_folder("View", expand_by_default=False):
                self._checkbox("show_nb", "Navigation-base triads", "show each vehicle's NB axes")
                reset = gui.add_button(
                    "Reset view", hint="put the camera back (arrow keys orbit it)"
                )
                reset.on_click(lambda _event: self.reset_camera())
            with gui.add_folder("Export readings", expand_by_default=False):
                self._button("Export readings", "export", "the readings as `imu-solve docked` JSON")
                self.export_text = gui.add_markdown("")
        with tabs.add_tab("Two stars (1972)"):
            self.star_readout = gui.add_markdown("**Two-star torquing angles**\n\ncomputing ...")
            names = tuple(f"{s.code} {s.name}" for s in self.catalog)
            self._dropdown(
                "star1",
                "Star 1",
                names,
                names.index,
                names[self._values["star1"]],
                "first star sighted",
            )
            self._dropdown(
                "star2",
                "Star 2",
                names,
                names.index,
                names[self._values["star2"]],
                "second star sighted",
            )
            for key in ("smis_x", "smis_y", "smis_z", "ssigma"):
                self._slider(key)
            self._button("New sighting sample", "reseed", "draw the sighting noise again")

    # Callbacks: check, record, wake the worker ----------------------------------------------

    def _note(self, text: str) -> None:
        with self._lock:
            self._notes = [*self._notes[-4:], text]

    def _on_number(self, spec: Spec, handle: Any) -> None:
        value = handle.value
        clamped = spec.clamp(value)
        if clamped is None:
            good = self._values[spec.key]
            self._note(
                f"{spec.label}: refused {readout.clip(value)} (not a finite number); kept {good}"
            )
            handle.value = good  # fires again with a good value, which is then a no-op
            self.request()
            return
        if clamped != value:
            self._note(
                f"{spec.label}: {readout.clip(value)} is outside {spec.lo:g}..{spec.hi:g}; clamped to {clamped:g}"
            )
            handle.value = clamped
        self._set(spec.key, clamped)

    def _on_choice(
        self, key: str, handle: Any, options: tuple[str, ...], to_value: Callable[[str], Any]
    ) -> None:
        value = handle.value
        if value not in options:
            good = self._values[key]
            self._note(f"{key}: refused {readout.clip(value)} (not one of the options)")
            handle.value = self._option_of(key, good, options)
            self.request()
            return
        self._set(key, to_value(value))

    def _option_of(self, key: str, value: Any, options: tuple[str, ...]) -> str:
        if key in ("star1", "star2"):
            return options[int(value)]
        return str(value)

    def _set(self, key: str, value: Any) -> None:
        with self._lock:
            if self._values.get(key) == value:
                return
            self._values[key] = value
        if key in PHYSICS_KEYS and self._suspend == 0 and self.preset.value != "(custom)":
            self._suspend += 1
            try:
                self.preset.value = "(custom)"
            finally:
                self._suspend -= 1
        if self._suspend == 0:
            self.request()

    def _on_preset(self) -> None:
        name = self.preset.value
        if name not in PRESET_NAMES:
            if name != "(custom)":
                self._note(f"preset: refused {readout.clip(name)}")
                self.preset.value = "(custom)"
            self.preset_text.content = ""
            return
        if self._suspend:
            return
        p = preset(name)
        self.apply_params(p.params())
        self.preset_text.content = p.text

    def apply_params(self, params: Params) -> None:
        """Set every control to ``params`` and recompute once."""
        values = asdict(params)
        values.pop("extra")
        self._suspend += 1
        try:
            with self._lock:
                self._values.update(values)
            for key, handle in self.handles.items():
                if key.startswith("button:"):
                    continue
                v = values[key]
                if key in ("star1", "star2"):
                    handle.value = handle.options[int(v)]
                elif key in ("attitude", "x_axis_attitude"):
                    handle.value = str(v)
                else:
                    handle.value = v
        finally:
            self._suspend -= 1
        self.request()

    # The worker -------------------------------------------------------------------------------

    def request(self, action: str | None = None) -> None:
        """Ask the worker for an update (and an optional action); returns at once."""
        with self._lock:
            self._requested += 1
            if action is not None:
                self._action = action
        self._wake.set()

    def wait_idle(self, timeout: float = 10.0) -> bool:
        """Block until every request so far has been served (tests and benchmarks)."""
        deadline = time.monotonic() + timeout
        with self._done:
            while self._finished < self._requested:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._done.wait(left)
        return True

    def reset_camera(self) -> None:
        """Point this tab's camera at the stack (nothing to do without a browser tab)."""
        if self.client is not None:
            self.client.camera.position = CAMERA_POSITION
            self.client.camera.look_at = CAMERA_LOOK_AT

    def wait_drawn(self, count: int, timeout: float = 10.0) -> bool:
        """Block until more than ``count`` updates have reached the scene and the readout."""
        deadline = time.monotonic() + timeout
        with self._done:
            while self.drawn <= count:
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._done.wait(left)
        return True

    def close(self) -> None:
        self._closed = True
        self._wake.set()

    def params(self) -> Params:
        with self._lock:
            return Params(**self._values)

    def _loop(self) -> None:
        while True:
            self._wake.wait()
            if self._closed:
                return
            with self._lock:
                self._wake.clear()
                served = self._requested
                action, self._action = self._action, None
                params = Params(**self._values)
                notes = tuple(self._notes)
            try:
                self._update(params, action, notes)
                # The predicted error and the accuracy map once the controls rest: a
                # slider being dragged keeps the worker on the angles and the scene.
                if self._unpredicted is not None and not self._wake.wait(REST_SECONDS):
                    self._predict(self._unpredicted, notes)
                self.last_error = None
            except Exception as exc:  # keep the tab alive, and say what happened
                self.last_error = f"{type(exc).__name__}: {exc}"
                traceback.print_exc()
                self.readout.content = (
                    f"**Torquing angles**\n\n**Internal error:** {self.last_error}. "
                    "The last good scene is kept; change a value to try again."
                )
            with self._done:
                self._finished = max(self._finished, served)
                self._done.notify_all()

    def _busy(self) -> bool:
        """A newer request is waiting: an animation should stop and let it through."""
        return self._wake.is_set() or self._closed

    def _update(self, p: Params, action: str | None, notes: tuple[str, ...]) -> None:
        if action == "reseed":
            with self._lock:
                self._values["seed"] = p.seed + 1
            p = p.with_(seed=p.seed + 1)
        old = self.view
        if old is None or any(getattr(old.params, k) != getattr(p, k) for k in PHYSICS_KEYS):
            view = model.docked_view(p)
            self.after_torque = None
            self.computations += 1
        else:
            view = replace(old, params=p)
        self.view = view
        if view.eigen is not None:
            self.good_view = view
        shown = self.good_view or view
        self.stack.show(shown, p.attitude, show_nb=p.show_nb)
        if self.star_params is None or any(
            getattr(self.star_params, k) != getattr(p, k) for k in STAR_KEYS
        ):
            self.star = model.star_view(p, self.catalog)
            self.star_params = p
            self.stack.stars.show(self.star)
            self.star_readout.content = readout.star_markdown(self.star)
        if action == "torque":
            self._torque(view)
        fresh = self._predicted_for is not view.readings
        predicted = readout.predicted_line(None, "") if fresh else self._predicted_text
        self.readout.content = readout.docked_markdown(
            view, after_torque=self.after_torque, notes=notes, predicted=predicted
        )
        with self._done:
            self.drawn += 1  # the scene and the readout's angles are up to date
            self._done.notify_all()
        if action == "play" and view.eigen is not None:
            self._play(view, p)
        if action == "export":
            self._export(view)
        # The predicted error and the accuracy map follow (see _loop): a few ms more, which
        # the torquing angles above do not wait for.
        self._unpredicted = view if fresh and view.eigen is not None else None

    def _predict(self, view: model.DockedView, notes: tuple[str, ...]) -> None:
        self._unpredicted = None
        t0 = time.perf_counter()
        pred, label = model.predicted_error(view)
        self._predicted_text = readout.predicted_line(pred, label)
        self._predicted_for = view.readings
        self.readout.content = readout.docked_markdown(
            view, after_torque=self.after_torque, notes=notes, predicted=self._predicted_text
        )
        e = view.eigen
        assert e is not None and pred is not None
        theta = float(e.theta) / DEG
        marks = [(float(e.phi1) / DEG, theta)]
        if e.phi2 is not None:
            marks.append((float(e.phi2) / DEG, theta))
        img = accuracy_map.image(view.mode, marks)
        if self._map_key != (view.mode, img.tobytes().__hash__()):
            self._map_key = (view.mode, img.tobytes().__hash__())
            self.map_image.image = img
        at = accuracy_map.lookup(view.mode, marks[0][0], theta)
        theta_text = (
            "the eigen axes" if view.mode == 1 else "the rotation axis and the docked X axis"
        )
        self.map_text.content = (
            f"Predicted RMS error of mode {view.mode} for CDU-quantized readings over phi "
            f"(up, 5-175 deg) and theta (right, 5-175 deg; between {theta_text}); yellow "
            f"{accuracy_map.LO_ARCSEC:g} arcsec or less, purple {accuracy_map.HI_ARCSEC:g} or more. "
            f"The crosses are this case's phi1{' and phi2' if e.phi2 is not None else ''} at its "
            f"theta: the map gives {at:.0f} arcsec there"
            f"{' (both rotations equal)' if e.phi2 is not None else ''}, this case "
            f"{float(pred.total) / solver.ARCSEC:.0f} ({label})."
        )
        self.predict_seconds = time.perf_counter() - t0

    def _frames(self, seconds: float) -> Any:
        """Fractions 0..1 of an animation, one per frame, stopping early for new input."""
        n = max(2, int(seconds / FRAME_SECONDS))
        for i in range(1, n + 1):
            if self._busy():
                return
            yield i / n
            time.sleep(FRAME_SECONDS)

    def _play(self, view: model.DockedView, p: Params) -> None:
        """Animate the stack from attitude 1 to 2 to 3, each leg a rotation about its axis."""
        r = view.readings
        legs = 2 if view.mode == 1 else 1
        for j in range(legs):
            rel_csm = rotation_vector(r.csm_attitudes[j].T @ r.csm_attitudes[j + 1])
            rel_lm = rotation_vector(r.lm_attitudes[j].T @ r.lm_attitudes[j + 1])
            for f in self._frames(MANEUVER_SECONDS):
                self.stack.pose_stack(
                    r.csm_attitudes[j] @ rotation_from_vector(f * rel_csm),
                    r.lm_attitudes[j] @ rotation_from_vector(f * rel_lm),
                )
            if self._busy():
                break
        if not self._busy():
            time.sleep(0.5)
        j = p.attitude - 1
        self.stack.pose_stack(r.csm_attitudes[j], r.lm_attitudes[j])

    def _torque(self, view: model.DockedView) -> None:
        """Turn the LM triad about its Y, then Z, then X gyro axis by the selected solution."""
        t = view.selected_torquing
        if t is None:
            return
        r = view.readings
        current = r.refsmmat_lm
        for axis_index, gimbal in ((1, solver.q1), (2, solver.q2), (0, solver.q3)):
            angle = t[axis_index]
            for f in self._frames(TORQUE_SECONDS * max(abs(angle) / (30 * DEG), 0.3)):
                self.stack.pose_lm_platform(gimbal(f * angle) @ current)
            if self._busy():
                self.stack.pose_lm_platform(r.refsmmat_lm)
                return
            current = gimbal(angle) @ current
        self.stack.pose_lm_platform(current)
        self.after_torque = (
            float(solver.platform_error(current, r.refsmmat_lm_desired)) / solver.ARCSEC
        )

    def _export(self, view: model.DockedView) -> None:
        doc = readout.export_document(view)
        text = json.dumps(doc, indent=1)
        self.export_text.content = (
            "Save as a file and run `imu-solve docked FILE`:\n\n```json\n" + text + "\n```"
        )
        if self.client is not None:
            self.client.send_file_download("readings.json", (text + "\n").encode())
