"""The displays ``imu-solve`` prints, in the RTCC's style, of the typed solutions (the
JSON output is :mod:`solver.jsonio`'s; both are in degrees from the same radians)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .eigen import DockedSolution
from .jsonio import GimbalOrder
from .least_squares import LeastSquaresSolution
from .planner import ManeuverPlan, PlanMode
from .problems import Comparison
from .stars import StarSolution
from .transfer import TransferSolution
from .units import ARCSEC, DEG


def _deg(x: npt.ArrayLike) -> float:
    """Radians as degrees, as the JSON output writes them (:func:`solver.jsonio.docked_output`)."""
    return float(np.asarray(x, dtype=np.float64)) / DEG


def _signed(x: float) -> str:
    return f"{round(x, 5) + 0.0:+11.5f}"  # + 0.0 turns -0.0 into 0.0


def warning_lines(warnings: Sequence[str]) -> list[str]:
    """The warnings block of every display."""
    if not warnings:
        return ["  WARNINGS   NONE"]
    return ["  WARNINGS"] + [f"   - {w}" for w in warnings]


def torquing_lines(torquing: npt.ArrayLike) -> list[str]:
    """The gyro torquing table of the torquing angles ``(3,)`` (x, y, z radians)."""
    t = np.asarray(torquing, dtype=np.float64)
    return [
        "  GYRO          TORQUING ANGLE (DEG)",
        f"  X   OT       {_signed(_deg(t[..., 0]))}",
        f"  Y   IN       {_signed(_deg(t[..., 1]))}",
        f"  Z   MI       {_signed(_deg(t[..., 2]))}",
        "  TORQUE ORDER Y (IN), Z (MI), X (OT)",
    ]


def conventional_lines(comparison: Comparison, docking_index_deg: float) -> list[str]:
    """The conventional transfer beside an eigen solution (:func:`solver.compare_conventional`)."""
    diff = comparison.difference / ARCSEC
    return [
        "CONVENTIONAL TRANSFER FROM ATTITUDE 1  (NOMINAL DOCKING ASSUMED)",
        f"  DOCKING INDEX {docking_index_deg:+7.2f} DEG (AS READ IN THE TUNNEL)",
        *torquing_lines(comparison.conventional.torquing),
        f"  EIGEN MINUS CONVENTIONAL {diff:9.1f} ARCSEC  ({diff / 3600:.4f} DEG)",
        "  (A DIFFERENCE BEYOND THE PREDICTED ERROR IS NAVIGATION-BASE MISALIGNMENT",
        "   OR A WRONG DOCKING INDEX: THE EIGEN VECTOR METHOD DOES NOT ASSUME EITHER)",
        *warning_lines(comparison.conventional.warnings),
    ]


def _compared(comparison: Comparison | None, docking_index_deg: float | None) -> list[str]:
    if comparison is None or docking_index_deg is None:
        return []
    return conventional_lines(comparison, docking_index_deg)


def show_docked(
    sol: DockedSolution,
    predicted_arcsec: float | None = None,
    docking_index_deg: float | None = None,
    comparison: Comparison | None = None,
) -> str:
    """The RTCC-style display of a single-case docked solution, with the conventional
    transfer beside it if given."""
    phi2 = "  ----  " if sol.phi2 is None else f"{_deg(sol.phi2):9.4f}"
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE {sol.mode}",
        *torquing_lines(sol.torquing),
        f"  PHI1 {_deg(sol.phi1):9.4f}   PHI2 {phi2}   THETA {_deg(sol.theta):9.4f}   (DEG)",
        *(
            [
                f"  PREDICTED 1-SIGMA PLATFORM ERROR {predicted_arcsec:7.1f} ARCSEC (CDU-QUANTIZED READINGS)"
            ]
            if predicted_arcsec is not None
            else []
        ),
        *warning_lines(sol.warnings),
        *_compared(comparison, docking_index_deg),
    ]
    return "\n".join(lines)


def show_docked_lsq(
    sol: LeastSquaresSolution,
    docking_index_deg: float | None = None,
    comparison: Comparison | None = None,
) -> str:
    """The RTCC-style display of a least-squares docked solution: each observation with its
    rotation angle and the weight it got."""
    phis = [_deg(p) for p in sol.phi]
    weights = [float(w) for w in sol.weights]
    lines = [
        f"LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  LEAST SQUARES  "
        f"{len(phis) + 1} ATTITUDES",
        *torquing_lines(sol.torquing),
        "  OBSERVATION          PHI (DEG)   WEIGHT",
        *(
            f"  EIGEN AXIS {j + 1}  {j + 1}-{j + 2}  {phi:9.4f}   {w:6.3f}"
            for j, (phi, w) in enumerate(zip(phis, weights, strict=False))
        ),
        *(
            f"  X AXIS  ATT {a}       {'----':>9s}   {w:6.3f}"
            for a, w in zip(sol.x_axis_attitudes, weights[len(phis) :], strict=True)
        ),
        f"  SPREAD THETA {float(sol.theta) / DEG:9.4f} (DEG)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {float(sol.predicted_error) / ARCSEC:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        *warning_lines(sol.warnings),
        *_compared(comparison, docking_index_deg),
    ]
    return "\n".join(lines)


def show_stars(sol: StarSolution) -> str:
    """The display of a single-case two-star solution."""
    present, reference = _deg(sol.star_angle_present), _deg(sol.star_angle_reference)
    diff = round(present - reference, 4) + 0.0
    lines = [
        "IMU FINE ALIGNMENT GYRO TORQUING ANGLES  TWO STARS",
        *torquing_lines(sol.torquing),
        f"  STAR ANGLE  SIGHTED {present:9.4f}   CATALOG "
        f"{reference:9.4f}   DIFFERENCE {diff:+8.4f}   (DEG)",
        *warning_lines(sol.warnings),
    ]
    return "\n".join(lines)


def show_torquing(sol: TransferSolution) -> str:
    """The display of a single-case conventional transfer's torquing angles."""
    return "\n".join(
        [
            "LM IMU TORQUING ANGLES  DOCKED  CONVENTIONAL TRANSFER",
            *torquing_lines(sol.torquing),
            *warning_lines(sol.warnings),
        ]
    )


