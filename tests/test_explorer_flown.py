"""The "Apollo 16, 095:23" preset: the crew's readings shown as measured, not simulated.

The oracle is the flown file itself (``explorer/data/flown/apollo16_095.json``) read and solved by
the library as ``imu-solve docked`` does, the CLI's own output, the numbers docs/apollo.md
publishes, and eq 1 for the eigen axis; none of it goes through the explorer.
"""

from __future__ import annotations

import importlib.resources
import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from helpers.explorer_oracle import expected, parse_readout, quat_matrix

import solver
import solver.cli
from explorer.scenario import animations, flown
from explorer.scenario.params import METHODS, Method
from explorer.scenario.presets import APOLLO16, FLOWN
from explorer.scenario.tour import Obj
from solver import ARCSEC, DEG, accuracy
from solver.jsonio import read_docked, read_options
from solver.problems import DockedProblem

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "explorer" / "data" / "flown" / "apollo16_095.json"
ATOL_DEG = 6e-5  # the readout prints 4 decimals


@pytest.fixture(scope="module")
def oracle():
    doc = json.loads(FILE.read_text())
    problem = read_docked(doc)
    index = read_options(doc).docking_index
    assert isinstance(problem, DockedProblem)
    csm, lm = problem.csm_gimbals, problem.lm_gimbals
    eigen = solver.docked_torquing_angles(
        csm, lm, mode=problem.mode, x_axis_attitude=problem.x_axis_attitude, details=True
    )
    conv = solver.transfer_torquing_angles(csm[0], lm[0], docking_index=index)
    return {"csm": csm, "lm": lm, "eigen": eigen, "conventional": conv, "index": index}


@pytest.fixture
def session(session):
    """conftest's tab, on the Apollo 16 preset."""
    session.panel.preset.value = APOLLO16
    assert session.wait_idle()
    return session


def turned_arcsec(torquing: np.ndarray) -> float:
    m = solver.torquing_matrix(torquing)
    return float(np.arccos(np.clip((np.trace(m) - 1) / 2, -1, 1))) / ARCSEC


