"""The two-star tab's sky and star check, against the catalogue file, scipy and the solver.

The catalogue is read here with the csv module (not the explorer's loader); rotations come
from scipy; the misidentified case's check and torquing from the solver's public API.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from helpers.explorer_oracle import quat_matrix
from scipy.spatial.transform import Rotation

import solver
from explorer.scenario import stars as model
from explorer.scenario.params import Misidentified, Params
from explorer.scene.sky import SKY_RADIUS
from explorer.scene.sky_scene import SkyScene
from explorer.text import stars as readout
from solver import ARCSEC, DEG
from solver.stars import STAR_ANGLE_TOL

CSV = Path(__file__).resolve().parents[1] / "explorer" / "data" / "apollo_stars.csv"


def catalogue() -> tuple[list[str], np.ndarray]:
    with CSV.open() as f:
        rows = list(csv.DictReader(f))
    v = np.array([[float(r[k]) for k in "xyz"] for r in rows])
    return [r["name"] for r in rows], v / np.linalg.norm(v, axis=1, keepdims=True)


def x_axis(node) -> np.ndarray:
    return quat_matrix(np.asarray(node.wxyz)) @ [1.0, 0.0, 0.0]


def angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), a @ b))


def sky(server, p: Params) -> tuple[SkyScene, model.StarView]:
    scene = SkyScene(server.scene, model.load_catalog())
    view = model.star_view(p, scene.catalog)
    scene.show(view, p.exaggeration)
    return scene, view


def test_every_catalogue_star_is_on_the_sphere_and_named(server):
    scene, _ = sky(server, Params())
    names, v = catalogue()
    assert len(names) == 37
    np.testing.assert_allclose(
        np.asarray(scene.cloud.points, float), SKY_RADIUS * v, atol=1e-3
    )  # float16
    assert [label.text for label in scene.star_labels] == names
    shown = [label.visible for label in scene.star_labels]
    assert sum(shown) >= 30  # all but the highlighted pair and the few under their labels
    assert not shown[Params().star1] and not shown[Params().star2]
    # Seen in the page (docs/two-stars.png): "star 1: 01 Alpheratz" printed over Procyon and
    # Aldebaran, "star 2: 41 Dabih" ran into Nunki, "star 2 as sighted" into Acrux; their
    # names give way to the labels.
    for name in ("Procyon", "Aldebaran", "Nunki", "Acrux"):
        assert not shown[names.index(name)], name
    for name in ("Polaris", "Rigel", "Regulus", "Canopus"):  # far from all: still named
        assert shown[names.index(name)], name


def test_highlighted_pair_is_the_chosen_pair_and_lines_run_to_them(server):
    p = Params(star1=5, star2=20, exaggeration=1.0)
    scene, _ = sky(server, p)
    names, v = catalogue()
    for i, k in enumerate((5, 20)):
        np.testing.assert_allclose(scene.entered[i].position, SKY_RADIUS * v[k], atol=1e-9)
        assert names[k] in scene.entered_labels[i].text
        np.testing.assert_allclose(x_axis(scene.catalog_lines[i]), v[k], atol=1e-9)
    assert not scene.really.visible


def test_sightings_are_the_stars_turned_by_the_platform_error(server):
    """Noise-free, at true size: each sighting is the star turned by the present platform's
    error (a rotation vector smis, scipy), and the caption says the drawing is at true size."""
    p = Params(star1=3, star2=17, smis_x=0.4, smis_y=-0.3, smis_z=0.2, ssigma=0.0)
    p = p.with_(exaggeration=1.0)
    scene, _ = sky(server, p)
    _, v = catalogue()
    turn = Rotation.from_rotvec(np.array([0.4, -0.3, 0.2]) * DEG)
    for i, k in enumerate((3, 17)):
        np.testing.assert_allclose(x_axis(scene.sighted[i]), turn.apply(v[k]), atol=1e-9)
    assert "true size" in scene.caption.text
    np.testing.assert_allclose(
        quat_matrix(np.asarray(scene.present.wxyz)), turn.as_matrix().T, atol=1e-9
    )


def test_exaggeration_caption_and_the_torqued_platform_carries_the_sightings(server):
    p = Params(ssigma=0.0, exaggeration=40.0)
    scene, view = sky(server, p)
    assert scene.caption.text.startswith("errors drawn x40")
    _, v = catalogue()
    before = [angle(x_axis(scene.sighted[i]), v[k]) for i, k in enumerate((p.star1, p.star2))]
    error = [
        angle(Rotation.from_rotvec(np.array([0.15, -0.25, 0.1]) * DEG).apply(v[k]), v[k])
        for k in (p.star1, p.star2)
    ]
    np.testing.assert_allclose(before, np.array(error) * 40, rtol=1e-6)
    assert view.solution is not None
    torqued = solver.torque_platform(view.refsmmat_present, view.solution.torquing)
    scene.pose_present(torqued)
    after = [angle(x_axis(scene.sighted[i]), v[k]) for i, k in enumerate((p.star1, p.star2))]
    assert max(after) < 40 * 1e-3 * ARCSEC  # noise-free: on the catalogue line


def test_misidentified_star_fails_the_check_and_shows_the_unchecked_torquing(server):
    p = Params(misidentified=Misidentified.STAR2, actual_star=30, ssigma=0.0)
    scene, view = sky(server, p)
    names, v = catalogue()
    # What the solver makes of the sighting of star 30 paired with the entered star 32.
    present = Rotation.from_rotvec(np.array([0.15, -0.25, 0.1]) * DEG).as_matrix()  # REFSMMAT
    sighted = np.stack([present @ v[p.star1], present @ v[30]])
    sol = solver.star_torquing_angles(sighted, np.stack([v[p.star1], v[p.star2]]), np.eye(3))
    new = solver.torque_platform(present, sol.torquing)
    error = float(solver.platform_error(new, np.eye(3))) / ARCSEC
    assert view.check is not None and not view.check.passed
    diff = angle(v[p.star1], v[30]) - angle(v[p.star1], v[p.star2])
    assert abs(diff) > STAR_ANGLE_TOL
    np.testing.assert_allclose(view.check.difference, diff, atol=1e-9)
    text = readout.star_markdown(view)
    assert f"difference {diff / DEG:+.4f} deg, tolerance {STAR_ANGLE_TOL / DEG:.4f} deg" in text
    assert "**FAIL**" in text
    assert f"{error:.0f} arcsec" in text
    assert "1972 method, unchecked | " + f"{round(sol.torquing[0] / DEG, 4) + 0:+.4f}" in text
    # The sky: the really sighted star in red, the sighting running to it.
    assert scene.really.visible and names[30] in scene.really_label.text
    np.testing.assert_allclose(scene.really.position, SKY_RADIUS * v[30], atol=1e-9)
    assert angle(x_axis(scene.sighted[1]), v[30]) < 60 * DEG
    assert angle(x_axis(scene.sighted[1]), v[30]) < angle(x_axis(scene.sighted[1]), v[p.star2])


def test_correct_stars_pass_the_check_with_the_tolerance_shown(server):
    _, view = sky(server, Params())
    text = readout.star_markdown(view)
    assert view.check is not None and view.check.passed
    assert f"tolerance {STAR_ANGLE_TOL / DEG:.4f} deg: **pass**" in text
    # Entering the same star as the "other" one is no misidentification.
    same = model.star_view(
        Params(misidentified=Misidentified.STAR1, actual_star=0, star1=0), model.load_catalog()
    )
    assert same.misidentified is None and same.check is not None and same.check.passed


# The tab, in-process: the panel's controls and buttons -------------------------------------


def sightings_of(s) -> np.ndarray:
    return np.stack([x_axis(n) for n in s.sky.sighted])


def test_new_sighting_sample_works_whatever_the_docked_noise(session):
    """Enabled under every docked noise setting (disabled only with no sighting noise); it
    redraws the sightings and leaves the docked readings; "New noise sample" is enabled only
    with Gaussian reading noise, and leaves the sightings."""
    from helpers.explorer_controls import set_values

    from explorer.scenario.params import Noise
    from explorer.tab.worker import Action, Request

    sighting = session.panel.buttons.reseed_stars
    noise = session.panel.buttons.reseed
    for setting in Noise:
        set_values(session, noise=setting)
        assert not sighting.disabled, setting
        assert noise.disabled is (setting is not Noise.GAUSSIAN), setting
        before, docked = sightings_of(session), session.state.view.readings.csm_gimbals.copy()
        session.request(Request(Action.RESEED, stars=True))
        assert session.wait_idle()
        assert angle(sightings_of(session)[0], before[0]) > 0.01 * ARCSEC
        np.testing.assert_array_equal(session.state.view.readings.csm_gimbals, docked)
    set_values(session, noise=Noise.GAUSSIAN)
    before = sightings_of(session)
    docked = session.state.view.readings.lm_gimbals.copy()
    session.request(Request(Action.RESEED))
    assert session.wait_idle()
    assert np.abs(session.state.view.readings.lm_gimbals - docked).max() > 0
    np.testing.assert_array_equal(sightings_of(session), before)
    set_values(session, ssigma=0.0)
    assert sighting.disabled  # nothing to redraw


@pytest.mark.slow  # about 11 s
def test_misidentified_star_fails_the_check_in_the_panel(session):
    from helpers.explorer_controls import set_values

    names, v = catalogue()
    assert session.controls.handles["actual_star"].disabled
    set_values(session, misidentified=Misidentified.STAR1)
    assert not session.controls.handles["actual_star"].disabled
    session.controls.handles["actual_star"].value = session.controls.handles["actual_star"].options[
        12
    ]
    assert session.wait_idle()
    text = session.panel.stars.readout.content
    p = session.params()
    diff = angle(v[12], v[p.star2]) - angle(v[p.star1], v[p.star2])
    # The sighting noise moves the sighted separation by arcseconds, the tolerance is 180.
    assert f"tolerance {STAR_ANGLE_TOL / DEG:.4f} deg: **FAIL**" in text
    assert abs(session.state.star.check.difference - diff) < 60 * ARCSEC
    assert f"crew entered {session.catalog[p.star1].code} {names[p.star1]}" in text
    assert "If nobody checked" in text
    assert session.sky.really.visible and names[12] in session.sky.really_label.text
    # Torqued anyway: the platform ends tens of degrees off, and the caption says the drawing
    # is capped there (60 deg drawn), not x40.
    from explorer.tab.worker import Action, Request

    session.request(Request(Action.TORQUE, stars=True))
    assert session.wait_idle(30)
    assert "torqued by the unchecked solution" in session.panel.stars.readout.content
    residual = session.state.star.residual
    assert residual > 3600  # degrees off
    used = 60 * 3600 / residual
    assert session.sky.caption.text.endswith(
        f"capped at 60 deg: x{used:.1f}" if used > 1 else "at true size (60 deg or more off)"
    )
    # Back to none: the check passes again, the red star goes.
    set_values(session, misidentified=Misidentified.NONE)
    assert "**pass**" in session.panel.stars.readout.content and not session.sky.really.visible


@pytest.mark.slow
def test_torque_moves_the_sightings_onto_the_catalogue_lines(session):
    from helpers.explorer_controls import set_values

    from explorer.tab.worker import Action, Request

    set_values(session, ssigma=0.0, exaggeration=10.0)
    _, v = catalogue()
    p = session.params()
    stars = (v[p.star1], v[p.star2])
    before = [angle(s, c) for s, c in zip(sightings_of(session), stars, strict=True)]
    assert min(before) > 10 * 100 * ARCSEC  # the 0.3 deg platform error, x10
    session.request(Request(Action.TORQUE, stars=True))
    assert session.wait_idle(30)
    assert "torqued by the 1972 solution" in session.panel.stars.readout.content
    after = [angle(s, c) for s, c in zip(sightings_of(session), stars, strict=True)]
    assert max(after) < 10 * 0.01 * ARCSEC
    # The drawn platform is the torqued one: within the (exaggerated) residual of desired.
    drawn = quat_matrix(np.asarray(session.sky.present.wxyz)).T
    assert float(solver.platform_error(drawn, np.eye(3))) < 10 * 0.01 * ARCSEC
