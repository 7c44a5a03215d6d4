"""Hostile input to every public function: only ValueError (DegenerateGeometryError is one)
may come out, in the documented form, and never a numpy warning (pytest turns warnings into
errors, so one would fail the test as an exception of the wrong type).

A call that succeeds must not hide a NaN: every case it calls valid has finite outputs.
"""

from __future__ import annotations

import os

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.spatial.transform import Rotation

import solver
from solver import DegenerateGeometryError, accuracy
from solver import simulate as sim

# 80 examples a test keeps the module to a few seconds; FUZZ_EXAMPLES=1500 (about two
# minutes) is how it was run while the library was hardened.
FUZZ = settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "80")), deadline=None)

EDGE = [0.0, -0.0, 1.0, -1.0, 0.5, 5e-324, 1e-308, 1e-200, 1e-9, 1e200, 1e308, -1e308]
EDGE += [1.7976931348623157e308, np.pi, 1e10, np.nan, np.inf, -np.inf]
elements = st.one_of(st.sampled_from(EDGE), st.floats(-10.0, 10.0), st.floats())

NOT_ARRAYS = st.sampled_from(
    [None, "x", "1.0", b"\x00", 10**400, True, 1j, [1, [2, 3]], [[1, 2, 3], [4, 5]], {}, object()]
)


@st.composite
def batches(draw: st.DrawFn) -> tuple[int, ...]:
    return tuple(draw(st.lists(st.integers(0, 3), max_size=2)))


@st.composite
def arrays(draw: st.DrawFn, tail: tuple[int, ...]) -> object:
    """Mostly the right trailing shape with any float in it; sometimes the wrong shape, a
    non-real dtype, or no array at all."""
    kind = draw(st.sampled_from(["floats"] * 6 + ["shape", "dtype", "not"]))
    if kind == "not":
        return draw(NOT_ARRAYS)
    if kind == "shape":
        tail = tuple(draw(st.lists(st.integers(0, 4), max_size=3)))
    shape = (*draw(batches()), *tail)
    if kind == "dtype":
        dtype = draw(st.sampled_from([bool, complex, object, "U3", np.int64, np.float32]))
        return np.zeros(shape, dtype=dtype)
    return draw(hnp.arrays(np.float64, shape, elements=elements))


@st.composite
def gimbals(draw: st.DrawFn, tail: tuple[int, ...]) -> object:
    """Readings: mostly ordinary angles (so that the kernels run), else anything."""
    if draw(st.booleans()):
        shape = (*draw(batches()), *tail)
        return draw(hnp.arrays(np.float64, shape, elements=st.floats(-7.0, 7.0)))
    return draw(arrays(tail))


@st.composite
def rotations(draw: st.DrawFn, optional: bool = True) -> object:
    """Rotation matrices (scipy), a batch of them, sometimes with one entry spoiled."""
    kind = draw(st.sampled_from(["rot"] * 4 + ["spoiled", "any"] + (["none"] if optional else [])))
    if kind == "none":
        return None
    if kind == "any":
        return draw(arrays((3, 3)))
    shape = draw(batches())
    seed = draw(st.integers(0, 2**32 - 1))
    m = Rotation.random(int(np.prod(shape)), random_state=seed).as_matrix().reshape(*shape, 3, 3)
    if kind == "spoiled" and m.size:
        m = m.copy()
        m.reshape(-1)[draw(st.integers(0, m.size - 1))] = draw(st.sampled_from(EDGE))
    return m


def refsmmat_pair(data: st.DataObject, lm: str = "refsmmat_lm_desired") -> dict[str, object]:
    """Half the time, the REFSMMAT pair (each a rotation, a batch, spoiled, or missing)."""
    if not data.draw(st.booleans()):
        return {}
    return {"refsmmat_csm": data.draw(rotations()), lm: data.draw(rotations())}


def scalars(*good: object) -> st.SearchStrategy[object]:
    bad = [-1.0, np.nan, np.inf, 1e308, 10**400, True, "x", None, np.array([1.0, 2.0]), 1j]
    return st.sampled_from([*good, *bad, np.float64(1e-4), np.array(1e-5), 3])


