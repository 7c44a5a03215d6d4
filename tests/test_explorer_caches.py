"""The explorer's caches by input (the conventional transfer's, for latency) give what a
fresh computation gives, and the physics they carry is right."""

from __future__ import annotations

import math

import numpy as np

from explorer.scenario import docked as model
from explorer.scenario.params import Noise, Params
from solver import problems
from solver.units import DEG


def test_conventional_transfer_is_off_by_the_misalignment() -> None:
    """The conventional transfer assumes nominal docking, so with exact readings it leaves
    the LM platform off by exactly the navigation-base misalignment (its definition)."""
    p = Params(noise=Noise.NONE, mis_x=0.3, mis_y=-0.2, mis_z=0.1, flex=0.0)
    view = model.docked_view(p)
    assert view.residual_conventional is not None
    want = math.sqrt(0.3**2 + 0.2**2 + 0.1**2) * 3600.0
    assert abs(view.residual_conventional - want) < 1e-6


def test_cached_conventional_transfer_is_a_fresh_one() -> None:
    """A slider on attitude 2 leaves attitude 1's readings alone and the cache serves the
    transfer; bit for bit what solver.problems.conventional computes afresh, for every
    scenario of a drag (with and without the REFSMMAT option)."""
    for desired_on in (False, True):
        base = Params(desired_on=desired_on, des_x=0.4)
        for mga2 in np.linspace(0.0, 20.0, 6):
            p = base.with_(mga2=float(mga2))
            r = model.simulate(p)
            problem = model.docked_problem(p, r)
            got = model.conventional_of(problem, p.docking_index * DEG)
            want = problems.conventional(problem, p.docking_index * DEG)
            np.testing.assert_array_equal(got.torquing, want.torquing)
            np.testing.assert_array_equal(got.a1, want.a1)
            assert got.warnings == want.warnings
    info = model.cached_transfer.cache_info()
    assert info.hits > 0, info
