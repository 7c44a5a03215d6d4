"""Predicted accuracy: the analytic Jacobians against finite differences through the solvers,
and the predicted errors against Monte Carlo runs of the simulator."""

from __future__ import annotations

import numpy as np
import pytest
from helpers.scenarios import random_scenario

import solver
from solver import ARCSEC, CDU_COUNT, CDU_SIGMA, DEG, accuracy, study
from solver import simulate as sim
from solver.rotations import random_rotations, random_unit_vectors

H = 1e-6  # central differences: truncation ~ H^2, rounding ~ 1e-16 / H


def error_vector(torqued: np.ndarray, desired: np.ndarray) -> np.ndarray:
    e = torqued @ np.swapaxes(desired, -1, -2)
    return np.stack([e[..., 2, 1], e[..., 0, 2], e[..., 1, 0]], -1)


def docked_fd(r: sim.DockedReadings, **kw) -> np.ndarray:
    """Finite-difference Jacobian through solver.docked_torquing_angles itself."""
    k = r.csm_gimbals.shape[-2]
    cols = []
    for vehicle in ("csm", "lm"):
        for j in range(k):
            for i in range(3):
                out = []
                for sign in (1, -1):
                    g = {"csm": r.csm_gimbals.copy(), "lm": r.lm_gimbals.copy()}
                    g[vehicle][..., j, i] += sign * H
                    sol = solver.docked_torquing_angles(g["csm"], g["lm"], **kw)
                    out.append(
                        error_vector(
                            solver.torque_platform(r.refsmmat_lm, sol.torquing),
                            r.refsmmat_lm_desired,
                        )
                    )
                cols.append((out[0] - out[1]) / (2 * H))
    return np.stack(cols, -1)


@pytest.mark.parametrize("mode", [1, 2])
@pytest.mark.parametrize("option", [False, True])
def test_docked_jacobian_equals_finite_differences(rng, mode, option):
    s = random_scenario(
        rng,
        40,
        k=3 if mode == 1 else 2,
        desired=option,
        misalignment_deg=10.0 if mode == 1 else 0.0,
    )
    r = s.readings
    kw = {"mode": mode}
    if option:
        kw |= {"refsmmat_csm": r.refsmmat_csm, "refsmmat_lm_desired": r.refsmmat_lm_desired}
    for xa in (1, 2) if mode == 2 else (1,):
        if mode == 2:
            kw["x_axis_attitude"] = xa
        jac = accuracy.docked_jacobian(r.csm_gimbals, r.lm_gimbals, **kw)
        assert jac.shape == (40, 3, 6 * (3 if mode == 1 else 2))
        np.testing.assert_allclose(jac, docked_fd(r, **kw), atol=2e-8 * max(1.0, np.abs(jac).max()))


def test_star_jacobian_equals_finite_differences(rng):
    ref = random_unit_vectors(rng, (30, 2))
    m, present = random_rotations(rng, (30,)), random_rotations(rng, (30,))
    sp = sim.simulate_stars(ref, present)
    jac = accuracy.star_jacobian(sp, ref, m)
    dirs = accuracy.across(sp)
    cols = []
    for star in range(2):
        for d in range(2):
            out = []
            for sign in (1, -1):
                x = sp.copy()
                x[:, star] += sign * H * dirs[:, star, d]
                sol = solver.star_torquing_angles(x, ref, m)
                out.append(error_vector(solver.torque_platform(present, sol.torquing), m))
            cols.append((out[0] - out[1]) / (2 * H))
    np.testing.assert_allclose(jac, np.stack(cols, -1), atol=2e-8 * np.abs(jac).max())


def test_gimbal_axes_turn_smnb_as_documented(rng):
    g = rng.uniform(-3, 3, (50, 3))
    axes = accuracy.gimbal_axes(g)
    for i in range(3):
        d = np.zeros(3)
        d[i] = H
        dsmnb = (solver.smnb(g + d) - solver.smnb(g - d)) / (2 * H)
        w = axes[:, i]
        expected = -solver.rotations.skew(w) @ solver.smnb(g)
        np.testing.assert_allclose(dsmnb, expected, atol=1e-8)
        np.testing.assert_allclose(np.linalg.norm(w, axis=-1), 1.0)


@pytest.mark.parametrize(
    ("mode", "phi", "theta"), [(1, 30, 30), (1, 90, 90), (1, 10, 60), (2, 30, 60), (2, 90, 30)]
)
def test_predicted_error_matches_monte_carlo(mode, phi, theta):
    cell = study.docked_cell(
        phi * 100 + theta + mode, 3000, phi, theta, mode, study.Noise.parse("cdu")
    )
    assert cell.cases >= 2990
    assert cell.predicted_arcsec == pytest.approx(cell.rms_arcsec, rel=0.20)
    assert cell.max_arcsec > cell.rms_arcsec


