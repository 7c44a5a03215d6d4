"""The IMU close-up's gimbals against an independent rotation library (scipy) and the simulator.

The conventions (docs/conventions.md): SMNB = Q3(OGA) Q2(MGA) Q1(IGA) maps SM to NB and equals scipy's
``Rotation.from_euler('YZX', [IGA, MGA, OGA]).as_matrix().T``; so the outer ring turns in
the case about X, the middle in the outer about Z, the inner (with the stable member) in
the middle about Y, each by minus its angle as an active rotation of the child.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers.explorer_oracle import quat_matrix
from scipy.spatial.transform import Rotation

from explorer.scenario import docked as model
from explorer.scenario.gimbal_pose import Ring, gimbal_pose, lock_angle
from explorer.scenario.presets import preset
from explorer.scene.closeup_layout import layout, screen_angle
from explorer.scene.gimbal_scene import GimbalScene, Imu
from solver import DEG
from solver import simulate as sim

AXIS = {Ring.OUTER: "x", Ring.MIDDLE: "z", Ring.INNER: "y"}
ANGLE = {Ring.INNER: 0, Ring.MIDDLE: 1, Ring.OUTER: 2}


def random_case(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(B, gimbals, REFSMMAT): a random platform and vehicle, the gimbals read by the simulator."""
    refsmmat = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    b = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    gimbals = sim.gimbal_angles(b @ refsmmat.T)  # SMNB = B REFSMMAT^T
    return b, gimbals, refsmmat


def test_each_ring_turns_about_its_own_axis_by_its_angle(rng):
    for _ in range(50):
        b, g, _ = random_case(rng)
        pose = gimbal_pose(b, g)
        for ring in Ring:
            want = Rotation.from_euler(AXIS[ring], -g[ANGLE[ring]]).as_matrix()
            np.testing.assert_allclose(pose.local[ring], want, atol=1e-12)


def test_the_rings_composed_are_smnb_and_leave_the_stable_member_in_space(rng):
    for _ in range(50):
        b, g, refsmmat = random_case(rng)
        pose = gimbal_pose(b, g)
        composed = pose.local[Ring.OUTER] @ pose.local[Ring.MIDDLE] @ pose.local[Ring.INNER]
        scipy_smnb = Rotation.from_euler("YZX", g).as_matrix().T
        np.testing.assert_allclose(composed, scipy_smnb, atol=1e-12)
        np.testing.assert_allclose(pose.world(Ring.INNER), refsmmat.T, atol=1e-9)
        np.testing.assert_allclose(pose.axis(Ring.OUTER), b[0], atol=1e-12)  # NB X in space
        np.testing.assert_allclose(pose.axis(Ring.INNER), refsmmat[1], atol=1e-9)  # SM Y
        assert lock_angle(pose) == pytest.approx(math.pi / 2 - abs(g[1]), abs=1e-9)


def test_the_close_up_scene_is_posed_as_scipy_says(server, rng):
    """The scene's nodes, read back from viser's handles, compose to SMNB (scipy)."""
    scene = GimbalScene(server.scene)
    cases = {imu: random_case(rng) for imu in Imu}
    poses = {imu: gimbal_pose(b, g) for imu, (b, g, _) in cases.items()}
    scene.place(layout(poses[Imu.CSM]))
    scene.show(poses, attitude=1)
    for imu, (b, g, refsmmat) in cases.items():
        nodes = scene.imus[imu]
        case = quat_matrix(np.asarray(nodes.case.wxyz))
        rings = [quat_matrix(np.asarray(nodes.rings[r].wxyz)) for r in Ring]
        np.testing.assert_allclose(case, b.T, atol=1e-9)
        np.testing.assert_allclose(
            rings[0] @ rings[1] @ rings[2], Rotation.from_euler("YZX", g).as_matrix().T, atol=1e-9
        )
        np.testing.assert_allclose(case @ rings[0] @ rings[1] @ rings[2], refsmmat.T, atol=1e-9)
        for ring in Ring:
            text = nodes.labels[ring].text
            angle = {Ring.INNER: "IGA", Ring.MIDDLE: "MGA", Ring.OUTER: "OGA"}[ring]
            assert text == f"{ring.value} {angle} {g[ANGLE[ring]] / DEG:.1f} deg"
        assert f"|MGA| {abs(g[1]) / DEG:.1f} deg" in nodes.gauge_label.text


def test_gauge_names_the_gimbal_lock_light_and_the_coarse_align(server):
    scene = GimbalScene(server.scene)
    states = {}
    for mga in (10.0, 75.0, 87.0):
        g = np.array([0.3, mga * DEG, 0.2])
        pose = gimbal_pose(np.eye(3), g)
        scene.show({Imu.CSM: pose, Imu.LM: pose}, attitude=1)
        states[mga] = scene.imus[Imu.CSM].gauge_label.text
    assert states[10.0].endswith(": ok")
    assert states[75.0].endswith("GIMBAL LOCK light")
    assert states[87.0].endswith("forced coarse align")


