"""Problems as types: what each command of ``imu-solve`` solves, in radians.

The JSON readers (:mod:`solver.jsonio`) return these, and the CLI and the explorer pass them
to the solvers; nothing rebuilds keyword dicts.  A problem holds its inputs as the solver
takes them (radians, (IGA, MGA, OGA)) and says which solver it is for by its type: a
least-squares problem cannot reach :func:`solver.docked_torquing_angles`.

The comparison of the eigen vector method with the conventional transfer, which the CLI
prints and the explorer draws, is :func:`compare_conventional`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from .accuracy import PredictedError, predicted_docked_error
from .eigen import DockedSolution, docked_torquing_angles
from .least_squares import LeastSquaresSolution, docked_least_squares
from .methods import Method as Method
from .planner import ManeuverPlan, PlanMode, plan_docked_maneuvers
from .platform import platform_error, torquing_matrix
from .stars import StarSolution, star_torquing_angles
from .transfer import TransferSolution, transfer_lm_gimbals, transfer_torquing_angles
from .units import ARCSEC, DEG

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class DockedProblem:
    """The eigen vector method's readings (modes 1 and 2).

    Attributes
    ----------
    csm_gimbals, lm_gimbals : ndarray of float64, shape (k, 3)
        The simultaneous (IGA, MGA, OGA) readings of both IMUs at each attitude, radians
        (k = 3 in mode 1, 2 in mode 2).
    mode : {1, 2}
        The method's mode.
    x_axis_attitude : {1, 2}
        Mode 2's attitude at which the docked X axis is used.
    refsmmat_csm, refsmmat_lm_desired : ndarray of float64, shape (3, 3), or None
        The REFSMMAT option's pair, both or neither.
    docking_index : float or None
        The docking index as read (radians, flown sign), only for the comparison with the
        conventional transfer; None when not given.

    Examples
    --------
    >>> import numpy as np
    >>> from solver import simulate as sim
    >>> from solver.problems import DockedProblem
    >>> from solver.rotations import random_rotations
    >>> rng = np.random.default_rng(2)
    >>> att = sim.maneuver(random_rotations(rng), sim.axes_at_angle(rng, np.radians(90.0)),
    ...                    np.radians([60.0, 60.0]))
    >>> lm = random_rotations(rng)
    >>> r = sim.simulate_docked(att, refsmmat_csm=np.eye(3), refsmmat_lm=lm,
    ...                         misalignment=np.radians([0.5, 0.0, 0.0]))
    >>> problem = DockedProblem(r.csm_gimbals, r.lm_gimbals)
    >>> print(np.degrees(problem.solve().torquing - sim.true_torquing_angles(lm, np.eye(3))).round(9) + 0.0)
    [0. 0. 0.]
    """

    csm_gimbals: FloatArray
    lm_gimbals: FloatArray
    mode: int = 1
    x_axis_attitude: int = 1
    refsmmat_csm: FloatArray | None = None
    refsmmat_lm_desired: FloatArray | None = None
    docking_index: float | None = None

    def solve(self, **options: object) -> DockedSolution:
        """:func:`solver.docked_torquing_angles` on these readings (``details``,
        ``on_invalid``, ``reading_error`` as it takes them)."""
        return docked_torquing_angles(
            self.csm_gimbals,
            self.lm_gimbals,
            mode=self.mode,
            x_axis_attitude=self.x_axis_attitude,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm_desired=self.refsmmat_lm_desired,
            **options,  # type: ignore[arg-type]
        )

    def predicted(self, noise: float | str = "cdu") -> PredictedError:
        """:func:`solver.predicted_docked_error` of the solution."""
        return predicted_docked_error(
            self.csm_gimbals,
            self.lm_gimbals,
            mode=self.mode,
            x_axis_attitude=self.x_axis_attitude,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm_desired=self.refsmmat_lm_desired,
            noise=noise,
        )


@dataclass(frozen=True)
class LeastSquaresProblem:
    """Readings at any number of attitudes for :func:`solver.docked_least_squares`."""

    csm_gimbals: FloatArray
    lm_gimbals: FloatArray
    x_axis_attitudes: tuple[int, ...] = ()
    refsmmat_csm: FloatArray | None = None
    refsmmat_lm_desired: FloatArray | None = None
    docking_index: float | None = None

    def solve(self, **options: object) -> LeastSquaresSolution:
        """:func:`solver.docked_least_squares` on these readings (``noise``, ``on_invalid``)."""
        return docked_least_squares(
            self.csm_gimbals,
            self.lm_gimbals,
            x_axis_attitudes=self.x_axis_attitudes,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm_desired=self.refsmmat_lm_desired,
            **options,  # type: ignore[arg-type]
        )


@dataclass(frozen=True)
class PlanProblem:
    """A start for :func:`solver.plan_docked_maneuvers`; None means the planner's default."""

    csm_gimbals_start: FloatArray
    mode: PlanMode = PlanMode.MODE_1
    attitudes: int | None = None
    max_mga: float | None = None
    docking_index: float | None = None
    refsmmat_csm: FloatArray | None = None
    refsmmat_lm: FloatArray | None = None

    def solve(self) -> ManeuverPlan:
        extra: dict[str, float] = {}
        if self.max_mga is not None:
            extra["max_mga"] = self.max_mga
        if self.docking_index is not None:
            extra["docking_index"] = self.docking_index
        return plan_docked_maneuvers(
            self.csm_gimbals_start,
            attitudes=self.attitudes,
            mode=self.mode,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm=self.refsmmat_lm,
            **extra,
        )


