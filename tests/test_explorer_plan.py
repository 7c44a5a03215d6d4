"""The explorer's "Plan maneuvers" button and its least-squares method, in-process.

Expected values come from the simulator and the public solvers (``explorer_oracle``):
the plan's path is flown again here with ``solver.simulate`` and its gimbals read by the
simulator, independently of the planner and of the explorer's own path sampling.
"""

from __future__ import annotations

import json
import re
import time

import numpy as np
import pytest
from helpers.explorer_controls import record_stack_poses, set_values
from helpers.explorer_oracle import expected, expected_lsq, parse_readout, quat_matrix
from scipy.spatial.transform import Rotation

import solver
import solver.cli
from explorer.scenario import animations, study
from explorer.scenario.params import SPECS, Method, Noise
from explorer.scenario.presets import PRESET_NAMES
from explorer.tab.selector import CUSTOM
from explorer.tab.session import Session
from explorer.text import study as study_text
from solver import ARCSEC, DEG
from solver import simulate as sim

ATOL_DEG = 6e-5  # the readout prints 4 decimals
LIMIT_DEG = 70.0


def flown_path_mga(s: Session, k: int, samples: int = 721) -> tuple[np.ndarray, np.ndarray]:
    """|MGA| (deg) of the CSM and the LM along each single-axis maneuver between the
    session's attitudes 1..k, flown and read by the simulator, ``(k - 1, samples)`` each."""
    p = s.params()
    g = np.array(p.csm_gimbals_deg(k))
    b = sim.nav_base_attitudes(g * DEG, np.eye(3))
    r_lm = solver.torquing_matrix(np.array([p.lmp_x, p.lmp_y, p.lmp_z]) * DEG)
    csm, lm = [], []
    for j in range(k - 1):
        # B_{j+1} = B_j Rot(a, phi)^T: the rotation (inertial axis, angle) between the two.
        rv = Rotation.from_matrix(b[j + 1].T @ b[j]).as_rotvec()
        phi = float(np.linalg.norm(rv))
        t = np.linspace(0.0, phi, samples)
        path = sim.maneuver(
            np.broadcast_to(b[j], (samples, 3, 3)),
            np.broadcast_to(rv / phi, (samples, 1, 3)),
            t[:, None],
        )[:, 1]
        r = sim.simulate_docked(
            path[:, None],
            refsmmat_csm=np.eye(3),
            refsmmat_lm=r_lm,
            misalignment=np.array([p.mis_x, p.mis_y, p.mis_z]) * DEG,
            docking_index=p.docking_index * DEG,
        )
        csm.append(np.abs(r.csm_gimbals[:, 0, 1]) / DEG)
        lm.append(np.abs(r.lm_gimbals[:, 0, 1]) / DEG)
    return np.array(csm), np.array(lm)


def plan_rows(text: str) -> list[tuple[float, float, float]]:
    """(rotation, max |MGA| CSM, max |MGA| LM) of each maneuver row of the plan text."""
    rows = re.findall(r"^\| \d to \d \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \| 70 \|$", text, re.M)
    return [(float(a), float(b), float(c)) for a, b, c in rows]


