"""One Noise type (issue 29 item 4): the accuracy study's ``Noise`` is a dispersion study's
noise too, kept in the problem's documented form ("cdu" or a sigma in radians)."""

from __future__ import annotations

import numpy as np
import pytest

import solver
from solver import ARCSEC, CDU_SIGMA, DEG
from solver.dispersion import to_json
from solver.noise import Noise

PLAN = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG


@pytest.mark.parametrize(
    ("noise", "stored"), [(Noise.parse("cdu"), "cdu"), (Noise.parse("gauss:20"), 20 * ARCSEC)]
)
def test_a_study_noise_is_a_dispersion_noise(noise, stored):
    given = solver.DispersionProblem(PLAN, noise=noise)  # type: ignore[arg-type]
    assert given.noise == stored
    same = solver.DispersionProblem(PLAN, noise=stored)
    assert to_json(solver.dispersion(given, cases=3000, seed=2)) == to_json(
        solver.dispersion(same, cases=3000, seed=2)
    )


def test_noise_of_each_form():
    assert Noise.of("cdu") == Noise("cdu", CDU_SIGMA)
    assert Noise.of(0.0) == Noise("gauss", 0.0)  # exact readings
    assert Noise.of(Noise.parse("gauss:5")).sigma == pytest.approx(5 * ARCSEC)
