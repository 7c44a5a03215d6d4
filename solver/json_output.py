"""The output objects ``imu-solve --json`` writes (degrees, arcseconds), and the docked input
object of readings in radians: the writers beside :mod:`solver.jsonio`'s readers."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .eigen import DockedSolution
from .json_values import GimbalOrder
from .least_squares import LeastSquaresSolution
from .planner import ManeuverPlan
from .stars import StarSolution
from .units import ARCSEC, DEG

FloatArray = npt.NDArray[np.float64]


PLAN_OUTPUT_KEYS = (
    "lm_gimbals_deg",
    "phi_deg",
    "theta_deg",
    "predicted_error_arcsec",
    "max_mga_deg",
)
"""Keys of ``imu-solve plan --json``'s output that a dispersion input may carry: known, and
ignored, so that a plan is an input as it stands."""


def plan_output(plan: ManeuverPlan) -> dict[str, Any]:
    """The plan output object."""
    return {
        "csm_gimbals_deg": (np.asarray(plan.csm_gimbals) / DEG).tolist(),
        "lm_gimbals_deg": (np.asarray(plan.lm_gimbals) / DEG).tolist(),
        "phi_deg": (np.asarray(plan.phi) / DEG).tolist(),
        "theta_deg": plan.theta / DEG,
        "predicted_error_arcsec": plan.predicted_error / ARCSEC,
        "max_mga_deg": plan.max_mga / DEG,
    }


def degrees_of(x: object) -> float:
    return float(np.asarray(x, dtype=np.float64)) / DEG


def xyz_degrees(t: FloatArray) -> dict[str, float]:
    return {"x": degrees_of(t[..., 0]), "y": degrees_of(t[..., 1]), "z": degrees_of(t[..., 2])}


def docked_output(sol: DockedSolution) -> dict[str, Any]:
    """The docked output object of a single-case solution."""
    return {
        "torquing_deg": xyz_degrees(sol.torquing),
        "phi1_deg": degrees_of(sol.phi1),
        "phi2_deg": None if sol.phi2 is None else degrees_of(sol.phi2),
        "theta_deg": degrees_of(sol.theta),
        "warnings": list(sol.warnings),
    }


def lsq_output(sol: LeastSquaresSolution) -> dict[str, Any]:
    """The docked least-squares output object of a single-case solution."""
    return {
        "torquing_deg": xyz_degrees(sol.torquing),
        "predicted_error_arcsec": float(sol.predicted_error) / ARCSEC,
        "phi_deg": [degrees_of(p) for p in sol.phi],
        "warnings": list(sol.warnings),
    }


def stars_output(sol: StarSolution) -> dict[str, Any]:
    """The stars output object of a single-case solution."""
    return {
        "torquing_deg": xyz_degrees(sol.torquing),
        "star_angle_present_deg": degrees_of(sol.star_angle_present),
        "star_angle_reference_deg": degrees_of(sol.star_angle_reference),
        "warnings": list(sol.warnings),
    }


def torquing_output(torquing: FloatArray) -> dict[str, float]:
    """Torquing angles ``(3,)`` in radians as the ``{"x", "y", "z"}`` degrees object."""
    return xyz_degrees(torquing)


def transfer_output(
    lm_gimbals: FloatArray,
    torquing: FloatArray | None = None,
    order: GimbalOrder = GimbalOrder.IGA_MGA_OGA,
) -> dict[str, Any]:
    """The transfer output object; ``torquing_deg`` only when the LM readings were given."""
    out: dict[str, Any] = {
        "lm_gimbals_deg": [degrees_of(v) for v in order.from_library(lm_gimbals)]
    }
    if torquing is not None:
        out["torquing_deg"] = xyz_degrees(torquing)
    return out


def docked_input(
    csm_gimbals: npt.ArrayLike,
    lm_gimbals: npt.ArrayLike,
    *,
    mode: int = 1,
    x_axis_attitude: int = 1,
    refsmmat_csm: npt.ArrayLike | None = None,
    refsmmat_lm_desired: npt.ArrayLike | None = None,
) -> dict[str, Any]:
    """The docked input object for readings in radians (what ``imu-solve docked`` reads)."""
    doc: dict[str, Any] = {
        "mode": mode,
        "csm_gimbals_deg": (np.asarray(csm_gimbals) / DEG).tolist(),
        "lm_gimbals_deg": (np.asarray(lm_gimbals) / DEG).tolist(),
    }
    if mode == 2:
        doc["x_axis_attitude"] = x_axis_attitude
    if refsmmat_csm is not None and refsmmat_lm_desired is not None:
        doc["refsmmat_csm"] = np.asarray(refsmmat_csm, dtype=np.float64).tolist()
        doc["refsmmat_lm_desired"] = np.asarray(refsmmat_lm_desired, dtype=np.float64).tolist()
    return doc