@pytest.mark.parametrize(
    ("method", "k"), [(Method.MODE1, 3), (Method.LSQ, 5), (Method.MODE2, 2)], ids=str
)
@pytest.mark.slow
def test_plan_sets_attitudes_whose_flown_path_keeps_mga_within_the_limit(session, method, k):
    # A preset first: the plan's attitudes come through the controls, so it becomes "(custom)".
    session.panel.preset.value = PRESET_NAMES[0]  # nominal docking, exact readings
    assert session.wait_idle()
    set_values(session, method=method, docking_index=-2.0)
    before = session.params()
    session.request("plan")
    assert session.wait_idle()
    p = session.params()
    assert session.panel.preset.value == CUSTOM
    assert (p.csm_gimbals_deg(1) == before.csm_gimbals_deg(1)).all()  # the start
    assert any(p.value(f"iga{j}") != before.value(f"iga{j}") for j in range(2, k + 1))
    csm, lm = flown_path_mga(session, k)
    assert max(csm.max(), lm.max()) <= LIMIT_DEG
    # The readout gives each maneuver's largest |MGA| of both IMUs, as flown.
    rows = plan_rows(session.panel.plan.text.content)
    assert len(rows) == k - 1
    for (phi, c, m), c_path, m_path in zip(rows, csm, lm, strict=True):
        assert abs(c - c_path.max()) < 0.011 and abs(m - m_path.max()) < 0.011
        assert 30.0 <= phi <= 150.0
    # The plan's predicted error, as the public planner gives it for this start.
    plan = solver.plan_docked_maneuvers(
        np.array(p.csm_gimbals_deg(1)[0]) * DEG,
        attitudes=k,
        mode={Method.MODE1: 1, Method.MODE2: 2, Method.LSQ: "lsq"}[method],
        docking_index=-2.0 * DEG,
        refsmmat_lm=solver.torquing_matrix(np.array([p.lmp_x, p.lmp_y, p.lmp_z]) * DEG),
    )
    shown = re.search(r"plan: \*\*([\d.]+) arcsec", session.panel.plan.text.content)
    assert shown is not None
    assert float(shown[1]) == pytest.approx(plan.predicted_error / ARCSEC, abs=0.051)
    # The |MGA| plot (viser's uPlot): both IMUs' |MGA| along the path and the limit line.
    plot = session.panel.plan.plot
    assert plot.visible
    x, plot_csm, plot_lm, limit = (np.asarray(a) for a in plot.data)
    assert x[0] == 1 and x[-1] == k and np.all(np.diff(x) >= 0)
    assert np.all(limit == LIMIT_DEG) and plot.series[3]["label"] == "limit 70 deg"
    # Its curves are the flown path's |MGA| (simulated above), to the plot's sampling.
    assert plot_csm.max() == pytest.approx(np.abs(csm).max(), abs=0.3)
    assert plot_lm.max() == pytest.approx(np.abs(lm).max(), abs=0.3)
    # The scene and readout followed the new attitudes: exact readings, exact answer.
    got = parse_readout(session.panel.readout.content)
    key = "lsq" if method is Method.LSQ else "eigen"
    assert got[key][3] < 0.5  # arcsec


def test_plan_without_misalignment_knowledge_still_solves_and_names_it(session):
    set_values(session, mis_x=2.0, mis_y=0.0, mis_z=0.0)
    session.request("plan")
    assert session.wait_idle()
    csm, lm = flown_path_mga(session, 3)
    assert csm.max() <= LIMIT_DEG
    assert lm.max() <= LIMIT_DEG + 2.0  # the LM's MGA flown is off the plan's by <= 2 deg
    assert "cannot know the navigation-base misalignment" in session.panel.plan.text.content
    exp = expected(session.params())
    got = parse_readout(session.panel.readout.content)
    assert exp.eigen is not None
    np.testing.assert_allclose(got["eigen"][:3], exp.eigen.torquing / DEG, atol=ATOL_DEG)


def test_plan_from_a_start_beyond_the_limit_is_refused_and_changes_nothing(session):
    set_values(session, mga1=80.0)
    before = session.params()
    session.request("plan")
    assert session.wait_idle()
    assert "No maneuver plan" in session.panel.plan.text.content
    assert "max_mga" in session.panel.plan.text.content
    assert session.params() == before
    assert session.last_error is None
    assert not session.panel.buttons.dispersion.visible  # no plan: no study of it


@pytest.mark.slow
def test_least_squares_readout_matches_the_solver(session, monkeypatch):
    set_values(session, method=Method.LSQ, lsq_attitudes=5, noise=Noise.CDU, exaggeration=1.0)
    exp = expected_lsq(session.params())
    got = parse_readout(session.panel.readout.content)
    np.testing.assert_allclose(got["lsq"][:3], exp.lsq.torquing / DEG, atol=ATOL_DEG)
    np.testing.assert_allclose(got["lsq"][3], exp.residual, atol=0.06)
    # CDU-quantized readings: small, and within 3 sigma of the predicted error.
    assert got["lsq"][3] < 3 * exp.lsq.predicted_error / ARCSEC < 100
    # Mode 1 on attitudes 1-3 is shown beside it, as the oracle computes it.
    mode1 = expected(session.params())
    assert mode1.eigen is not None
    np.testing.assert_allclose(got["eigen"][:3], mode1.eigen.torquing / DEG, atol=ATOL_DEG)
    # The predicted error (drawn once the controls rest) is least squares' own.
    assert session.wait_idle()
    deadline = time.monotonic() + 10.0  # not a timing test: the rest wait, generously bounded
    while "least squares over 5 attitudes: **" not in session.panel.readout.content:
        assert time.monotonic() < deadline
        time.sleep(0.05)
    m = re.search(
        r"least squares over 5 attitudes: \*\*([\d.]+) arcsec", session.panel.readout.content
    )
    assert m is not None
    assert float(m[1]) == pytest.approx(exp.lsq.predicted_error / ARCSEC, abs=0.051)
    # The eigen result triad is where the least-squares angles torque the LM platform.
    node = session.stack.eigen_result
    torqued = solver.torque_platform(exp.readings.refsmmat_lm, exp.lsq.torquing)
    np.testing.assert_allclose(quat_matrix(np.array(node.wxyz)), torqued.T, atol=1e-6)
    # Attitudes 4 and 5 are shown, 6 is not; Play flies through all five.
    assert [f.visible for f in session.panel.attitude_folders] == [True] * 5 + [False]
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    seen = record_stack_poses(session, monkeypatch)
    session.request("play")
    assert session.wait_idle()
    att = exp.readings.csm_attitudes
    for j in range(1, 5):
        assert any(np.allclose(b, att[j], atol=1e-9) for b in seen), j


