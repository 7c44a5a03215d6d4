"""The lesson in-process (no browser): the walk-through of each method against the solver's
public functions and the readout's row, its buttons' states, and the preset selector's
Default, "(custom)", Reset and Reload."""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers.explorer_controls import set_values
from helpers.explorer_oracle import expected, expected_lsq, parse_readout, quat_matrix

import solver
from explorer.scenario import animations
from explorer.scenario.params import Method, Params
from explorer.scenario.presets import CHOICES, DEFAULT, PRESET_NAMES, preset
from explorer.scenario.tour import TITLES, steps
from explorer.tab.selector import CUSTOM
from solver import DEG

ANGLES = re.compile(r"Y = ([-+\d.]+) deg, Z = ([-+\d.]+) deg, X = ([-+\d.]+) deg")


def matrix_after(text: str, name: str) -> np.ndarray:
    """The 3x3 matrix printed as ``name =`` and three rows in a step's code block."""
    lines = text.split(f"\n{name} =\n", 1)[1].splitlines()[:3]
    return np.array([[float(v) for v in row.split()] for row in lines])


def oracle_torquing(p: Params) -> np.ndarray:
    """The chosen method's torquing angles from the solver's public API (radians)."""
    if p.method is Method.LSQ:
        return expected_lsq(p).lsq.torquing
    exp = expected(p)
    if p.method is Method.CONVENTIONAL:
        return exp.conventional.torquing
    assert exp.eigen is not None
    return exp.eigen.torquing


@pytest.mark.parametrize("method", list(Method), ids=lambda m: m.name)
@pytest.mark.slow
def test_the_walk_through_walks_the_chosen_method_with_the_readouts_numbers(
    session, monkeypatch, method
):
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    set_values(session, method=method, noise="none")
    p = session.params()
    tour = steps(method, p.lsq_attitudes)
    b = session.panel.buttons
    assert not b.next.disabled and b.back.disabled
    texts = []
    for i in range(len(tour)):
        session.walk(+1)
        assert session.wait_idle()
        text = session.panel.walk_text.content
        assert text.startswith(f"**Step {i + 1} of {len(tour)}, {TITLES[method]}.**"), text
        texts.append(text)
        # Back does nothing on the first step, Next nothing on the last: both say so.
        assert b.back.disabled == (i == 0)
        assert b.next.disabled == (i == len(tour) - 1)
        # The rest of the panel makes way, so the buttons stay at its top.
        assert not session.panel.readout.visible and not session.panel.preset.visible
    session.walk(+1)  # Next on the last step: nothing moves
    assert session.wait_idle() and session.state.step == len(tour) - 1
    want = oracle_torquing(p) / DEG
    y, z, x = (float(v) for v in ANGLES.findall(texts[-1])[0])
    np.testing.assert_allclose([x, y, z], want, atol=6e-5)
    # The same numbers as the readout's row for the method.
    rows = parse_readout(session.panel.readout.content)
    key = {Method.LSQ: "lsq", Method.CONVENTIONAL: "conventional"}.get(method, "eigen")
    np.testing.assert_allclose(rows[key][:3], [x, y, z], atol=1e-9)
    torqued = {Method.CONVENTIONAL: "conventional transfer", Method.LSQ: "least squares"}
    assert f"torqued by the {torqued.get(method, 'eigen vector')}" in session.panel.readout.content
    session.walk(None)
    assert session.wait_idle()
    assert session.panel.readout.visible and session.panel.preset.visible
    assert b.end.disabled and not b.next.disabled


def test_the_least_squares_steps_show_the_solvers_fit(session):
    set_values(session, method=Method.LSQ, noise="none", lsq_attitudes=4)
    p = session.params()
    lsq = expected_lsq(p).lsq
    texts = []
    for _ in steps(Method.LSQ, 4)[:4]:
        session.walk(+1)
        assert session.wait_idle()
        texts.append(session.panel.walk_text.content)
    weights = [float(w) for w in re.findall(r"\| \d \| [\d.]+ \| ([\d.]+) \|", texts[2])]
    np.testing.assert_allclose(weights, lsq.weights, atol=6e-4)
    # A is the rotation the angles torque by (eqs 13-16 invert it), and the SVD rebuilds it.
    a = matrix_after(texts[3], "A")
    np.testing.assert_allclose(a, solver.torquing_matrix(lsq.torquing), atol=6e-6)
    u, vt = matrix_after(texts[3], "U"), matrix_after(texts[3], "V^T")
    d = np.linalg.det(u) * np.linalg.det(vt)
    np.testing.assert_allclose(u @ np.diag([1, 1, np.sign(d)]) @ vt, a, atol=5e-5)