@dataclass(frozen=True)
class StarProblem:
    """Two sighted stars for :func:`solver.star_torquing_angles`."""

    stars_present: FloatArray
    stars_reference: FloatArray
    m_r_ds: FloatArray

    def solve(self) -> StarSolution:
        return star_torquing_angles(self.stars_present, self.stars_reference, self.m_r_ds)


@dataclass(frozen=True)
class TransferProblem:
    """One CSM reading (and optionally the LM's) for the conventional transfer.

    ``refsmmat_lm``: the LM REFSMMAT the predicted readings assume, which is also the one
    :meth:`solve` torques the LM platform to (with ``refsmmat_csm``, the REFSMMAT option).
    """

    csm_gimbals: FloatArray
    docking_index: float = 0.0
    refsmmat_csm: FloatArray | None = None
    refsmmat_lm: FloatArray | None = None
    lm_gimbals: FloatArray | None = None

    def solve(self, **options: object) -> TransferSolution:
        """:func:`solver.transfer_torquing_angles` on the pair of readings (``on_invalid``
        as it takes it); a problem without the LM's reading has nothing to torque."""
        if self.lm_gimbals is None:
            raise ValueError(
                "lm_gimbals: expected the LM's (IGA, MGA, OGA) reading to torque the LM "
                "platform, got none (only the predicted readings need no LM reading)"
            )
        return transfer_torquing_angles(
            self.csm_gimbals,
            self.lm_gimbals,
            docking_index=self.docking_index,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm_desired=self.refsmmat_lm,
            **options,  # type: ignore[arg-type]
        )

    def lm_gimbals_predicted(self) -> FloatArray:
        """:func:`solver.transfer_lm_gimbals`: the LM readings nominal docking predicts."""
        return transfer_lm_gimbals(
            self.csm_gimbals,
            docking_index=self.docking_index,
            refsmmat_csm=self.refsmmat_csm,
            refsmmat_lm=self.refsmmat_lm,
        )


