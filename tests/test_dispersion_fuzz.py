"""Hostile values for the public dispersion API, one argument at a time: ``DispersionProblem``,
``dispersion`` and ``read_dispersion`` refuse each with a ValueError that names the argument
(or the JSON key) in the documented form, and never let out a TypeError, an
OverflowError, an IndexError, numpy's own words or a warning (pytest turns warnings into
errors).  What they take, they run: a study's every case is solved or refused by a
reason, and its statistics are finite.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_fuzz import NUMPY_WORDS

import solver
from solver import ARCSEC, DEG, DispersionProblem, Method, dispersion
from solver.jsonio import read_dispersion

FUZZ = settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "80")), deadline=None)

PLAN = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG
NAN, INF = math.nan, math.inf
HUGE_INT = 10**400
NOT_NUMBERS = [None, "x", "1.0", b"\x00", HUGE_INT, True, False, 1j, np.bool_(True), object()]
NUMBERS = [-1.0, -0.0, 0.0, 5e-324, 1e-300, 1e-9, 0.01, 1.0, 4.0, 1e300, NAN, INF, -INF]
NUMBERS += [np.float64(1e-4), np.array(1e-5), np.float32(0.5), 3, np.int64(2), np.array([1.0, 2.0])]

HOSTILE: dict[str, list[object]] = {
    "csm_gimbals": [
        PLAN.tolist(),  # the form the docs show: taken
        PLAN[:1],
        PLAN[:2].tolist(),
        PLAN[:, :2],
        PLAN[None],
        PLAN[0],
        np.zeros((7, 3)),
        np.zeros((0, 3)),
        PLAN * 1e6,
        PLAN + 0j,
        PLAN.astype(bool),
        PLAN.astype(np.float32),
        PLAN.astype(np.int64),
        np.where(np.eye(3, dtype=bool), NAN, PLAN),
        [[1, 2, 3], [4, 5]],
        [[1, 2, "x"]] * 3,
        [[1, 2, HUGE_INT]] * 3,
        [],
        *NOT_NUMBERS,
    ],
    "methods": [
        (Method.MODE1,),
        [Method.LSQ, Method.CONVENTIONAL],
        (),
        "mode1",
        Method.MODE1,
        [Method.MODE2],
        [Method.MODE1, Method.MODE1],
        list(Method) * 2,
        ["mode1"],
        [1],
        5,
        None,
        {Method.MODE1},
        np.array([Method.MODE1]),
    ],
    "x_axis_attitude": [1, 2, 1.0, True, 0, 3, "1", None, np.int64(2), HUGE_INT, 1j],
    "misalignment_sigma": [
        [0.0, 0.0, 0.0],
        [-0.0, 0.0, 0.0],
        np.full(3, 0.1 * DEG),
        [1j, 0, 0],
        [-1e-9, 0, 0],
        [NAN, 0, 0],
        [INF, 0, 0],
        [1.0, 1.0, 1.0],
        [HUGE_INT, 0, 0],
        [True, False, True],
        np.zeros(3, bool),
        np.zeros((1, 3)),
        [0.1] * 4,
        [[1, 2], [3]],
        *NOT_NUMBERS,
        *NUMBERS,
    ],
    "lm_platform_offset": [*NUMBERS, *NOT_NUMBERS],
    "noise": ["cdu", "CDU", "gauss", "", *NUMBERS, *NOT_NUMBERS],
    "flex_sigma": [*NUMBERS, *NOT_NUMBERS],
    "docking_index": [7.0, -7.0, 2 * math.pi, *NUMBERS, *NOT_NUMBERS],
    "docking_index_sigma": [*NUMBERS, *NOT_NUMBERS],
    "thresholds": [
        (),
        (60 * ARCSEC,),
        [60 * ARCSEC, 120 * ARCSEC],
        np.array([30 * ARCSEC]),
        5,
        (5e-324,),
        (0.0,),
        (-1.0,),
        (math.pi,),
        (NAN,),
        ("x",),
        (True,),
        (1j,),
        (HUGE_INT,),
        [[1e-4]],
        (1e-4,) * 21,
        np.zeros((2, 2)) + 1e-4,
        {1e-4},
        None,
        "abc",
    ],
}
STUDY_HOSTILE: dict[str, list[object]] = {
    "cases": [64, 1, 0, -1, True, 1.0, HUGE_INT, 10**13, "64", None, np.int64(64)],
    "seed": [7, 0, 2**64 - 1, -1, 2**64, True, 1.5, "1", None, np.uint64(3)],
    "in_flight": [None, 1, 2, -1, 0, True, 1.5, 10**9, "2", np.int64(2)],
    "executor": [None, 5, "x", object()],
    "progress": [None, 5, "x", print],
}


def refused(exc: ValueError, name: str) -> None:
    """The documented form of a refusal of ``name``."""
    text = str(exc)
    assert text.startswith("Expected "), text
    assert f"`{name}`" in text, (name, text)
    assert len(text) < 2000, "the message must not echo a whole input"
    for words in NUMPY_WORDS:
        assert words not in text, text


def ran_well(study: solver.Dispersion, cases: int) -> None:
    for m in study.methods:
        assert m.solved + sum(n for _, n in m.refused) == cases
        if m.solved:
            assert math.isfinite(m.rms) and math.isfinite(m.max)
            assert all(p <= m.max for _, p in m.percentiles)


@FUZZ
@given(st.sampled_from(sorted(HOSTILE)), st.data())
def test_a_problem_refuses_each_hostile_field_by_name(field, data):
    value = data.draw(st.sampled_from(HOSTILE[field]), label=field)
    kwargs = {"csm_gimbals": PLAN, field: value}
    try:
        problem = DispersionProblem(**kwargs)
    except ValueError as e:
        refused(e, field)
        return
    # Taken: every field normalized to what the study reads.
    assert problem.csm_gimbals.dtype == np.float64 and problem.csm_gimbals.ndim == 2
    assert isinstance(problem.methods, tuple) and isinstance(problem.thresholds, tuple)
    assert all(type(t) is float for t in problem.thresholds)
    for name in ("lm_platform_offset", "flex_sigma", "docking_index", "docking_index_sigma"):
        v = getattr(problem, name)
        assert (type(v) is float and math.isfinite(v) and math.copysign(1.0, v) == 1) or v < 0
    assert not isinstance(problem.x_axis_attitude, bool)
    ran_well(dispersion(problem, cases=64, seed=1), 64)


@FUZZ
@given(st.sampled_from(sorted(STUDY_HOSTILE)), st.data())
def test_a_study_refuses_each_hostile_argument_by_name(arg, data):
    value = data.draw(st.sampled_from(STUDY_HOSTILE[arg]), label=arg)
    kwargs: dict[str, object] = {"cases": 64, arg: value}
    problem = DispersionProblem(PLAN, methods=(Method.MODE1,))
    try:
        study = dispersion(problem, **kwargs)  # type: ignore[arg-type]
    except ValueError as e:
        refused(e, arg)
        return
    ran_well(study, int(kwargs["cases"]))  # type: ignore[call-overload]


def test_the_problem_argument_itself():
    for value in (PLAN, PLAN.tolist(), None, "x", {"csm_gimbals": PLAN}):
        with pytest.raises(ValueError) as info:
            dispersion(value, cases=10)  # type: ignore[arg-type]
        refused(info.value, "problem")


def test_the_documented_list_form_gives_the_arrays_answer():
    a = dispersion(DispersionProblem(PLAN), cases=2_000, seed=5)
    b = dispersion(DispersionProblem(PLAN.tolist()), cases=2_000, seed=5)  # type: ignore[arg-type]
    assert [m.rms for m in a.methods] == [m.rms for m in b.methods]


def test_the_reported_values():
    """The values of the report, each refused by name, and -0.0 taken as 0."""
    for kwargs, name in [
        ({"docking_index": "x"}, "docking_index"),
        ({"thresholds": 5}, "thresholds"),
        ({"x_axis_attitude": 1.0}, "x_axis_attitude"),
        ({"docking_index": HUGE_INT}, "docking_index"),
        ({"misalignment_sigma": [1j, 0, 0]}, "misalignment_sigma"),
        ({"lm_platform_offset": True}, "lm_platform_offset"),
    ]:
        with pytest.raises(ValueError) as info:
            DispersionProblem(PLAN, **kwargs)  # type: ignore[arg-type]
        refused(info.value, name)
    with pytest.raises(ValueError) as info:
        dispersion(DispersionProblem(PLAN), cases=10, in_flight=-1)
    refused(info.value, "in_flight")
    with pytest.raises(ValueError) as info:
        read_dispersion({"csm_gimbals_deg": [[HUGE_INT, 8, 35]]})
    refused(info.value, "csm_gimbals_deg")
    with pytest.raises(ValueError) as info:
        read_dispersion({"csm_gimbals_deg": PLAN.tolist(), "thresholds_arcsec": [5e-324]})
    refused(info.value, "thresholds_arcsec")
    p = read_dispersion({"csm_gimbals_deg": (PLAN / DEG).tolist(), "lm_platform_offset_deg": -0.0})
    assert p.lm_platform_offset == 0.0 and math.copysign(1.0, p.lm_platform_offset) == 1.0
    ran_well(dispersion(p, cases=100), 100)


JSON_HOSTILE = [None, True, False, "x", "", 0, -0.0, 5e-324, 1.5, -1, 1e300, HUGE_INT, [], [1j]]
JSON_HOSTILE += [[1, 2, 3], [[1, 2, 3]], [[1, 2, HUGE_INT]], {"gauss_arcsec": -0.0}, {}]
JSON_HOSTILE += [{"gauss_arcsec": HUGE_INT}, ["mode1"], ["lsq", "lsq"], [5e-324], [60, 1e300]]
KEYS = [
    "csm_gimbals_deg",
    "methods",
    "x_axis_attitude",
    "misalignment_sigma_deg",
    "lm_platform_offset_deg",
    "noise",
    "flex_sigma_deg",
    "docking_index_deg",
    "docking_index_sigma_deg",
    "thresholds_arcsec",
]


@FUZZ
@given(st.sampled_from(KEYS), st.sampled_from(JSON_HOSTILE))
def test_read_dispersion_refuses_each_hostile_key_by_name(key, value):
    doc = {"csm_gimbals_deg": (PLAN / DEG).tolist(), key: value}
    try:
        problem = read_dispersion(doc)
    except ValueError as e:
        text = str(e)
        assert text.startswith("Expected "), text
        assert f"`{key}`" in text or "`gauss_arcsec`" in text or "method" in text, (key, text)
        for words in NUMPY_WORDS:
            assert words not in text, text
        return
    assert isinstance(problem, DispersionProblem)
    ran_well(dispersion(problem, cases=64), 64)
