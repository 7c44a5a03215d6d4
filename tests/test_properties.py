"""Properties over generated cases (hypothesis): a batch is a loop over singles, and the
torquing angles always bring the LM platform onto the desired one."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import solver
from solver import ARCSEC, DEG
from solver import simulate as sim

angles = st.floats(5.0, 175.0)


@st.composite
def rotations(draw: st.DrawFn) -> np.ndarray:
    q = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)))
    assume(np.linalg.norm(q) > 0.1)
    return Rotation.from_quat(q).as_matrix()  # scipy: independent of the solver


@st.composite
def unit_vectors(draw: st.DrawFn) -> np.ndarray:
    v = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)))
    assume(np.linalg.norm(v) > 0.1)
    return v / np.linalg.norm(v)


@st.composite
def docked_cases(draw: st.DrawFn, mode: int | None = None) -> dict:
    """One docked case: platforms anywhere, misalignment up to 180 deg, any docking index."""
    mode = draw(st.sampled_from([1, 2])) if mode is None else mode
    a = draw(unit_vectors())
    theta = draw(angles) * DEG
    p = np.cross(a, draw(unit_vectors()))
    assume(np.linalg.norm(p) > 0.1)
    p /= np.linalg.norm(p)
    axes = np.array([a, np.cos(theta) * a + np.sin(theta) * p])
    phi = np.array([draw(angles), draw(angles)]) * DEG
    r_csm, r_lm, start = draw(rotations()), draw(rotations()), draw(rotations())
    desired = draw(st.one_of(st.none(), rotations()))
    mis = (
        np.zeros(3)
        if mode == 2
        else np.array(draw(st.lists(st.floats(-1.8, 1.8), min_size=3, max_size=3)))
    )
    index = draw(st.floats(-np.pi, np.pi))
    k = 3 if mode == 1 else 2
    if mode == 2:  # the rotation axis must stand off the docked X axis (row 1 of the start)
        assume(np.linalg.norm(np.cross(axes[0], start[0])) > 0.1)
    att = sim.maneuver(start, axes[: k - 1], phi[: k - 1])
    r = sim.simulate_docked(
        att,
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=desired,
        misalignment=mis,
        docking_index=index,
    )
    # theta_Z within 1 deg of 90 is near the refusal threshold; the residual test wants margin.
    assume(abs(r.true_torquing[2]) < 89 * DEG)
    kwargs: dict = {"mode": mode}
    if mode == 2:
        kwargs["x_axis_attitude"] = draw(st.sampled_from([1, 2]))
    if desired is not None:
        kwargs |= {"refsmmat_csm": r_csm, "refsmmat_lm_desired": desired}
    return {"readings": r, "kwargs": kwargs}


@given(docked_cases())
def test_torquing_brings_the_lm_platform_onto_the_desired_one(case):
    r, kw = case["readings"], case["kwargs"]
    sol = solver.docked_torquing_angles(r.csm_gimbals, r.lm_gimbals, **kw)
    new = solver.torque_platform(r.refsmmat_lm, sol.torquing)
    assert float(solver.platform_error(new, r.refsmmat_lm_desired)) < 1e-6 * ARCSEC


@given(st.lists(docked_cases(mode=1), min_size=1, max_size=6), st.booleans())
def test_docked_batch_equals_a_loop_over_singles(cases, use_option):
    rs = [c["readings"] for c in cases]
    csm = np.stack([r.csm_gimbals for r in rs])
    lm = np.stack([r.lm_gimbals for r in rs])
    opt = {}
    if use_option:
        opt = {
            "refsmmat_csm": np.stack([r.refsmmat_csm for r in rs]),
            "refsmmat_lm_desired": np.stack([r.refsmmat_lm_desired for r in rs]),
        }
    batch = solver.docked_torquing_angles(csm, lm, on_invalid="nan", **opt)
    for i, r in enumerate(rs):
        one_opt = {k: v[i] for k, v in opt.items()}
        single = solver.docked_torquing_angles(
            r.csm_gimbals, r.lm_gimbals, on_invalid="nan", **one_opt
        )
        for field in dataclasses.fields(single):
            a, b = getattr(single, field.name), getattr(batch, field.name)
            if field.name == "warnings" or field.name == "mode":
                continue
            if a is None:
                assert b is None
                continue
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b)[i], err_msg=field.name)
    # Each batch warning quotes the single-case message of the first case it counts.
    for text in batch.warnings:
        i = int(text.split("first at index (")[1].split(",")[0])
        single = solver.docked_torquing_angles(
            rs[i].csm_gimbals, rs[i].lm_gimbals, **{k: v[i] for k, v in opt.items()}
        )
        assert any(text.endswith(w) for w in single.warnings)


@given(
    st.lists(
        st.tuples(rotations(), rotations(), unit_vectors(), unit_vectors()), min_size=1, max_size=6
    )
)
def test_star_batch_equals_a_loop_and_recovers_the_platform(items):
    present = np.stack([p for p, *_ in items])
    desired = np.stack([d for _, d, *_ in items])
    ref = np.stack([np.stack([a, b]) for *_, a, b in items])
    sin_sep = np.linalg.norm(np.cross(ref[:, 0], ref[:, 1]), axis=-1)
    assume((sin_sep > 0.05).all())
    t = sim.true_torquing_angles(present, desired)
    assume((np.abs(t[:, 2]) < 89 * DEG).all())
    sp = sim.simulate_stars(ref, present)
    batch = solver.star_torquing_angles(sp, ref, desired)
    for i in range(len(items)):
        single = solver.star_torquing_angles(sp[i], ref[i], desired[i])
        np.testing.assert_array_equal(single.torquing, batch.torquing[i])
        np.testing.assert_array_equal(single.desired_in_present, batch.desired_in_present[i])
    new = solver.torque_platform(present, batch.torquing)
    assert solver.platform_error(new, desired).max() < 1e-6 * ARCSEC


@given(
    st.lists(
        st.tuples(st.floats(0, 6.28), st.floats(-1.5, 1.5), st.floats(0, 6.28)),
        min_size=1,
        max_size=8,
    )
)
def test_smnb_and_inverse_batch_equal_singles(triples):
    g = np.array(triples)
    m = solver.smnb(g)
    back = solver.gimbals_from_smnb(m)
    for i in range(len(g)):
        np.testing.assert_array_equal(solver.smnb(g[i]), m[i])
        np.testing.assert_array_equal(solver.gimbals_from_smnb(m[i]), back[i])
    np.testing.assert_allclose(
        m, Rotation.from_euler("YZX", g).as_matrix().transpose(0, 2, 1), atol=1e-15
    )
