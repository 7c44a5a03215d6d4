"""The explorer in-process: a session on a real server (port 0), GUI values set from Python,
scene poses and readout checked against the solver and the simulator."""

from __future__ import annotations

import json
import re
import threading

import numpy as np
import pytest
from helpers.explorer_controls import record_stack_poses, set_values
from helpers.explorer_oracle import expected, parse_readout, quat_matrix

import solver
import solver.cli
from explorer.scenario import animations
from explorer.scenario.params import METHODS, SPECS, Noise, Params
from explorer.scenario.presets import APOLLO16, PRESET_NAMES, PRESETS
from explorer.scenario.tour import Obj
from explorer.scene.meshes import CSM_IMU, LM_IMU, csm_parts, extent, lm_parts
from explorer.tab.session import Session
from solver import ARCSEC, DEG

ATOL_DEG = 6e-5  # the readout prints 4 decimals


def assert_readout_matches(s: Session) -> None:
    p = s.params()
    exp = expected(p)
    got = parse_readout(s.panel.readout.content)
    assert exp.eigen is not None
    np.testing.assert_allclose(got["eigen"][:3], exp.eigen.torquing / DEG, atol=ATOL_DEG)
    np.testing.assert_allclose(got["eigen"][3], exp.residual_eigen, atol=0.06)
    np.testing.assert_allclose(
        got["conventional"][:3], exp.conventional.torquing / DEG, atol=ATOL_DEG
    )
    np.testing.assert_allclose(got["conventional"][3], exp.residual_conventional, atol=0.06)
    np.testing.assert_allclose(got["true"], exp.readings.true_torquing / DEG, atol=ATOL_DEG)


def same_rotation(wxyz: np.ndarray, m: np.ndarray, atol: float = 1e-6) -> None:
    np.testing.assert_allclose(quat_matrix(np.asarray(wxyz)), m, atol=atol)


def test_meshes_are_roughly_to_scale():
    assert 10.5 < extent(csm_parts()) < 11.5  # CSM about 11 m
    assert 6.5 < extent(lm_parts()) < 7.5  # LM about 7 m


def test_default_readout_matches_the_solver(session):
    assert "**Torquing angles**" in session.panel.readout.content
    assert_readout_matches(session)
    assert "phi1 = 60.0" in session.panel.readout.content


def test_slider_change_updates_readout_and_scene(session):
    set_values(session, iga2=80.0, mga3=-6.0)
    assert session.params().value("iga2") == 80.0
    assert_readout_matches(session)
    exp = expected(session.params())
    r = exp.readings
    for att in (1, 2, 3):
        set_values(session, attitude=att)
        j = att - 1
        same_rotation(session.stack.csm.wxyz, r.csm_attitudes[j].T)
        same_rotation(session.stack.lm.wxyz, r.lm_attitudes[j].T)
        np.testing.assert_allclose(
            session.stack.csm_platform.position, r.csm_attitudes[j].T @ CSM_IMU, atol=1e-9
        )
        np.testing.assert_allclose(
            session.stack.lm_platform.position, r.lm_attitudes[j].T @ LM_IMU, atol=1e-9
        )


def test_platform_triads_are_oriented_in_inertial_space(session):
    set_values(session, lmp_x=10.0, lmp_y=-20.0, lmp_z=30.0, desired_on=True, des_x=5.0)
    r = expected(session.params()).readings
    same_rotation(session.stack.csm_platform.wxyz, r.refsmmat_csm.T)
    same_rotation(session.stack.lm_platform.wxyz, r.refsmmat_lm.T)
    same_rotation(session.stack.lm_desired.wxyz, r.refsmmat_lm_desired.T)
    assert_readout_matches(session)


def inertial_axis(b_a: np.ndarray, b_b: np.ndarray) -> np.ndarray:
    """The stack's inertial rotation axis from attitude a to b (scipy)."""
    from scipy.spatial.transform import Rotation

    v = Rotation.from_matrix(b_b.T @ b_a).as_rotvec()  # active inertial rotation
    return v / np.linalg.norm(v)


def arrow_direction(node) -> np.ndarray:
    return quat_matrix(np.asarray(node.wxyz)) @ [1.0, 0.0, 0.0]


