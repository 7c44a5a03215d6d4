"""The two-star tab's scenario, computed: two catalogue stars sighted from a misaligned
platform, and the 1972 method's answer.  No viser."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

import solver
from solver import ARCSEC, DEG, DegenerateGeometryError
from solver import simulate as sim
from solver.rotations import rotation_from_vector
from solver.stars import STAR_ANGLE_TOL

from . import data
from .params import Misidentified, Params

FloatArray = npt.NDArray[np.float64]
DESIRED = np.eye(3)
"""The desired platform: the inertial frame."""


@dataclass(frozen=True)
class Star:
    code: str  # the DSKY octal code
    name: str
    vector: FloatArray  # (3,) basic reference frame


def load_catalog() -> list[Star]:
    """The Apollo 11 computer's 37 navigation stars (``explorer/data/apollo_stars.csv``)."""
    stars = []
    for line in data.text("apollo_stars.csv").splitlines()[1:]:
        cols = line.split(",")
        stars.append(Star(cols[0], cols[2], np.array([float(c) for c in cols[3:6]])))
    return stars


@dataclass(frozen=True)
class StarCheck:
    """The 1972 star angle difference check: sighted vs catalogued separation, radians."""

    sighted: float
    catalogue: float
    tolerance: float

    @property
    def difference(self) -> float:
        return self.sighted - self.catalogue

    @property
    def passed(self) -> bool:
        return abs(self.difference) <= self.tolerance


@dataclass(frozen=True)
class StarView:
    """The two-star case of scenario ``params``.

    ``stars`` are the two the crew entered (whose catalogue lines are used); ``sighted_stars``
    the two really sighted (one differs from ``stars`` when a star is misidentified).
    ``solution`` is what the 1972 method computes from the sightings: with a misidentified
    star, what the torquing would do if nobody heeded the star angle check.
    """

    stars: tuple[Star, Star]
    refsmmat_present: FloatArray
    refsmmat_desired: FloatArray
    sighted: FloatArray  # (2, 3) present SM coordinates
    solution: solver.StarSolution | None
    error: str | None
    truth: FloatArray
    residual: float | None  # arcsec: the platform's error after torquing by ``solution``
    torqued: FloatArray | None = None
    """The present platform after torquing by ``solution`` (None: refused)."""
    sighted_stars: tuple[Star, Star] | None = None
    misidentified: int | None = None
    """Which entered star (0 or 1) was really another one; None when both are right."""
    check: StarCheck | None = None

    @property
    def really_sighted(self) -> tuple[Star, Star]:
        return self.stars if self.sighted_stars is None else self.sighted_stars


def _star(catalog: list[Star], index: int) -> Star:
    return catalog[min(max(index, 0), len(catalog) - 1)]


def star_view(p: Params, catalog: list[Star]) -> StarView:
    """Sight two catalog stars from a misaligned platform and solve the 1972 method.

    With a misidentified star the crew sights ``p.actual_star`` instead of the entered one;
    the method still pairs the sighting with the entered star's catalogue line, so the star
    angle check fails, and the torquing it computes is shown as what would happen unchecked.
    """
    entered = (_star(catalog, p.star1), _star(catalog, p.star2))
    wrong = {Misidentified.STAR1: 0, Misidentified.STAR2: 1}.get(p.misidentified)
    sighted_stars = list(entered)
    if wrong is not None:
        sighted_stars[wrong] = _star(catalog, p.actual_star)
        if sighted_stars[wrong] is entered[wrong]:
            wrong = None  # the "other" star is the entered one: nothing misidentified
    desired = DESIRED
    present = rotation_from_vector(np.array([p.smis_x, p.smis_y, p.smis_z]) * DEG) @ desired
    ref = np.stack([s.vector for s in entered])
    really = np.stack([s.vector for s in sighted_stars])
    sighted = sim.simulate_stars(
        really, present, sigma=p.ssigma * ARCSEC, rng=np.random.default_rng(p.star_seed + 7)
    )
    sol = err = check = new = None
    residual = None
    try:
        # A failed check is a warning, not a refusal: the angles are what torquing would do.
        sol = solver.star_torquing_angles(sighted, ref, desired)
        new = solver.torque_platform(present, sol.torquing)
        residual = float(solver.platform_error(new, desired)) / ARCSEC
        check = StarCheck(
            float(sol.star_angle_present), float(sol.star_angle_reference), STAR_ANGLE_TOL
        )
    except (DegenerateGeometryError, ValueError) as exc:
        err = str(exc)
    return StarView(
        stars=entered,
        refsmmat_present=present,
        refsmmat_desired=desired,
        sighted=sighted,
        solution=sol,
        error=err,
        truth=sim.true_torquing_angles(present, desired),
        residual=residual,
        torqued=new,
        sighted_stars=None if wrong is None else (sighted_stars[0], sighted_stars[1]),
        misidentified=wrong,
        check=check,
    )