choices = st.sampled_from([1, 2, 1, 2, 0, 3, 7, True, 1.0, "1", None, np.int64(2), 10**400])
on_invalid = st.sampled_from(["raise", "nan", "nan", "skip", None, 1])


NUMPY_WORDS = (
    "setting an array element",
    "inhomogeneous",
    "could not be broadcast",
    "could not convert",
    "operands",
    "gufunc",
)
"""Phrases of numpy's own errors, which must never be the project's message."""


def call(fn, *args, **kwargs):
    """``fn(*args, **kwargs)``, or None if it refused in the documented way."""
    try:
        return fn(*args, **kwargs)
    except DegenerateGeometryError as e:
        assert e.quantity and isinstance(e.index, tuple), e
        return None
    except ValueError as e:
        assert str(e).startswith("Expected "), str(e)
        assert len(str(e)) < 2000, "the message must not echo a whole input"
        for numpy_words in NUMPY_WORDS:
            assert numpy_words not in str(e), str(e)
        return None


def finite_where_valid(sol, *fields: str) -> None:
    valid = np.asarray(sol.valid)
    for name in fields:
        value = np.asarray(getattr(sol, name))
        assert value.shape[: valid.ndim] == valid.shape
        assert np.isfinite(value[valid]).all(), name
        assert np.isnan(value[~valid]).all(), name


@FUZZ
@given(
    st.sampled_from([(3, 3), (2, 3)]),
    st.data(),
    choices,
    choices,
    scalars(1e-4, 0.0),
    on_invalid,
    st.booleans(),
)
def test_docked_torquing_angles(tail, data, mode, xatt, err, oi, details):
    kw = {"mode": mode, "x_axis_attitude": xatt, "reading_error": err, "on_invalid": oi}
    kw |= refsmmat_pair(data)
    csm, lm = data.draw(gimbals(tail)), data.draw(gimbals(tail))
    sol = call(solver.docked_torquing_angles, csm, lm, details=details, **kw)
    if sol is not None:
        finite_where_valid(sol, "torquing", "phi1", "theta")


@FUZZ
@given(st.data(), choices, choices, scalars("cdu", 1e-5))
def test_predicted_docked_error_and_jacobian(data, mode, xatt, noise):
    tail = data.draw(st.sampled_from([(3, 3), (2, 3)]))
    kw = {"mode": mode, "x_axis_attitude": xatt}
    kw |= refsmmat_pair(data)
    csm, lm = data.draw(gimbals(tail)), data.draw(gimbals(tail))
    pred = call(solver.predicted_docked_error, csm, lm, noise=noise, **kw)
    if pred is not None:
        assert np.isfinite(pred.total).all() and np.isfinite(pred.covariance).all()
    jac = call(accuracy.docked_jacobian, csm, lm, **kw)
    if jac is not None:
        assert np.isfinite(jac).all()


@st.composite
def star_pairs(draw: st.DrawFn) -> object:
    if draw(st.booleans()):
        shape = (*draw(batches()), 2, 3)
        return draw(hnp.arrays(np.float64, shape, elements=st.floats(-2.0, 2.0)))
    return draw(arrays((2, 3)))


@FUZZ
@given(star_pairs(), star_pairs(), rotations(optional=False), scalars(0.05, 0.0), on_invalid)
def test_star_torquing_angles(present, reference, m, tol, oi):
    sol = call(
        solver.star_torquing_angles, present, reference, m, star_angle_tol=tol, on_invalid=oi
    )
    if sol is not None:
        finite_where_valid(sol, "torquing", "star_angle_present", "desired_in_present")


@FUZZ
@given(star_pairs(), star_pairs(), rotations(optional=False), scalars(1e-5, 0.0))
def test_predicted_star_error(present, reference, m, sigma):
    pred = call(solver.predicted_star_error, present, reference, m, sigma=sigma)
    if pred is not None:
        assert np.isfinite(pred.total).all() and np.isfinite(pred.jacobian).all()