def test_eigen_arrows_lie_along_the_true_rotation_axes(session):
    set_values(session, exaggeration=1.0)  # the LM's axes are drawn at their true place
    r = expected(session.params()).readings
    for j, arrows in ((0, (Obj.RV1_CSM, Obj.RV1_LM)), (1, (Obj.RV2_CSM, Obj.RV2_LM))):
        axis = inertial_axis(r.csm_attitudes[j], r.csm_attitudes[j + 1])
        for obj in arrows:
            np.testing.assert_allclose(arrow_direction(session.stack.eigen[obj]), axis, atol=2e-4)


def test_tunnel_flex_splits_the_csm_and_lm_axes(session):
    set_values(session, flex=0.5, noise="none")
    split = np.arccos(
        np.clip(
            arrow_direction(session.stack.eigen[Obj.RV2_CSM])
            @ arrow_direction(session.stack.eigen[Obj.RV2_LM]),
            -1,
            1,
        )
    )
    assert split > 0.1 * DEG
    assert "disagree" in session.panel.readout.content
    assert_readout_matches(session)


def test_noise_modes(session):
    set_values(session, noise="none")
    assert parse_readout(session.panel.readout.content)["eigen"][3] == pytest.approx(0.0, abs=0.05)
    set_values(session, noise="CDU quantization")
    assert 1.0 < parse_readout(session.panel.readout.content)["eigen"][3] < 200.0
    set_values(session, noise="Gaussian", sigma=100.0)
    assert_readout_matches(session)
    before = session.panel.readout.content
    session.request("reseed")
    assert session.wait_idle()
    assert session.panel.readout.content != before
    assert_readout_matches(session)


def test_navigation_base_misalignment_breaks_only_the_conventional_method(session):
    set_values(session, noise="none", mis_x=4.0, mis_y=-3.0, mis_z=6.0)
    got = parse_readout(session.panel.readout.content)
    assert got["eigen"][3] < 0.05
    assert got["conventional"][3] == pytest.approx(np.sqrt(16 + 9 + 36) * 3600, rel=1e-4)
    assert_readout_matches(session)


def test_mode2_and_the_x_axis_attitude(session):
    for xa in (1, 2):
        # A roll about the docking axis only: mode 2's X axes stay antiparallel.
        set_values(session, method=METHODS[1], x_axis_attitude=xa, noise="none", mis_y=0, mis_z=0)
        assert "Eigen vector, mode 2" in session.panel.readout.content
        assert "phi2 = —" in session.panel.readout.content
        exp = expected(session.params())
        np.testing.assert_allclose(
            parse_readout(session.panel.readout.content)["eigen"][:3],
            exp.eigen.torquing / DEG,
            atol=ATOL_DEG,
        )
        assert parse_readout(session.panel.readout.content)["eigen"][3] < 0.05


def test_degenerate_geometry_shows_a_message_and_keeps_the_last_good_scene(session):
    before = {name: np.array(node.wxyz) for name, node in session.stack.eigen.items()}
    csm_before = np.array(session.stack.csm.wxyz)
    # Attitude 2 = attitude 1, all at once (one by one, the steps between are good cases).
    session.apply_params(session.params().with_(iga2=20.0, mga2=10.0, oga2=30.0))
    assert session.wait_idle()
    text = session.panel.readout.content
    assert "Eigen vector method refused" in text and re.search(r"phi1 = 0\.0000 deg", text)
    assert "maneuver between 30 and 150 deg" in text
    for name, node in session.stack.eigen.items():
        np.testing.assert_array_equal(node.wxyz, before[name])
    np.testing.assert_array_equal(session.stack.csm.wxyz, csm_before)
    assert session.last_error is None
    set_values(session, oga2=60.0)  # and it recovers
    assert "refused" not in session.panel.readout.content


