"""IMU platform alignment of the Apollo and Shuttle era.

- :func:`docked_torquing_angles`: the 1969 RTCC eigen vector method (LM IMU
  torquing angles while docked to the CSM), modes 1 and 2 and the REFSMMAT option.
- :func:`docked_least_squares`: the same observations at any number of attitudes,
  weighted and solved as a Wahba problem, with its predicted error.
- :func:`plan_docked_maneuvers`: the attitudes to fly for the smallest predicted
  error, with ``|MGA|`` of both IMUs within a limit all along the maneuvers.
- :func:`star_torquing_angles`: the 1972 Shuttle two-star fine alignment.
- :func:`transfer_lm_gimbals`, :func:`transfer_torquing_angles`: the conventional
  docked transfer that assumes nominal docking.
- :func:`dispersion`: Monte Carlo of a planned alignment, on one core or a Dask cluster.
- :mod:`solver.simulate`: an independent ground-truth simulator.

Radians throughout; gimbal triples are (IGA, MGA, OGA); torquing angles are
(x, y, z), applied Y, then Z, then X.
"""

from .accuracy import PredictedError, predicted_docked_error, predicted_star_error
from .dispersion import Dispersion, dispersion
from .eigen import DockedSolution, docked_torquing_angles
from .errors import DegenerateGeometryError
from .flags import Reason, Warn
from .gimbals import arctrig, gimbals_from_smnb, q1, q2, q3, smnb
from .least_squares import LeastSquaresSolution, docked_least_squares
from .planner import ManeuverPlan, PlanMode, plan_docked_maneuvers
from .platform import platform_error, torque_platform, torquing_matrix
from .problems import DispersionProblem, Method
from .stars import StarSolution, star_torquing_angles
from .transfer import (
    TransferSolution,
    nominal_docking_matrix,
    transfer_lm_gimbals,
    transfer_torquing_angles,
)
from .units import ARCSEC, CDU_COUNT, CDU_SIGMA, DEG

__version__ = "0.1.0"

# Last: gives the solution classes their displays (print, a notebook's table), which live
# above them with the CLI's.
from . import display  # noqa: F401

__all__ = [
    "ARCSEC",
    "CDU_COUNT",
    "CDU_SIGMA",
    "DEG",
    "DegenerateGeometryError",
    "Dispersion",
    "DispersionProblem",
    "DockedSolution",
    "LeastSquaresSolution",
    "ManeuverPlan",
    "Method",
    "PlanMode",
    "PredictedError",
    "Reason",
    "StarSolution",
    "TransferSolution",
    "Warn",
    "__version__",
    "arctrig",
    "dispersion",
    "docked_least_squares",
    "docked_torquing_angles",
    "gimbals_from_smnb",
    "nominal_docking_matrix",
    "plan_docked_maneuvers",
    "platform_error",
    "predicted_docked_error",
    "predicted_star_error",
    "q1",
    "q2",
    "q3",
    "smnb",
    "star_torquing_angles",
    "torque_platform",
    "torquing_matrix",
    "transfer_lm_gimbals",
    "transfer_torquing_angles",
]