def test_least_squares_on_exact_readings_is_exact(session):
    set_values(session, method=Method.LSQ, lsq_attitudes=4, noise=Noise.NONE)
    got = parse_readout(session.panel.readout.content)
    exp = expected_lsq(session.params())
    assert exp.residual < 1e-3
    assert got["lsq"][3] < 0.05
    np.testing.assert_allclose(got["lsq"][:3], exp.readings.true_torquing / DEG, atol=ATOL_DEG)


def test_mode1_hides_the_extra_attitudes(session):
    assert [f.visible for f in session.panel.attitude_folders] == [True] * 3 + [False] * 3
    assert session.controls.handles["lsq_attitudes"].disabled
    assert "Least squares" not in session.panel.readout.content


def test_hostile_values_for_the_new_controls(session):
    set_values(session, method=Method.LSQ)
    for bad in ("7", "2", "1e9", "5; drop", "x" * 10_000):
        session.controls.handles["lsq_attitudes"].value = bad
        assert session.wait_idle()
        assert session.params().lsq_attitudes == 5
    assert "not one of the options" in session.panel.readout.content
    session.controls.handles["iga5"].value = float("nan")
    assert session.wait_idle()
    assert session.params().value("iga5") == 19.0
    session.controls.handles["mga6"].value = 1e9
    assert session.wait_idle()
    assert session.params().value("mga6") == SPECS["mga6"].hi
    session.controls.handles["attitude"].value = "9"
    assert session.wait_idle()
    assert session.params().attitude == 1
    # An attitude beyond the method's count is drawn at the last one there is.
    set_values(session, method=Method.MODE1, attitude=6)
    assert session.last_error is None
    exp = expected(session.params())
    np.testing.assert_allclose(
        quat_matrix(np.array(session.stack.csm.wxyz)), exp.readings.csm_attitudes[2].T, atol=1e-6
    )