@pytest.mark.slow
def test_torque_button_turns_the_lm_platform_onto_the_desired_one(session, monkeypatch):
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    set_values(
        session, noise="none", lmp_x=20.0, lmp_y=-35.0, lmp_z=15.0, desired_on=True, des_z=10.0
    )
    session.request("torque")
    assert session.wait_idle()
    r = expected(session.params()).readings
    same_rotation(session.stack.lm_platform.wxyz, r.refsmmat_lm_desired.T, atol=1e-5)
    assert (
        "LM platform shown:** torqued by the eigen vector method" in session.panel.readout.content
    )
    # The torque state survives every redraw: another attitude, NB triads, Play, Export.
    set_values(session, attitude=3, show_nb=True)
    for action in ("play", "export"):
        session.request(action)
        assert session.wait_idle()
    same_rotation(session.stack.lm_platform.wxyz, r.refsmmat_lm_desired.T, atol=1e-5)
    assert "torqued by" in session.panel.readout.content
    set_values(session, lmp_x=21.0)  # a new scenario resets the platform
    same_rotation(session.stack.lm_platform.wxyz, expected(session.params()).readings.refsmmat_lm.T)
    assert "before torquing" in session.panel.readout.content


@pytest.mark.slow
def test_torque_with_the_conventional_method_leaves_the_misalignment(session, monkeypatch):
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    set_values(session, noise="none", mis_x=0, mis_y=3.0, mis_z=0, method=METHODS[2])
    set_values(session, exaggeration=1.0)
    session.request("torque")
    assert session.wait_idle()
    r = expected(session.params()).readings
    shown = quat_matrix(np.asarray(session.stack.lm_platform.wxyz)).T
    error = solver.platform_error(shown, r.refsmmat_lm_desired) / ARCSEC
    assert error == pytest.approx(3.0 * 3600, rel=1e-4)
    assert re.search(
        r"torqued by the conventional transfer; it is 10800\.0 arcsec",
        session.panel.readout.content,
    )
    # Drawn exaggerated, it sits on the pink triad: turned 10 times as far.
    set_values(session, exaggeration=10.0)
    shown = quat_matrix(np.asarray(session.stack.lm_platform.wxyz)).T
    assert solver.platform_error(shown, r.refsmmat_lm_desired) / DEG == pytest.approx(
        30.0, rel=1e-4
    )
    np.testing.assert_allclose(
        session.stack.lm_platform.wxyz, session.stack.conventional_result.wxyz, atol=1e-9
    )