@FUZZ
@given(st.data(), on_invalid)
def test_transfer(data, oi):
    csm, lm = data.draw(gimbals((3,))), data.draw(gimbals((3,)))
    index = data.draw(st.one_of(gimbals(()), st.sampled_from([0.0, np.nan, "x", None])))
    rc, rl = data.draw(rotations()), data.draw(rotations())
    out = call(
        solver.transfer_lm_gimbals, csm, docking_index=index, refsmmat_csm=rc, refsmmat_lm=rl
    )
    if out is not None:
        assert np.isfinite(out).all()
    sol = call(
        solver.transfer_torquing_angles,
        csm,
        lm,
        docking_index=index,
        refsmmat_csm=rc,
        refsmmat_lm_desired=rl,
        on_invalid=oi,
    )
    if sol is not None:
        finite_where_valid(sol, "torquing", "a1")


@FUZZ
@given(st.data())
def test_building_blocks(data):
    g = data.draw(gimbals((3,)))
    m = data.draw(rotations(optional=False))
    m2 = data.draw(rotations(optional=False))
    out = call(solver.smnb, g)
    if out is not None and np.isfinite(np.asarray(g, dtype=float)).all():
        assert np.isfinite(out).all()
    back = call(solver.gimbals_from_smnb, m)
    if back is not None and np.isfinite(np.asarray(m, dtype=float)).all():
        assert np.isfinite(back).all()
    call(solver.torquing_matrix, g)
    call(solver.torque_platform, m, g)
    call(solver.platform_error, m, m2)
    s, c = data.draw(arrays(())), data.draw(arrays(()))
    call(solver.arctrig, s, c)
    for q in (solver.q1, solver.q2, solver.q3):
        call(q, s)
    call(solver.nominal_docking_matrix, s)


@FUZZ
@given(
    st.data(),
    st.sampled_from([(), (1,), (2,), (1, 3), (0,), (1, 1), "1", (True,)]),
    scalars("cdu", 1e-5),
    on_invalid,
)
def test_docked_least_squares(data, x_axes, noise, oi):
    k = data.draw(st.sampled_from([2, 3, 4, 5]))
    kw = {"x_axis_attitudes": x_axes, "noise": noise, "on_invalid": oi}
    kw |= refsmmat_pair(data)
    csm, lm = data.draw(gimbals((k, 3))), data.draw(gimbals((k, 3)))
    sol = call(solver.docked_least_squares, csm, lm, **kw)
    if sol is not None:
        finite_where_valid(sol, "torquing", "predicted_error")


@settings(
    max_examples=int(os.environ.get("FUZZ_PLANS", "12")), deadline=None
)  # a plan is a search: a few cases suffice here
@given(
    st.data(),
    st.sampled_from([None, 2, 3, 4, 7, 0, True, 3.0]),
    st.sampled_from([1, 2, "lsq", 3, "mode1", None]),
    scalars(1.2, 0.5),
    scalars(0.0, 0.03),
)
def test_plan_docked_maneuvers(data, attitudes, mode, max_mga, index):
    start = data.draw(gimbals((3,)))
    kw = {"attitudes": attitudes, "mode": mode, "max_mga": max_mga, "docking_index": index}
    kw |= refsmmat_pair(data, "refsmmat_lm")
    plan = call(solver.plan_docked_maneuvers, start, **kw)
    if plan is not None:
        assert np.isfinite(plan.predicted_error) and plan.max_mga <= plan.max_mga_limit + 1e-9


# -- the simulator -------------------------------------------------------------------------

SIM_NOT = st.sampled_from([None, "x", object(), 10**400, True, [[1, 2], [3]], {}, 1j])
angle_values = st.one_of(st.sampled_from(EDGE), st.floats(-7.0, 7.0))


@st.composite
def sim_angles(draw: st.DrawFn, tail: tuple[int, ...]) -> object:
    """Angles of trailing shape ``tail``: ordinary, hostile floats, or no array at all."""
    kind = draw(st.sampled_from(["ok", "ok", "any", "shape", "not"]))
    if kind == "not":
        return draw(SIM_NOT)
    if kind == "shape":
        tail = tuple(draw(st.lists(st.integers(0, 4), max_size=3)))
    shape = (*draw(batches()), *tail)
    elements = st.floats(-7.0, 7.0) if kind == "ok" else angle_values
    return draw(hnp.arrays(np.float64, shape, elements=elements))


def finite_out(out: object) -> None:
    """A simulator result that was not refused is finite, every array of it."""
    if out is None:
        return
    fields = out.__dict__.values() if hasattr(out, "__dict__") else [out]
    for value in fields:
        assert np.isfinite(np.asarray(value, dtype=float)).all()


