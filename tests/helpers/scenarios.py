"""Ground-truth scenarios for the tests, built only from the simulator.

Nothing here calls the methods under test: every expected value in the tests
comes from the simulator's truth, scipy, or a published relation.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from solver import simulate as sim
from solver.rotations import random_rotations, rotation_about
from solver.units import DEG


@dataclass(frozen=True)
class Scenario:
    readings: sim.DockedReadings
    phi: np.ndarray  # (n, 2) true rotation angles
    axes: np.ndarray  # (n, 2, 3) true inertial eigen axes
    misalignment: np.ndarray  # (n, 3)

    def map(self, fn: Callable[[np.ndarray], np.ndarray]) -> Scenario:
        """The scenario with ``fn`` applied to every per-case array."""
        r = self.readings
        fields = {f.name: fn(getattr(r, f.name)) for f in dataclasses.fields(r)}
        return Scenario(
            sim.DockedReadings(**fields), fn(self.phi), fn(self.axes), fn(self.misalignment)
        )

    @property
    def max_mga(self) -> np.ndarray:
        r = self.readings
        return np.abs(np.concatenate([r.csm_gimbals[..., 1], r.lm_gimbals[..., 1]], -1)).max(-1)


def _draw(
    rng: np.random.Generator,
    n: int,
    phi_deg: tuple[float, float],
    theta_deg: tuple[float, float],
    misalignment_deg: float,
    desired: bool,
    k: int,
    sim_options: dict[str, Any],
) -> Scenario:
    theta = rng.uniform(*theta_deg, n) * DEG
    axes = sim.axes_at_angle(rng, theta, (n,))
    phi = rng.uniform(*phi_deg, (n, 2)) * DEG
    r_csm = random_rotations(rng, (n,))
    r_lm = random_rotations(rng, (n,))
    r_des = random_rotations(rng, (n,)) if desired else None
    direction = rng.standard_normal((n, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    mis = direction * rng.uniform(0.0, misalignment_deg, (n, 1)) * DEG
    att = sim.maneuver(random_rotations(rng, (n,)), axes[:, : k - 1], phi[:, : k - 1])
    readings = sim.simulate_docked(
        att,
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        misalignment=mis,
        rng=rng,
        **sim_options,
    )
    return Scenario(readings, phi, axes, mis)


def random_scenario(
    rng: np.random.Generator,
    n: int,
    *,
    phi_deg: tuple[float, float] = (35.0, 145.0),
    theta_deg: tuple[float, float] = (35.0, 145.0),
    misalignment_deg: float = 10.0,
    desired: bool = False,
    k: int = 3,
    max_mga_deg: float | None = None,
    **sim_options: Any,
) -> Scenario:
    """n random docked cases: random platforms and attitudes, misalignments up to the bound.

    ``max_mga_deg`` keeps only cases whose readings all have |MGA| below it.
    """
    args = (phi_deg, theta_deg, misalignment_deg, desired, k, sim_options)
    if max_mga_deg is None:
        return _draw(rng, n, *args)
    parts: list[Scenario] = []
    have = 0
    while have < n:
        s = _draw(rng, n, *args)
        keep = s.max_mga <= max_mga_deg * DEG
        parts.append(s.map(lambda a, keep=keep: a[keep]))
        have += int(keep.sum())
    whole = parts[0] if len(parts) == 1 else _concat(parts)
    return whole.map(lambda a: a[:n])


def _concat(parts: list[Scenario]) -> Scenario:
    def cat(get: Callable[[Scenario], np.ndarray]) -> np.ndarray:
        return np.concatenate([get(p) for p in parts])

    names = [f.name for f in dataclasses.fields(sim.DockedReadings)]
    readings = {n: cat(lambda p, n=n: getattr(p.readings, n)) for n in names}
    return Scenario(
        sim.DockedReadings(**readings),
        cat(lambda p: p.phi),
        cat(lambda p: p.axes),
        cat(lambda p: p.misalignment),
    )


def single_case(
    *,
    phi_deg: tuple[float, float] = (60.0, 70.0),
    theta_deg: float = 80.0,
    misalignment_deg: tuple[float, float, float] = (0.0, 0.0, 0.0),
    lm_offset_deg: float = 4.0,
    k: int = 3,
    seed: int = 7,
    **sim_options: Any,
) -> Scenario:
    """One deterministic docked case with the given geometry (arrays without a batch axis)."""
    rng = np.random.default_rng(seed)
    axes = sim.axes_at_angle(rng, theta_deg * DEG, ())
    phi = np.array(phi_deg) * DEG
    r_csm = random_rotations(rng)
    r_lm = rotation_about([1.0, 2.0, 3.0], lm_offset_deg * DEG) @ r_csm
    att = sim.maneuver(random_rotations(rng), axes[: k - 1], phi[: k - 1])
    mis = np.array(misalignment_deg) * DEG
    readings = sim.simulate_docked(
        att, refsmmat_csm=r_csm, refsmmat_lm=r_lm, misalignment=mis, rng=rng, **sim_options
    )
    return Scenario(readings, phi, axes, mis)


def wrap(angle: np.ndarray) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return np.mod(angle + np.pi, 2 * np.pi) - np.pi