@pytest.mark.slow
def test_play_maneuver_turns_about_the_axes_and_returns(session, monkeypatch):
    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.3)
    r = expected(session.params()).readings
    seen = record_stack_poses(session, monkeypatch)
    session.request("play")
    assert session.wait_idle()
    assert len(seen) > 10
    # Mid-leg attitudes lie on the rotation about the first eigen axis.
    axis = inertial_axis(r.csm_attitudes[0], r.csm_attitudes[1])
    mid = seen[len(seen) // 4]
    turned = inertial_axis(r.csm_attitudes[0], mid)
    np.testing.assert_allclose(turned, axis, atol=1e-9)
    np.testing.assert_allclose(seen[-1], r.csm_attitudes[0], atol=1e-12)  # back at attitude 1


def test_export_is_what_imu_solve_reads(session, tmp_path, capsys):
    set_values(session, desired_on=True, des_y=12.0)
    session.request("export")
    assert session.wait_idle()
    text = session.panel.readings.export_text.content
    doc = json.loads(text.split("```json\n")[1].split("```")[0])
    # The readings as the DSKY shows them: to 0.01 deg.
    exp = expected(session.params())
    want = np.round(exp.readings.csm_gimbals / DEG, 2)
    np.testing.assert_array_equal(doc["csm_gimbals_deg"], want)
    assert all(len(f"{v}".split(".")[-1]) <= 2 for row in doc["lm_gimbals_deg"] for v in row)
    path = tmp_path / "readings.json"
    path.write_text(json.dumps(doc))
    assert solver.cli.main(["docked", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ref = solver.docked_torquing_angles(
        want * DEG,
        np.round(exp.readings.lm_gimbals / DEG, 2) * DEG,
        refsmmat_csm=np.eye(3),
        refsmmat_lm_desired=exp.readings.refsmmat_lm_desired,
    )
    np.testing.assert_allclose(
        [out["torquing_deg"][k] for k in "xyz"], ref.torquing / DEG, atol=1e-6
    )


@pytest.mark.parametrize("name", [n for n in PRESET_NAMES if n != APOLLO16])
@pytest.mark.slow
def test_presets_apply_whole_scenarios_with_explanations(session, name):
    session.panel.preset.value = name
    assert session.wait_idle()
    p = next(x for x in PRESETS if x.name == name).params()
    assert session.params() == p
    text = session.panel.preset_text.content
    assert text.startswith(f"*{name}:*")
    story = text.split("\n\n")[0]  # the text; a flown preset's table follows
    assert 2 <= story.count(". ") + story.endswith(".") <= 5
    content = session.panel.readout.content
    assert_readout_matches(session)
    if name.startswith("Poor"):
        assert (
            "phi1 = " in content and "below 30 deg" in content and "outside 30-150 deg" in content
        )
    if name == "Mode 2, X-axis assumption violated":
        assert "disagree on theta" in content
    if name == "Gimbal lock danger":
        assert "CSM at attitude 2: |MGA| = 75.10 deg" in content
        assert session.params().attitude == 2  # the attitude in question is the one shown
    if name == "Tunnel flex":
        assert "disagree" in content
    if name.startswith("Large"):
        assert parse_readout(content)["conventional"][3] > 20000
    if name.startswith("Apollo 13"):
        # The flown numbers (Apollo 13 air-to-ground, 058:02 GET): LM 302.43, 347.78, 008.13.
        assert "(Noun 20 order OGA, IGA, MGA): 302.43, 347.78, 008.13" in content
    mis = np.hypot(np.hypot(p.mis_x, p.mis_y), p.mis_z)
    if mis == 0:  # the text must say why the conventional method does well here
        assert "with no navigation-base misalignment" in content
    # Moving a control afterwards makes the scenario custom again.
    session.controls.handles["iga1"].value = 21.0
    assert session.wait_idle()
    assert session.panel.preset.value == "(custom)"


def test_a_burst_of_updates_coalesces_and_ends_consistent(session):
    rng = np.random.default_rng(0)
    values = rng.uniform(0, 60, 300).round(1)
    start = session.state.computations

    def hammer(chunk):
        for v in chunk:
            session.controls.handles["iga1"].value = float(v)

    threads = [threading.Thread(target=hammer, args=(c,)) for c in np.array_split(values, 16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert session.wait_idle()
    final = session.controls.handles["iga1"].value
    assert session.params().value("iga1") == final
    assert session.state.computations - start < 150
    assert_readout_matches(session)


def test_programmatic_bad_values_are_clamped_or_refused(session):
    session.controls.handles["iga1"].value = 1e9
    assert session.wait_idle()
    assert session.params().value("iga1") == SPECS["iga1"].hi
    assert "clamped to 360" in session.panel.readout.content
    session.controls.handles["mga1"].value = float("nan")
    assert session.wait_idle()
    assert session.params().value("mga1") == 10.0
    assert "refused `nan`" in session.panel.readout.content
    session.controls.handles["method"].value = "Mode 9"
    assert session.wait_idle()
    assert session.params().method == METHODS[0]
    assert_readout_matches(session)


def test_navigation_base_triads_switch_on(session):
    assert not session.stack.csm_nb.visible
    set_values(session, show_nb=True, attitude=2)
    assert session.stack.csm_nb.visible and session.stack.lm_nb.visible
    r = expected(session.params()).readings
    same_rotation(session.stack.lm_nb.wxyz, r.lm_attitudes[1].T)


def test_star_tab(session):
    names = session.controls.handles["star1"].options
    session.controls.handles["star1"].value = names[10]
    session.controls.handles["star2"].value = names[20]
    set_values(session, smis_x=1.0, ssigma=0.0)
    text = session.panel.stars.readout.content
    assert names[10].split(" ", 1)[1] in text and names[20].split(" ", 1)[1] in text
    sv = session.state.star
    assert sv is not None and sv.residual is not None and sv.residual < 1e-6
    m = re.search(r"\| 1972 method \| ([-+\d.]+) \| ([-+\d.]+) \| ([-+\d.]+) \|", text)
    present = solver.rotations.rotation_from_vector(np.array([1.0, -0.25, 0.1]) * DEG)
    truth = solver.simulate.true_torquing_angles(present, np.eye(3))
    np.testing.assert_allclose([float(g) for g in m.groups()], truth / DEG, atol=ATOL_DEG)
    catalog = session.catalog
    direction = quat_matrix(np.asarray(session.sky.catalog_lines[0].wxyz)) @ [1.0, 0, 0]
    np.testing.assert_allclose(
        direction, catalog[10].vector / np.linalg.norm(catalog[10].vector), atol=1e-6
    )
    set_values(session, ssigma=60.0)
    assert "Residual after torquing" in session.panel.stars.readout.content
    assert session.state.star.residual > 1.0


def test_parallel_stars_are_refused_in_the_panel(session):
    names = session.controls.handles["star1"].options
    session.controls.handles["star1"].value = names[3]
    session.controls.handles["star2"].value = names[3]
    assert session.wait_idle()
    assert (
        "Refused" in session.panel.stars.readout.content
        and "deg apart" in session.panel.stars.readout.content
    )


def test_params_round_trip_through_the_controls(session):
    p = Params().with_(
        iga1=33.3,
        mis_x=1.25,
        noise=Noise.GAUSSIAN,
        sigma=42.0,
        method=METHODS[1],
        x_axis_attitude=2,
        attitude=3,
        star1=5,
    )
    session.apply_params(p)
    assert session.wait_idle()
    assert session.params() == p
    assert session.controls.handles["iga1"].value == 33.3
    assert session.controls.handles["star1"].value == session.controls.handles["star1"].options[5]


def test_residuals_are_in_arcsec(session):
    set_values(session, noise="none", mis_x=1.0, mis_y=0, mis_z=0, method=METHODS[2])
    got = parse_readout(session.panel.readout.content)
    assert got["conventional"][3] == pytest.approx(3600.0, rel=1e-4)
    assert expected(session.params()).residual_conventional * ARCSEC == pytest.approx(
        1.0 * DEG, rel=1e-4
    )


def test_predicted_error_is_shown_next_to_the_torquing_angles(session):
    from solver import accuracy

    exp = expected(session.params())
    pred = accuracy.predicted_docked_error(exp.readings.csm_gimbals, exp.readings.lm_gimbals)
    content = session.panel.readout.content
    assert "for CDU-quantized readings (sigma 11.4 arcsec each)" in content
    m = re.search(
        r"eigen vector method, mode 1: \*\*([\d.]+) arcsec\*\* \(about X ([\d.]+), Y ([\d.]+), Z ([\d.]+)\)",
        content,
    )
    # The conventional transfer's: the misalignment and sqrt(6) reading errors in quadrature.
    p = session.params()
    mis = np.sqrt(p.mis_x**2 + p.mis_y**2 + p.mis_z**2) * 3600
    sigma = solver.CDU_COUNT / np.sqrt(12) / ARCSEC
    m_conv = re.search(r"conventional transfer: \*\*([\d.]+) arcsec", content)
    assert m_conv and float(m_conv.group(1)) == pytest.approx(
        np.hypot(mis, np.sqrt(6) * sigma), abs=0.06
    )
    assert m, session.panel.readout.content
    assert float(m.group(1)) == pytest.approx(float(pred.total) / ARCSEC, abs=0.06)
    np.testing.assert_allclose(
        [float(g) for g in m.groups()[1:]], pred.per_axis / ARCSEC, atol=0.06
    )
    set_values(session, noise="Gaussian", sigma=60.0)
    m2 = re.search(
        r"for Gaussian reading noise, sigma 60 arcsec:\n\n- eigen vector method, mode 1: \*\*([\d.]+) arcsec",
        session.panel.readout.content,
    )
    exp2 = expected(session.params())
    pred2 = accuracy.predicted_docked_error(
        exp2.readings.csm_gimbals, exp2.readings.lm_gimbals, noise=60 * ARCSEC
    )
    assert m2 and float(m2.group(1)) == pytest.approx(float(pred2.total) / ARCSEC, abs=0.06)


def test_accuracy_map_marks_the_current_geometry(session):
    import base64
    import io

    from PIL import Image

    from explorer.scenario import accuracy_map as computed
    from explorer.text import accuracy_map
    from solver import study

    content = session.panel.map_html.content
    src = re.search(r'src="data:image/png;base64,([^"]+)"', content)
    assert src, content[:200]
    img = np.asarray(Image.open(io.BytesIO(base64.b64decode(src[1]))).convert("RGB"))
    n = len(computed.ANGLES_DEG) * accuracy_map.PIXELS
    assert img.shape == (n, n, 3)
    # Axes, ticks and a colour scale around the map, as text of the page.
    text = re.sub(r"<[^>]+>", " ", content)
    for word in ("theta, deg", "phi, deg", "arcsec", *map(str, accuracy_map.TICKS_DEG)):
        assert word in text, word
    assert all(str(v) in text for v in accuracy_map.BAR_TICKS_ARCSEC)
    assert "linear-gradient(" in content
    # The marker: white at its centre, where the base map has no white.
    base = accuracy_map.base_image(1, computed.grid(1))
    assert not (base == 255).all(axis=-1).any()
    assert (img == 255).all(axis=-1).sum() > 0
    assert "this case" in session.panel.map_text.content
    # The map agrees with a Monte Carlo of the simulator at one of its cells.
    cell = study.docked_cell(4, 2000, 60, 90, 1, study.Noise.parse("cdu"))
    assert computed.lookup(1, 60, 90) == pytest.approx(cell.rms_arcsec, rel=0.15)
    set_values(session, method=METHODS[1])
    assert "mode 2" in session.panel.map_text.content


@pytest.mark.parametrize("method", [METHODS[0], METHODS[1]])
@pytest.mark.slow
def test_walk_through_shows_each_step_with_the_solvers_numbers(session, monkeypatch, method):
    from explorer.scenario.tour import steps

    monkeypatch.setattr(animations, "MANEUVER_SECONDS", 0.1)
    monkeypatch.setattr(animations, "TORQUE_SECONDS", 0.1)
    set_values(session, method=method, noise="none", mis_y=0, mis_z=0)
    mode = session.params().mode()
    exp = expected(session.params())
    sol = solver.docked_torquing_angles(
        exp.readings.csm_gimbals[: 4 - mode],
        exp.readings.lm_gimbals[: 4 - mode],
        mode=mode,
        details=True,
    )
    tour = steps(session.params().method)
    texts = []
    for i in range(len(tour)):
        session.walk(+1)
        assert session.wait_idle()
        text = session.panel.walk_text.content
        assert text.startswith(f"**Step {i + 1} of {len(tour)}, mode {mode}.**")
        texts.append(text)
        # Only the step's objects are drawn.
        for name, node in session.stack.objects.items():
            # (mode 2's second axis, rv2, is the docked X axis, drawn where a step uses it)
            assert node.visible == (name in tour[i].objects), (i, name)
    joined = "\n".join(texts)
    for eq in ("eq 1", "eqs 2a", "eq 17", "eqs 8-9", "eqs 10-11", "eq 12", "eqs 13-16"):
        assert eq in joined, eq
    assert ("eqs 20a and 22a" in joined) == (mode == 2)
    rv1 = re.search(r"RV1 CSM = \(([^)]*)\)", joined)
    np.testing.assert_allclose([float(v) for v in rv1.group(1).split(",")], sol.rv1_csm, atol=1e-5)
    y, z, x = (
        float(v)
        for v in re.search(
            r"Y = ([-+\d.]+) deg, Z = ([-+\d.]+) deg, X = ([-+\d.]+) deg", joined
        ).groups()
    )
    np.testing.assert_allclose([x, y, z], sol.torquing / DEG, atol=6e-5)
    # The last step torqued the platform, and the state holds after the tour ends.
    assert "torqued by the eigen vector method" in session.panel.readout.content
    session.walk(None)
    assert session.wait_idle()
    assert all(
        node.visible
        for name, node in session.stack.objects.items()
        if name is not Obj.FRAME and not (mode == 2 and name in (Obj.RV2_CSM, Obj.RV2_LM))
    )