@FUZZ
@given(st.data())
def test_simulate_functions(data):
    m, m2 = data.draw(rotations(optional=False)), data.draw(rotations(optional=False))
    k = data.draw(st.integers(0, 3))
    finite_out(call(sim.nominal_docking, data.draw(sim_angles(()))))
    finite_out(call(sim.quantize, data.draw(sim_angles(()))))
    finite_out(call(sim.gimbal_angles, m))
    finite_out(call(sim.true_torquing_angles, m, m2))
    finite_out(call(sim.nav_base_attitudes, data.draw(sim_angles((3,))), m))
    axes = data.draw(st.one_of(arrays((k, 3)), SIM_NOT))
    finite_out(call(sim.maneuver, m, axes, data.draw(sim_angles((k,)))))
    rng = data.draw(st.sampled_from([np.random.default_rng(1), None, 3, "rng"]))
    shape = data.draw(st.sampled_from([(), (2,), (0, 3), (-1,), (True,), "2", None, (2.0,)]))
    finite_out(call(sim.axes_at_angle, rng, data.draw(sim_angles(())), shape))
    stars = data.draw(st.one_of(star_pairs(), SIM_NOT))
    sigma = data.draw(scalars(0.0, 1e-4))
    finite_out(call(sim.simulate_stars, stars, m, sigma=sigma, rng=rng))


@FUZZ
@given(st.data(), scalars(0.0, 1e-4), st.sampled_from([False, True, 1, "yes", None]))
def test_simulate_docked(data, sigma, quantized):
    k = data.draw(st.integers(1, 3))
    start = data.draw(rotations(optional=False))
    attitudes = data.draw(
        st.one_of(
            st.just(call(sim.maneuver, np.eye(3), np.eye(3)[: k - 1], [0.5] * (k - 1))),
            st.just(start),
            arrays((k, 3, 3)),
            SIM_NOT,
        )
    )
    kw = {
        "refsmmat_csm": data.draw(rotations(optional=False)),
        "refsmmat_lm": data.draw(rotations(optional=False)),
        "refsmmat_lm_desired": data.draw(rotations()),
        "misalignment": data.draw(sim_angles((3,))),
        "docking_index": data.draw(sim_angles(())),
        "flex": data.draw(st.one_of(st.none(), sim_angles((k, 3)))),
        "noise_sigma": sigma,
        "quantize_readings": quantized,
        "rng": data.draw(st.sampled_from([np.random.default_rng(2), None, 7])),
    }
    finite_out(call(sim.simulate_docked, attitudes, **kw))


def test_the_simulator_refuses_what_broke_its_contract():
    for fn, args in [
        (sim.maneuver, (np.eye(3), [], [])),  # IndexError
        (sim.quantize, (object(),)),  # TypeError
        (sim.nominal_docking, (1e308,)),  # a RuntimeWarning
        (sim.quantize, (1e308,)),
        (sim.maneuver, (np.eye(3), [[0.0, 0.0, 0.0]], [1.0])),
        (sim.maneuver, (np.eye(3), [[1.0, 0.0, 0.0]], [1.0, 2.0])),
    ]:
        assert call(fn, *args) is None, (fn, args)


def test_predicted_error_refuses_the_stars_the_solver_refuses():
    present, reference = [[0, 0, 1], [0, 1e-300, 1]], [[1, 0, 0], [0, 1, 0]]
    for fn, kw in (
        (solver.star_torquing_angles, {}),
        (solver.predicted_star_error, {"sigma": 1e-5}),
    ):
        try:
            fn(present, reference, np.eye(3), **kw)
        except DegenerateGeometryError as e:
            assert "sighted stars" in str(e)
        else:
            raise AssertionError(f"{fn.__name__} did not refuse parallel stars")


def test_ragged_input_is_refused_in_the_projects_words():
    for value in ([[1, 2, 3], [4, 5]], [[1, 2, 3], "abc"], [[1, 2, 3], [4, [5], 6]]):
        try:
            solver.smnb(value)
        except ValueError as e:
            assert "got a ragged or unreadable list" in str(e)
            assert not any(words in str(e) for words in NUMPY_WORDS), str(e)
        else:
            raise AssertionError("ragged input was accepted")