@dataclass(frozen=True)
class DispersionProblem:
    """A planned alignment and the dispersions of everything it does not control, for
    :func:`solver.dispersion`.  Radians.

    Attributes
    ----------
    csm_gimbals : ndarray of float64, shape (k, 3)
        The CSM (IGA, MGA, OGA) at each attitude to fly, radians, 1 <= k <= 6, as
        :func:`solver.plan_docked_maneuvers` gives them.
    methods : tuple of Method
        The methods to run; empty (the default) means all that fit k.
    x_axis_attitude : {1, 2}
        With two attitudes, where mode 2 (and least squares) use the docked X axis.
    misalignment_sigma : ndarray of float64, shape (3,)
        Gaussian 1-sigma of the navigation-base misalignment per LM NB axis, radians
        (default 0.1 deg each).
    lm_platform_offset : float
        The LM platform's offset from the CSM's before torquing, uniform within +- this about
        each axis, radians (default 5 deg).
    noise : "cdu" or float
        ``"cdu"`` (readings quantized to whole CDU counts) or a Gaussian reading 1-sigma in
        radians (a study's :class:`solver.noise.Noise` is taken too, and kept in this form).
    flex_sigma : float
        Tunnel flex at each attitude, 1-sigma per axis, radians (default 0).
    docking_index : float
        The docking index as read, radians (default 0).
    docking_index_sigma : float
        The 1-sigma error of that reading, radians (default 0.1 deg); the conventional
        transfer assumes the reading.
    thresholds : tuple of float
        The residual platform errors whose exceedance is counted, radians (default 30, 60 and
        120 arcsec).

    Examples
    --------
    >>> import numpy as np
    >>> from solver import DEG, DispersionProblem
    >>> plan = np.array([[20, 10, 30], [110, 10, 30], [20, 10, 120]]) * DEG
    >>> problem = DispersionProblem(plan)
    >>> problem.attitudes, [m.value for m in problem.chosen_methods()]
    (3, ['mode1', 'lsq', 'conventional'])
    """

    csm_gimbals: FloatArray
    methods: tuple[Method, ...] = ()
    x_axis_attitude: int = 1
    misalignment_sigma: FloatArray = field(default_factory=lambda: np.full(3, 0.1 * DEG))
    lm_platform_offset: float = 5.0 * DEG
    noise: float | str = "cdu"
    flex_sigma: float = 0.0
    docking_index: float = 0.0
    docking_index_sigma: float = 0.1 * DEG
    thresholds: tuple[float, ...] = (30.0 * ARCSEC, 60.0 * ARCSEC, 120.0 * ARCSEC)

    def __post_init__(self) -> None:
        # Every field checked and normalized as the problem is made: ValueError naming it.
        from ._dispersion_checks import check_dispersion_problem

        check_dispersion_problem(self, Method)

    @property
    def attitudes(self) -> int:
        return int(self.csm_gimbals.shape[0])

    def chosen_methods(self) -> tuple[Method, ...]:
        """The methods to run: those given, or every one that fits the attitudes."""
        return self.methods or tuple(m for m in Method if m.fits(self.attitudes))


@dataclass(frozen=True)
class Comparison:
    """The conventional transfer beside an eigen (or least-squares) solution.

    ``difference``: radians between the two torqued platforms (both torque the same
    platform, so the angle between ``T_eigen`` and ``T_conventional`` is theirs).
    """

    conventional: TransferSolution
    difference: float

    @classmethod
    def of(cls, conventional: TransferSolution, torquing: npt.ArrayLike) -> Comparison:
        """The conventional solution beside ``torquing`` (x, y, z radians)."""
        diff = platform_error(torquing_matrix(torquing), torquing_matrix(conventional.torquing))
        return cls(conventional, float(diff))


def conventional(
    problem: DockedProblem | LeastSquaresProblem, docking_index: float
) -> TransferSolution:
    """The conventional transfer from attitude 1's pair of readings, with the problem's
    REFSMMAT option: the method the eigen vector method replaced."""
    return TransferProblem(
        problem.csm_gimbals[0],
        docking_index,
        problem.refsmmat_csm,
        problem.refsmmat_lm_desired,
        problem.lm_gimbals[0],
    ).solve()


def compare_conventional(
    problem: DockedProblem | LeastSquaresProblem, torquing: npt.ArrayLike, docking_index: float
) -> Comparison:
    """The conventional transfer and how far its torqued platform is from ``torquing``'s."""
    return Comparison.of(conventional(problem, docking_index), torquing)


__all__ = [
    "Comparison",
    "DispersionProblem",
    "DockedProblem",
    "LeastSquaresProblem",
    "Method",
    "PlanProblem",
    "StarProblem",
    "TransferProblem",
    "compare_conventional",
    "conventional",
]