def test_gimbal_lock_preset_view_shows_inner_and_outer_axes_nearly_aligned():
    """The close-up's camera (its layout) sees both IMUs' inner and outer axes within 20 deg
    of each other on screen at the preset's attitude (|MGA| 75 deg), where the nominal
    preset shows them far apart."""
    angles = {}
    for name in ("Gimbal lock danger", "Nominal docked alignment"):
        p = preset(name).params()
        r = model.docked_view(p).readings
        j = p.attitude - 1
        poses = [
            gimbal_pose(r.csm_attitudes[j], r.csm_gimbals[j]),
            gimbal_pose(r.lm_attitudes[j], r.lm_gimbals[j]),
        ]
        lay = layout(poses[0])
        angles[name] = [
            screen_angle(lay, q.axis(Ring.INNER), q.axis(Ring.OUTER)) / DEG for q in poses
        ]
        # The camera looks down, and the two IMUs sit side by side across the screen.
        assert lay.direction[2] < 0
        np.testing.assert_allclose(lay.centers[1] - lay.centers[0], 4.6 * lay.right, atol=1e-12)
    assert max(angles["Gimbal lock danger"]) < 20.0, angles
    assert min(angles["Nominal docked alignment"]) > 45.0, angles


def test_pose_in_flight_reads_the_gimbals_the_simulator_would(rng):
    from explorer.scenario.gimbal_pose import pose_in_flight

    for _ in range(20):
        b, g, refsmmat = random_case(rng)
        pose = pose_in_flight(b, refsmmat)
        np.testing.assert_allclose(np.cos(pose.gimbals), np.cos(g), atol=1e-9)
        np.testing.assert_allclose(np.sin(pose.gimbals), np.sin(g), atol=1e-9)
        np.testing.assert_allclose(pose.world(Ring.INNER), refsmmat.T, atol=1e-9)


def test_view_closeup_shows_both_imus_at_the_attitude_shown(session):
    """View > IMU close-up: the stack makes way for the gimbals, which follow the readings of
    the attitude shown (composed: scipy's SMNB of the simulator's readings)."""
    from helpers.explorer_controls import set_values
    from helpers.explorer_oracle import expected

    assert not session.closeup.root.visible and session.stack.root.visible
    set_values(session, closeup=True)
    assert session.closeup.root.visible and not session.stack.root.visible
    for attitude in (1, 3, 2):
        set_values(session, attitude=attitude)
        r = expected(session.params()).readings
        j = attitude - 1
        for imu, gimbals, b in (
            (Imu.CSM, r.csm_gimbals[j], r.csm_attitudes[j]),
            (Imu.LM, r.lm_gimbals[j], r.lm_attitudes[j]),
        ):
            nodes = session.closeup.imus[imu]
            rings = [quat_matrix(np.asarray(nodes.rings[ring].wxyz)) for ring in Ring]
            np.testing.assert_allclose(
                rings[0] @ rings[1] @ rings[2],
                Rotation.from_euler("YZX", gimbals).as_matrix().T,
                atol=1e-9,
            )
            np.testing.assert_allclose(quat_matrix(np.asarray(nodes.case.wxyz)), b.T, atol=1e-9)
        assert session.closeup.caption.text.startswith(f"Attitude {attitude}:")
    set_values(session, closeup=False)
    assert session.stack.root.visible and not session.closeup.root.visible


def test_gimbal_lock_preset_in_the_close_up_says_how_far_apart_the_axes_are(session):
    from helpers.explorer_controls import set_values

    set_values(session, closeup=True)
    session.panel.preset.value = "Gimbal lock danger"
    assert session.wait_idle()
    r = model.docked_view(session.params()).readings
    mga = abs(r.csm_gimbals[1][1]) / DEG
    assert mga > 70
    text = session.closeup.lock_caption.text
    assert f"CSM: inner (purple) and outer (amber) axes {90 - mga:.1f} deg apart" in text
    assert session.closeup.imus[Imu.CSM].gauge_label.text.endswith("GIMBAL LOCK light")


def test_no_ring_label_sits_on_the_imus_title_or_on_another(rng):
    # The title ("CSM IMU") sits above the outer ring; a ring label at its bearing axis' upper
    # end wrote over it ("middle MGA 10.0 deg" on "CSM IMU" in the close-up): 22 % of random
    # poses put one within 0.5 m of it (on screen, about 45 px in the close-up).
    from explorer.scene.closeup_layout import label_ends
    from explorer.scene.gimbal_scene import REACH, TITLE_UP

    title = np.array([0.0, TITLE_UP])
    for _ in range(300):
        g = rng.uniform([0, -60, 0], [360, 60, 360]) * DEG
        pose = gimbal_pose(Rotation.random(random_state=rng).as_matrix(), g)
        lay = layout(pose)
        screen = np.stack([lay.right, lay.up])
        ends = label_ends(pose, lay, REACH, avoid=(title,))
        points = [screen @ (end * REACH[ring] * pose.axis(ring)) for ring, end in ends.items()]
        for j, p in enumerate(points):
            assert np.linalg.norm(p - title) >= 0.5, (g / DEG, j)
            for q in points[j + 1 :]:
                assert np.linalg.norm(p - q) >= 0.5, (g / DEG, j)