def test_the_readout_is_imu_solve_on_the_flown_file(session, oracle, capsys):
    content = session.panel.readout.content
    got = parse_readout(content)
    assert "true" not in got and "| True |" not in content
    assert "no ground truth" in content and "same REFSMMAT" in content
    e, c = oracle["eigen"], oracle["conventional"]
    np.testing.assert_allclose(got["eigen"][:3], e.torquing / DEG, atol=ATOL_DEG)
    np.testing.assert_allclose(got["conventional"][:3], c.torquing / DEG, atol=ATOL_DEG)
    # The CLI's answer on the same file, and the numbers docs/apollo.md publishes.
    assert solver.cli.main(["docked", str(FILE), "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(
        got["eigen"][:3], [cli["torquing_deg"][k] for k in "xyz"], atol=ATOL_DEG
    )
    np.testing.assert_allclose(
        got["conventional"][:3],
        [cli["conventional"]["torquing_deg"][k] for k in "xyz"],
        atol=ATOL_DEG,
    )
    np.testing.assert_array_equal(np.round(got["eigen"][:3], 3), [-0.045, 0.129, -0.195])
    np.testing.assert_array_equal(np.round(got["conventional"][:3], 3), [-0.087, 0.098, -0.434])
    # The last column: how far each answer turns the platform (docs/apollo.md: 858 and 1632 arcsec).
    assert got["eigen"][3] == pytest.approx(turned_arcsec(e.torquing), abs=0.06)
    assert got["conventional"][3] == pytest.approx(turned_arcsec(c.torquing), abs=0.06)
    assert round(got["eigen"][3]) == 858 and round(got["conventional"][3]) == 1632
    diff = re.search(r"the two answers differ by ([\d.]+) arcsec", content)
    assert diff and float(diff.group(1)) == pytest.approx(
        cli["conventional"]["difference_arcsec"], abs=0.06
    )
    # Geometry and the small-phi warning, as the CLI gives them.
    assert cli["phi1_deg"] == pytest.approx(6.48, abs=0.005)
    assert "phi1 = 6.48" in content and "(between RV1 and the docked X axis)" in content
    assert "phi1 = 6.4828 deg is below 30 deg" in content
    assert cli["warnings"][0] in content
    # The predicted error the CLI prints (300.2 arcsec for CDU-quantized readings).
    pred = accuracy.predicted_docked_error(
        oracle["csm"], oracle["lm"], mode=2, x_axis_attitude=1, noise="cdu"
    )
    m = re.search(r"eigen vector method, mode 2: \*\*([\d.]+) arcsec", content)
    assert m and float(m.group(1)) == pytest.approx(float(pred.total) / ARCSEC, abs=0.06)
    assert "unknown for flown readings" in content
    # The LM gimbals the conventional transfer wants, beside what the LM's IMU read.
    assert "The LM's IMU read 293.38, 289.25, 354.91." in content


def test_the_preset_text_tells_the_history(session):
    text = session.panel.preset_text.content
    assert text.startswith(f"*{APOLLO16}:*")
    for fact in ("095:23:24", "096:02:20", "minus 3.5", "never flown", "P52"):
        assert fact in text, fact
    assert session.params().method == METHODS[1] and session.params().x_axis_attitude == 1


def inertial_axis(b_a: np.ndarray, b_b: np.ndarray) -> np.ndarray:
    """The inertial rotation axis from attitude a to b (scipy), as the other tests take it."""
    from scipy.spatial.transform import Rotation

    v = Rotation.from_matrix(b_b.T @ b_a).as_rotvec()
    return v / np.linalg.norm(v)


def arrow(node) -> np.ndarray:
    return quat_matrix(np.asarray(node.wxyz)) @ [1.0, 0.0, 0.0]


def test_the_scene_shows_the_readings_as_measured(session, server, oracle):
    session.controls.handles["exaggeration"].value = 1.0  # a view control: the preset stays
    assert session.wait_idle()
    assert session.panel.preset.value == APOLLO16
    stack = session.stack
    # Each IMU's nav base from its own readings, both platforms on one REFSMMAT (= I).
    b_csm, b_lm = solver.smnb(oracle["csm"]), solver.smnb(oracle["lm"])
    np.testing.assert_allclose(quat_matrix(np.asarray(stack.csm.wxyz)), b_csm[0].T, atol=1e-6)
    np.testing.assert_allclose(quat_matrix(np.asarray(stack.lm.wxyz)), b_lm[0].T, atol=1e-6)
    for node in (stack.csm_platform, stack.lm_platform, stack.lm_desired):
        np.testing.assert_allclose(quat_matrix(np.asarray(node.wxyz)), np.eye(3), atol=1e-6)
    # RV1 as each IMU measures it, and the docked X axis (CSM -X, LM +X at attitude 1).
    np.testing.assert_allclose(arrow(stack.eigen[Obj.RV1_CSM]), inertial_axis(*b_csm), atol=1e-9)
    np.testing.assert_allclose(arrow(stack.eigen[Obj.RV1_LM]), inertial_axis(*b_lm), atol=1e-9)
    np.testing.assert_allclose(arrow(stack.eigen[Obj.RV2_CSM]), -b_csm[0, 0], atol=1e-9)
    np.testing.assert_allclose(arrow(stack.eigen[Obj.RV2_LM]), b_lm[0, 0], atol=1e-9)
    assert all(n.visible for n in stack.eigen.values())
    assert stack.eigen_labels[Obj.RV2_CSM].text == "docked X (CSM)"
    # The two IMUs' RV1 differ by a tenth of a degree: the readings' own disagreement.
    split = np.arccos(inertial_axis(*b_csm) @ inertial_axis(*b_lm)) / DEG
    assert 0.05 < split < 0.5
    # The result triads: where each answer would torque the LM platform.
    for node, sol in (
        (stack.eigen_result, oracle["eigen"]),
        (stack.conventional_result, oracle["conventional"]),
    ):
        np.testing.assert_allclose(
            quat_matrix(np.asarray(node.wxyz)), solver.torquing_matrix(sol.torquing).T, atol=1e-6
        )
        assert node.visible
    # Attitude 3 does not exist in the readings: the stack stays at attitude 2.
    session.controls.handles["attitude"].value = "3"
    assert session.wait_idle()
    np.testing.assert_allclose(quat_matrix(np.asarray(stack.csm.wxyz)), b_csm[1].T, atol=1e-6)
    assert session.last_error is None


@pytest.mark.parametrize(
    "key,value", [("iga1", 100.0), ("mis_y", 0.5), ("noise", "none"), ("method", METHODS[0])]
)
def test_a_physics_control_leaves_the_readings_for_a_simulation(session, key, value):
    handle = session.controls.handles[key]
    handle.value = value.value if hasattr(value, "value") else value
    assert session.wait_idle()
    assert session.panel.preset.value == "(custom)"
    assert "simulated scenario again" in session.panel.preset_text.content
    content = session.panel.readout.content
    assert "| True |" in content and "no ground truth" not in content
    p = session.params()
    exp = expected(p)
    got = parse_readout(content)
    np.testing.assert_allclose(got["true"], exp.readings.true_torquing / DEG, atol=ATOL_DEG)
    np.testing.assert_allclose(got["conventional"][:3], exp.conventional.torquing / DEG, atol=6e-5)
    # And back: the preset shows the readings again.
    session.panel.preset.value = APOLLO16
    assert session.wait_idle()
    assert "no ground truth" in session.panel.readout.content


@pytest.mark.slow
def test_the_walk_through_works_on_the_readings(session, oracle, monkeypatch):
    from explorer.scenario.tour import steps

    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    texts = []
    for _ in steps(Method.MODE2):
        session.walk(+1)
        assert session.wait_idle()
        texts.append(session.panel.walk_text.content)
    joined = "\n".join(texts)
    assert texts[0].startswith("**Step 1 of 8, mode 2.**")
    assert "IGA 109.190, MGA 5.030, OGA 2.680 deg" in joined  # the CSM's Noun 20 at 095:23
    e = oracle["eigen"]
    rv1 = re.search(r"RV1 CSM = \(([^)]*)\)", joined)
    assert rv1
    np.testing.assert_allclose([float(v) for v in rv1.group(1).split(",")], e.rv1_csm, atol=1e-5)
    ang = re.search(r"Y = ([-+\d.]+) deg, Z = ([-+\d.]+) deg, X = ([-+\d.]+) deg", joined)
    assert ang
    y, z, x = (float(v) for v in ang.groups())
    np.testing.assert_allclose([x, y, z], e.torquing / DEG, atol=6e-5)
    assert "no ground truth" in texts[6] and "true angles are" not in joined
    assert "torqued by the eigen vector method" in session.panel.readout.content
    assert session.stack.lm_label.text == "LM platform, torqued"
    # One caption says how the turns are drawn (flown: no truth, so turns, not errors).
    assert session.stack.exaggeration_label.text.startswith("turns and splits drawn x100")
    assert session.panel.preset.value == APOLLO16 and session.last_error is None


def test_the_readings_are_read_from_the_file_and_shipped_in_the_wheel():
    doc = json.loads(FILE.read_text())
    for key, g in (("csm_gimbals_deg", FLOWN.csm_gimbals), ("lm_gimbals_deg", FLOWN.lm_gimbals)):
        n20 = np.mod(g[:, [2, 0, 1]] / DEG, 360.0)  # (IGA, MGA, OGA) as Noun 20 reads them
        np.testing.assert_allclose(n20, doc[key], atol=1e-9)
    assert FLOWN.docking_index / DEG == pytest.approx(doc["docking_index_deg"])
    # Package data (explorer/data/), read as the package's resource: the wheel carries it.
    wheel = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["hatch"]["build"]
    assert "explorer" in wheel["targets"]["wheel"]["packages"]
    assert FILE == ROOT / "explorer" / "data" / "flown" / flown.FLOWN_FILE
    resource = importlib.resources.files("explorer").joinpath("data", "flown", flown.FLOWN_FILE)
    assert resource.read_text() == FILE.read_text()