_N20_ROWS = {"OGA": "R1 OGA (ROLL) ", "IGA": "R2 IGA (PITCH)", "MGA": "R3 MGA (YAW)  "}


def show_transfer(
    lm_gimbals: npt.ArrayLike,
    docking_index_deg: float,
    order: GimbalOrder = GimbalOrder.IGA_MGA_OGA,
    sol: TransferSolution | None = None,
) -> str:
    """The display of the predicted LM gimbal angles ``(3,)`` (IGA, MGA, OGA radians) in
    ``order``, and of the torquing angles to them if the LM's readings were solved."""
    lines = [
        "LM GIMBAL ANGLES  CONVENTIONAL DOCKED TRANSFER (NOMINAL DOCKING)",
        f"  DOCKING INDEX {docking_index_deg:+7.2f} DEG (AS READ IN THE TUNNEL)",
        "  GIMBAL        ANGLE (DEG)",
    ]
    values = [_deg(v) for v in order.from_library(np.asarray(lm_gimbals, dtype=np.float64))]
    for name, value in zip(order.labels(), values, strict=True):
        if order is GimbalOrder.N20:  # as the DSKY shows them, 0 to 360
            lines.append(f"  {_N20_ROWS[name]}  {value:10.2f}")
        else:
            lines.append(
                f"  {name:<12s} {value:+11.5f}" if name == "MGA" else f"  {name:<12s} {value:11.5f}"
            )
    if sol is not None:
        lines += show_torquing(sol).splitlines()
    return "\n".join(lines)


def show_plan(plan: ManeuverPlan) -> str:
    """The RTCC-style display of a maneuver plan: the attitudes to fly (CSM gimbal angles),
    the LM angles to expect there, and each maneuver's single-axis rotation."""
    method = "LEAST SQUARES" if plan.mode is PlanMode.LSQ else f"MODE {plan.mode.code}"
    csm = (np.asarray(plan.csm_gimbals) / DEG).tolist()
    lm = (np.asarray(plan.lm_gimbals) / DEG).tolist()
    lines = [
        f"DOCKED ALIGNMENT MANEUVER PLAN  EIGEN VECTOR METHOD  {method}  {len(csm)} ATTITUDES",
        "  ATT   CSM IGA   CSM MGA   CSM OGA     LM IGA    LM MGA    LM OGA   (DEG)",
    ]
    for j, (c, m) in enumerate(zip(csm, lm, strict=True)):
        lines.append(
            f"  {j + 1:3d}  {c[0]:8.2f}  {c[1]:+8.2f}  {c[2]:8.2f}   {m[0]:8.2f}  {m[1]:+8.2f}  "
            f"{m[2]:8.2f}"
        )
    lines.append("  MANEUVER   ROTATION (DEG)   AXIS IN CSM PLATFORM (X, Y, Z)")
    phis = (np.asarray(plan.phi) / DEG).tolist()
    for j, (phi, axis) in enumerate(zip(phis, plan.axes, strict=True)):
        x, y, z = (round(float(a), 4) + 0.0 for a in axis)
        lines.append(f"  {j + 1} TO {j + 2}     {phi:9.2f}        {x:+7.4f} {y:+7.4f} {z:+7.4f}")
    theta_note = {
        PlanMode.MODE_1: "BETWEEN THE EIGEN AXES",
        PlanMode.MODE_2: "ROTATION AXIS TO DOCKED X AXIS",
        PlanMode.LSQ: "SPREAD OF THE AXES",
    }[plan.mode]
    lines += [
        f"  THETA {plan.theta / DEG:7.2f} (DEG, {theta_note})",
        f"  MAX |MGA| ALONG THE MANEUVERS {plan.max_mga / DEG:6.2f} (DEG, LIMIT "
        f"{plan.max_mga_limit / DEG:.2f}, BOTH IMUS)",
        f"  PREDICTED 1-SIGMA PLATFORM ERROR {plan.predicted_error / ARCSEC:7.1f} ARCSEC "
        "(CDU-QUANTIZED READINGS)",
        "  MANEUVER EACH STEP ABOUT ONE AXIS; READ BOTH IMUS AT EVERY ATTITUDE, 1 FIRST"
        + ("; X AXIS AT ATT 1" if plan.mode is PlanMode.MODE_2 else ""),
    ]
    return "\n".join(lines)