def test_least_squares_export_is_what_imu_solve_reads(session, tmp_path, capsys):
    set_values(session, method=Method.LSQ, lsq_attitudes=4)
    session.request("export")
    assert session.wait_idle()
    doc = json.loads(
        session.panel.readings.export_text.content.split("```json\n")[1].split("```")[0]
    )
    assert doc["mode"] == "lsq"
    exp = expected_lsq(session.params())
    csm = np.round(exp.readings.csm_gimbals / DEG, 2)
    lm = np.round(exp.readings.lm_gimbals / DEG, 2)
    np.testing.assert_array_equal(doc["csm_gimbals_deg"], csm)
    path = tmp_path / "readings.json"
    path.write_text(json.dumps(doc))
    assert solver.cli.main(["docked", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = solver.docked_least_squares(csm * DEG, lm * DEG)
    np.testing.assert_allclose(
        [out["torquing_deg"][k] for k in "xyz"], ref.torquing / DEG, atol=1e-6
    )


def test_mode2_plan_reads_the_x_axis_at_attitude_1(session):
    set_values(session, method=Method.MODE2, x_axis_attitude=2, mis_y=0.0, mis_z=0.0)
    session.request("plan")
    assert session.wait_idle()
    p = session.params()
    assert p.x_axis_attitude == 1  # what the planner's mode 2 is for
    assert "mode 2 (the docked X axis at attitude 1)" in session.panel.plan.text.content
    exp = expected(p)
    got = parse_readout(session.panel.readout.content)
    assert exp.eigen is not None
    np.testing.assert_allclose(got["eigen"][:3], exp.eigen.torquing / DEG, atol=ATOL_DEG)


def test_the_plan_says_when_the_attitudes_have_changed_since(session):
    session.request("plan")
    assert session.wait_idle()
    assert "changed since this plan" not in session.panel.plan.text.content
    set_values(session, iga2=10.0)
    assert "changed since this plan" in session.panel.plan.text.content


def study_table(text: str) -> dict[str, list[str]]:
    """The study's table as {row label: cells}, the header row under ""."""
    table = {}
    for line in text.splitlines():
        if line.startswith("|") and not line.startswith("|:--"):
            label, *cells = (c.strip().strip("*") for c in line.strip("|").split("|"))
            table[label] = cells
    return table


@pytest.mark.parametrize(
    "scenario",
    [{}, {"noise": Noise.GAUSSIAN, "sigma": 30.0, "flex": 0.02, "docking_index": -2.0}],
    ids=["cdu", "gauss-flex-index"],
)
@pytest.mark.slow
def test_the_plans_dispersion_is_what_imu_solve_prints_for_it(session, scenario, tmp_path, capsys):
    set_values(session, **scenario)
    session.request("plan")
    assert session.wait_idle()
    assert session.panel.buttons.dispersion.visible
    session.request("dispersion")
    assert session.wait_idle(60)
    text = session.panel.plan.study_text.content
    table = study_table(text)
    assert table[""] == ["mode 1", "least squares", "conventional"]  # what fits 3 attitudes
    # The study the page names, run through the CLI from its own JSON: the same numbers.
    doc = json.loads(text.split("```json\n")[1].split("```")[0])
    np.testing.assert_allclose(
        doc["csm_gimbals_deg"], session.state.plan.plan.csm_gimbals / DEG, atol=1e-8
    )
    if scenario:
        assert doc["noise"] == {"gauss_arcsec": 30.0}
        assert doc["flex_sigma_deg"] == 0.02 and doc["docking_index_deg"] == -2.0
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(doc))
    assert solver.cli.main(["dispersion", str(path), "--cases", "100000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for j, name in enumerate(("mode1", "lsq", "conventional")):
        m = out["methods"][name]
        for label, key in (
            ("RMS", "rms_arcsec"),
            ("median", "p50_arcsec"),
            ("99 % below", "p99_arcsec"),
            ("worst", "max_arcsec"),
        ):
            assert float(table[label][j]) == pytest.approx(m[key], abs=0.051), (name, label)
        over = next(e for e in m["exceed"] if e["threshold_arcsec"] == 60)
        shown = float(table["P(> 60 arcsec)"][j].rstrip(" %"))
        assert shown == pytest.approx(100 * over["p"], rel=0.01, abs=0.005), name
    if scenario:
        return
    # An independent relation: without flex, mode 1's RMS is its first-order predicted 1-sigma
    # (the misalignment does not enter the eigen vector method), to a few percent.
    assert float(table["RMS"][0]) / float(table["predicted"][0]) == pytest.approx(1, abs=0.08)
    # The conventional transfer carries the 0.1 deg misalignment: far worse than 60 arcsec.
    assert float(table["P(> 60 arcsec)"][2].rstrip(" %")) > 50


@pytest.mark.slow
def test_a_control_moved_during_the_study_stops_it_and_leaves_no_thread(session, monkeypatch):
    import threading

    monkeypatch.setattr(study, "CASES", 10**8)  # minutes: only a stop ends it soon
    session.request("plan")
    assert session.wait_idle()
    session.request("dispersion")
    deadline = time.monotonic() + 30
    while "simulated alignments ..." not in session.panel.plan.study_text.content:
        assert time.monotonic() < deadline, session.panel.plan.study_text.content
        time.sleep(0.01)
    set_values(session, mis_x=0.3)  # a student moves a slider: the study gives way
    assert session.wait_idle(30)
    assert session.panel.plan.study_text.content == study_text.STOPPED
    deadline = time.monotonic() + 10
    while any(t.name.startswith("dispersion") for t in threading.enumerate()):
        assert time.monotonic() < deadline, "the study's threads outlived it"
        time.sleep(0.05)