def test_predicted_error_scales_with_gaussian_sigma():
    noise = study.Noise.parse("gauss:30")
    cell = study.docked_cell(5, 3000, 60, 90, 1, noise)
    assert cell.predicted_arcsec == pytest.approx(cell.rms_arcsec, rel=0.20)
    s = random_scenario(np.random.default_rng(6), 20)
    a = accuracy.predicted_docked_error(
        s.readings.csm_gimbals, s.readings.lm_gimbals, noise=30 * ARCSEC
    )
    b = accuracy.predicted_docked_error(
        s.readings.csm_gimbals, s.readings.lm_gimbals, noise=60 * ARCSEC
    )
    np.testing.assert_allclose(b.total, 2 * a.total, rtol=1e-12)
    np.testing.assert_allclose(np.sum(a.per_axis**2, -1), a.total**2, rtol=1e-12)
    assert a.covariance.shape == (20, 3, 3)


def test_cdu_sigma_is_a_uniform_count():
    assert CDU_SIGMA == pytest.approx(CDU_COUNT / np.sqrt(12))
    assert CDU_COUNT / ARCSEC == pytest.approx(39.55, abs=0.01)


@pytest.mark.parametrize("sep_deg", [20.0, 70.0, 120.0, 160.0])
def test_star_prediction_matches_monte_carlo(sep_deg):
    rng = np.random.default_rng(int(sep_deg))
    n, sigma = 6000, 20 * ARCSEC
    a = random_unit_vectors(rng, (n,))
    p = random_unit_vectors(rng, (n,))
    p -= np.sum(p * a, -1, keepdims=True) * a
    p /= np.linalg.norm(p, axis=-1, keepdims=True)
    sep = sep_deg * DEG
    ref = np.stack([a, np.cos(sep) * a + np.sin(sep) * p], -2)
    m = random_rotations(rng, (n,))
    present = random_rotations(rng, (n,))
    sp = sim.simulate_stars(ref, present, sigma=sigma, rng=rng)
    sol = solver.star_torquing_angles(sp, ref, m)
    err = solver.platform_error(solver.torque_platform(present, sol.torquing), m)
    pred = accuracy.predicted_star_error(sim.simulate_stars(ref, present), ref, m, sigma=sigma)
    rms_pred = np.sqrt(np.mean(pred.total**2))
    assert rms_pred == pytest.approx(np.sqrt(np.mean(err**2)), rel=0.2)


def test_conventional_prediction_matches_monte_carlo():
    for seed, mis in enumerate((0.0, 0.01, 1.0)):
        row = study.conventional_row(10 + seed, 3000, mis, study.Noise.parse("cdu"))
        assert row.predicted_arcsec == pytest.approx(row.rms_arcsec, rel=0.2)


@pytest.mark.parametrize("text", ["gauss", "gauss:", "gauss:-3", "gauss:nan", "cdu2", "uniform:3"])
def test_noise_parse_refuses(text):
    with pytest.raises(ValueError, match="Expected the noise to be 'cdu' or 'gauss:SIGMA_ARCSEC'"):
        study.Noise.parse(text)


def test_predicted_error_refuses_bad_noise():
    g = np.zeros((3, 3))
    with pytest.raises(ValueError, match="Expected `noise` to be 'cdu' or a sigma"):
        accuracy.predicted_docked_error(g, g, noise="gaussian")
    with pytest.raises(ValueError, match="Expected `noise` to be 'cdu' or a sigma >= 0"):
        accuracy.predicted_docked_error(g, g, noise=-1.0)


def test_study_json_has_the_documented_keys_and_values():
    seen = []
    result = study.run(
        47 * 40, study.Noise.parse("cdu"), seed=3, progress=lambda d, t, w: seen.append((d, t))
    )
    doc = study.to_json(result)
    assert list(doc) == ["mode1", "mode2", "conventional"]
    assert [(c["phi_deg"], c["theta_deg"]) for c in doc["mode1"]] == [
        (p, t) for p in study.PHI_DEG for t in study.THETA_DEG
    ]
    for c in doc["mode1"] + doc["mode2"]:
        assert list(c) == ["phi_deg", "theta_deg", "rms_arcsec", "max_arcsec", "predicted_arcsec"]
        assert 0 < c["rms_arcsec"] <= c["max_arcsec"]
    assert [r["misalignment_deg"] for r in doc["conventional"]] == list(study.MISALIGNMENT_DEG)
    assert list(doc["conventional"][0]) == [
        "misalignment_deg",
        "rms_arcsec",
        "max_arcsec",
        "predicted_arcsec",
    ]
    assert doc["conventional"][-1]["rms_arcsec"] == pytest.approx(
        36000, rel=0.01
    )  # 10 deg misaligned
    jobs = 2 * len(study.PHI_DEG) * len(study.THETA_DEG) + len(study.MISALIGNMENT_DEG)
    assert seen == [(i, jobs) for i in range(1, jobs + 1)]
