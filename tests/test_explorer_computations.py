"""One computation per update (issue 25): a slider move runs each solver function it needs
once, whatever the tab then draws of it; the readout, the scene and the predicted error read
the same view.  And one direction for data: a plan, a preset or opened readings change the
tab's state once and are drawn once (opened readings read by ``solver.jsonio`` once).

Every call of the solver's entry points is counted by a profile hook on the tab's worker
thread, from the slider's message to the end of the drawing at rest (the predicted error and
the accuracy map included), for the docked tab's methods and for the two-star tab.
"""

from __future__ import annotations

import sys
import threading
from collections import Counter
from collections.abc import Iterator
from typing import Any

import pytest
from helpers.explorer_controls import set_values

from explorer.scenario.params import Method
from explorer.tab.session import Session
from explorer.tab.worker import Action, Request
from solver import accuracy, cli, eigen, jsonio, least_squares, platform, simulate, stars, transfer

COUNTED = {
    f"{f.__module__.removeprefix('solver.')}.{f.__name__}": f.__code__
    for f in (
        simulate.docked_readings,
        simulate.simulate_stars,
        eigen.docked_torquing_angles,
        least_squares.docked_least_squares,
        transfer.transfer_torquing_angles,
        transfer.transfer_lm_gimbals,
        accuracy.predicted_docked_error,
        stars.star_torquing_angles,
        platform.torqued,
        platform.torque_platform,
        jsonio.read_docked,
        cli.solve,
    )
}
"""The solver functions counted, by name: every computation the explorer asks of it."""


@pytest.fixture
def counted(server) -> Iterator[tuple[Session, Counter[str]]]:
    """A tab whose worker thread, and the test's, count every call of the :data:`COUNTED`
    functions."""
    codes = {code: name for name, code in COUNTED.items()}
    calls: Counter[str] = Counter()
    lock = threading.Lock()

    def profile(frame: Any, event: str, _arg: Any) -> None:
        if event == "call":
            name = codes.get(frame.f_code)
            if name is not None:
                with lock:
                    calls[name] += 1

    threading.setprofile(profile)  # the worker thread starts inside Session()
    try:
        s = Session(server.gui, server.scene, atomic=server.atomic)
    finally:
        threading.setprofile(None)  # type: ignore[arg-type]
    assert s.wait_idle()
    sys.setprofile(profile)  # and the test's own thread, where viser's callbacks run here
    try:
        yield s, calls
    finally:
        sys.setprofile(None)
        s.close()


def calls_of(s: Session, calls: Counter[str], **values: object) -> Counter[str]:
    """The solver calls of one update that sets ``values``, drawn at rest."""
    calls.clear()
    set_values(s, **values)
    assert s.wait_idle() and s.last_error is None
    return +calls


ONCE = {
    "simulate.docked_readings": 1,
    "eigen.docked_torquing_angles": 1,
    "transfer.transfer_torquing_angles": 1,
    "transfer.transfer_lm_gimbals": 1,  # the conventional transfer's line, at rest
    "accuracy.predicted_docked_error": 1,  # at rest
}
"""A docked update that moves attitude 1 (so that no cache holds): each function once, and
every torqued platform in one batched call (``platform.torqued``)."""


@pytest.mark.slow
@pytest.mark.parametrize(
    ("method", "extra"),
    [
        (Method.MODE1, {}),
        (Method.MODE2, {}),
        (Method.LSQ, {"least_squares.docked_least_squares": 1}),
        (Method.CONVENTIONAL, {}),
    ],
    ids=lambda v: v.name if isinstance(v, Method) else "",
)
def test_one_computation_per_update(counted, method, extra):
    s, calls = counted
    set_values(s, method=method)
    # Values no other test has met: the caches by input are the process's.
    i = list(Method).index(method)
    for value in (21.0 + 0.3 * i, 22.5 + 0.3 * i):  # twice: the second is an update like any
        assert calls_of(s, calls, iga1=value) == Counter({**ONCE, **extra, "platform.torqued": 1})
    # Attitude 2 leaves attitude 1's conventional transfer and its LM gimbals as they were.
    got = calls_of(s, calls, mga2=5.0 + 0.3 * i)
    assert got == Counter({**ONCE, **extra, "platform.torqued": 1}) - Counter(
        {"transfer.transfer_torquing_angles": 1, "transfer.transfer_lm_gimbals": 1}
    )


@pytest.mark.slow
def test_a_view_control_computes_nothing(counted):
    s, calls = counted
    assert calls_of(s, calls, exaggeration=80.0) == Counter()
    assert calls_of(s, calls, attitude=2) == Counter()


@pytest.mark.slow
def test_the_two_star_tab_computes_once_and_alone(counted):
    s, calls = counted
    got = calls_of(s, calls, smis_x=0.5)
    assert got == Counter(
        {
            "simulate.simulate_stars": 1,
            "stars.star_torquing_angles": 1,
            "platform.torque_platform": 1,
        }
    )
    calls.clear()
    s.request(Request(Action.TORQUE, stars=True))
    assert s.wait_idle()
    assert +calls == Counter()  # the torqued platform is the view's, computed with it


@pytest.mark.slow
def test_a_walk_through_step_computes_no_scenario_again(counted):
    s, calls = counted
    calls.clear()
    for _ in range(3):
        s.walk(+1)
        assert s.wait_idle()
    assert "simulate.docked_readings" not in calls and "eigen.docked_torquing_angles" not in calls


def test_the_counter_counts():
    # The hook sees a call made on a thread started after it, and only the functions named.
    codes = {COUNTED["eigen.docked_torquing_angles"]}
    seen: list[str] = []

    def profile(frame: Any, event: str, _arg: Any) -> None:
        if event == "call" and frame.f_code in codes:
            seen.append(frame.f_code.co_name)

    import numpy as np

    g = np.radians([[20.0, 10.0, 30.0], [75.9, 4.3, 45.8], [56.5, -3.5, 102.5]])
    threading.setprofile(profile)
    try:
        t = threading.Thread(
            target=eigen.docked_torquing_angles, args=(g, g + np.array([np.pi, 0, 0]))
        )
        t.start()
        t.join()
    finally:
        threading.setprofile(None)  # type: ignore[arg-type]
    assert seen == ["docked_torquing_angles"]
    assert sys.getprofile() is None


@pytest.mark.slow
@pytest.mark.parametrize("action", ["plan", "preset", "readings"])
def test_an_action_changes_the_state_once_and_draws_once(counted, action):
    """Data goes one way: a plan, a preset or opened readings set the controls once and are
    drawn once; nothing writes a widget to make its callback ask for another update."""
    from pathlib import Path

    from explorer.scenario.presets import PRESET_NAMES

    s, calls = counted
    drawn, computed, served = s.actions.drawn, s.state.computations, s.worker.served
    calls.clear()
    if action == "plan":
        s.request("plan")
    elif action == "preset":
        s.panel.preset.value = PRESET_NAMES[1]
    else:
        path = Path(__file__).parents[1] / "assets" / "examples" / "docked_mode1.json"
        assert s.classroom.open_readings(path.name, path.read_bytes())
    assert s.wait_idle() and s.last_error is None
    assert s.actions.drawn - drawn == 1
    assert s.state.computations - computed == 1
    assert s.worker.served - served == 1
    assert calls["eigen.docked_torquing_angles"] == 1  # opened readings: when they are read
    if action == "readings":  # read and checked by solver.jsonio once, solved once
        assert calls["jsonio.read_docked"] == 1 and calls["cli.solve"] == 0