def test_the_conventional_steps_show_the_transfers_own_quantities(session):
    set_values(session, method=Method.CONVENTIONAL, noise="none", docking_index=-2.0)
    r = expected(session.params()).readings
    texts = []
    for _ in range(3):
        session.walk(+1)
        assert session.wait_idle()
        texts.append(session.panel.walk_text.content)
    d = matrix_after(texts[1], "D = Q3(300 deg + index) diag(-1, 1, -1)")
    np.testing.assert_allclose(d, solver.nominal_docking_matrix(-2.0 * DEG), atol=6e-6)
    want = solver.transfer_lm_gimbals(r.csm_gimbals[0], docking_index=-2.0 * DEG) / DEG
    m = re.search(r"expected LM: IGA ([\d.]+), MGA ([-\d.]+), OGA ([\d.]+) deg", texts[2])
    assert m
    np.testing.assert_allclose([float(v) for v in m.groups()], want, atol=6e-4)


@pytest.mark.slow
def test_switching_the_method_mid_walk_starts_its_own_walk_through(session):
    session.walk(+1)
    session.walk(+1)
    assert session.wait_idle() and session.state.step == 1
    set_values(session, method=Method.CONVENTIONAL)
    assert session.state.step == 0
    assert session.panel.walk_text.content.startswith("**Step 1 of 5, conventional transfer.**")


def test_the_page_opens_on_the_default_preset_and_custom_appears_only_on_a_change(session):
    sel = session.panel.preset
    assert sel.value == DEFAULT.name and CUSTOM not in sel.options
    assert session.panel.preset_text.content.startswith("*Default:*")
    assert session.params() == Params()
    set_values(session, exaggeration=10.0)  # a view control: the scenario is the same
    assert sel.value == DEFAULT.name
    set_values(session, mis_x=1.0)
    assert sel.value == CUSTOM and sel.options[-1] == CUSTOM
    assert session.panel.preset_text.content.startswith(
        "*(custom):* You changed NB misalign X; this is no longer the Default preset."
    )
    session.reload(default=True)  # "Reset to default"
    assert session.wait_idle()
    assert sel.value == DEFAULT.name and CUSTOM not in sel.options
    assert session.params() == Params() and session.panel.preset_text.content.startswith(
        "*Default:*"
    )


@pytest.mark.slow
def test_a_preset_reloads_and_the_method_leaves_it(session):
    name = PRESET_NAMES[3]  # "Mode 2"
    session.panel.preset.value = name
    assert session.wait_idle()
    want = preset(name).params()
    assert session.params() == want and tuple(session.panel.preset.options) == CHOICES
    set_values(session, attitude=3)  # a view control: still the preset
    assert session.panel.preset.value == name
    session.reload(default=False)  # "Reload the preset", the one selected
    assert session.wait_idle() and session.params() == want
    set_values(session, method=Method.MODE1)
    assert session.panel.preset.value == CUSTOM
    assert f"You changed Method; this is no longer the {name} preset." in (
        session.panel.preset_text.content
    )
    assert preset(name).text not in session.panel.preset_text.content
    session.panel.preset.value = name  # chosen again from the list: reloaded
    assert session.wait_idle()
    assert session.params() == want and session.panel.preset_text.content.endswith(
        preset(name).text
    )


@pytest.mark.slow
def test_mode_2_says_what_it_assumes_of_the_docking(session, monkeypatch):
    # Mode 2 takes the two X axes as antiparallel: the docking's tilt goes into its answer,
    # so its texts must not say, as mode 1's do, that the method never uses the docking.
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    set_values(session, method=Method.MODE2, mis_x=0.25, mis_y=0.12, mis_z=-0.10)
    tilt = float(np.hypot(0.12, 0.10))  # the LM X axis off the docking axis, deg
    texts = []
    for _ in steps(Method.MODE2, 3):
        session.walk(+1)
        assert session.wait_idle()
        texts.append(session.panel.walk_text.content)
    assert "never uses" not in texts[-1]
    assert f"tilted {tilt:.2f} deg off the docking axis" in texts[-1]
    assert f"({tilt:.2f} deg), which mode 2 takes as zero" in texts[-2]
    session.walk(None)
    # No tilt (the misalignment about X only): mode 2's assumption holds, and it says so.
    set_values(session, mis_y=0.0, mis_z=0.0)
    head = session.panel.readout.content
    assert "whatever the docking" not in head and "all that mode 2 assumes" in head
    set_values(session, method=Method.MODE1)
    assert "whatever the docking" in session.panel.readout.content


@pytest.mark.parametrize("xa", [1, 2])
def test_mode_2s_x_axis_step_draws_the_stack_along_that_axis(session, monkeypatch, xa):
    # The step reads the docked X axis at attitude xa: the stack is drawn there, its X axis
    # (the CSM body's -X is the LM's +X, eq 20) along the drawn RV2 (it was drawn at 2).
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    set_values(session, method=Method.MODE2, x_axis_attitude=xa, noise="none")
    p = session.params()
    for _ in range(4):  # read, maneuver, axis 1, the X axis
        session.walk(+1)
        assert session.wait_idle()
    assert "docked X axis" in session.panel.walk_text.content
    r = expected(p).readings
    body_x = r.csm_attitudes[xa - 1][0]  # row 1 of B: the CSM's X axis in inertial axes
    drawn_x = quat_matrix(np.asarray(session.stack.csm.wxyz)) @ [1.0, 0.0, 0.0]
    np.testing.assert_allclose(drawn_x, body_x, atol=1e-9)
