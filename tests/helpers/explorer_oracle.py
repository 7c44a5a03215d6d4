"""What the explorer should show, computed straight from the solver and the simulator.

The explorer tests compare its scene and readout against this, not against the
explorer's own model: the scenario is rebuilt here from the documented meaning
of each control.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

import solver
from explorer.scenario.params import Noise, Params
from solver import ARCSEC, DEG
from solver import simulate as sim


@dataclass
class Expected:
    readings: sim.DockedReadings
    eigen: solver.DockedSolution | None
    conventional: solver.TransferSolution
    residual_eigen: float | None
    residual_conventional: float


def _flex(p: Params, k: int) -> np.ndarray:
    """Flex at attitudes 1..k as the control's hint says: none, Y, Z, then Y, Z, Y."""
    axes = [[0, 0, 0], [0, 1, 0], [0, 0, 1], [0, 1, 0], [0, 0, 1], [0, 1, 0]]
    return np.array(axes[:k], float) * p.flex * DEG


@dataclass
class ExpectedLsq:
    readings: sim.DockedReadings
    lsq: solver.LeastSquaresSolution
    residual: float


def expected_lsq(p: Params) -> ExpectedLsq:
    """The least-squares method on all ``p.lsq_attitudes`` attitudes, from the library alone."""
    k = p.lsq_attitudes
    r_csm = np.eye(3)
    r_lm = solver.torquing_matrix(np.array([p.lmp_x, p.lmp_y, p.lmp_z]) * DEG)
    g = np.array(p.csm_gimbals_deg(k))
    r = sim.simulate_docked(
        sim.nav_base_attitudes(g * DEG, r_csm),
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_csm,
        misalignment=np.array([p.mis_x, p.mis_y, p.mis_z]) * DEG,
        docking_index=p.docking_index * DEG,
        flex=_flex(p, k),
        quantize_readings=p.noise is Noise.CDU,
        noise_sigma=p.sigma * ARCSEC if p.noise is Noise.GAUSSIAN else 0.0,
        rng=np.random.default_rng(p.seed),
    )
    assert not p.desired_on  # the tests of least squares use the CSM's platform as desired
    lsq = solver.docked_least_squares(r.csm_gimbals, r.lm_gimbals)
    new = solver.torque_platform(r_lm, lsq.torquing)
    return ExpectedLsq(r, lsq, float(solver.platform_error(new, r_csm)) / ARCSEC)


def expected(p: Params) -> Expected:
    """The readings and both methods' answers for scenario ``p``, from the library alone."""
    r_csm = np.eye(3)  # the explorer's CSM platform is the inertial frame
    r_lm = solver.torquing_matrix(np.array([p.lmp_x, p.lmp_y, p.lmp_z]) * DEG)
    r_des = (
        solver.torquing_matrix(np.array([p.des_x, p.des_y, p.des_z]) * DEG)
        if p.desired_on
        else r_csm
    )
    g = np.array(p.csm_gimbals_deg(3)) * DEG
    flex = np.array([[0, 0, 0], [0, p.flex, 0], [0, 0, p.flex]]) * DEG
    r = sim.simulate_docked(
        sim.nav_base_attitudes(g, r_csm),
        refsmmat_csm=r_csm,
        refsmmat_lm=r_lm,
        refsmmat_lm_desired=r_des,
        misalignment=np.array([p.mis_x, p.mis_y, p.mis_z]) * DEG,
        docking_index=p.docking_index * DEG,
        flex=flex,
        quantize_readings=p.noise is Noise.CDU,
        noise_sigma=p.sigma * ARCSEC if p.noise is Noise.GAUSSIAN else 0.0,
        rng=np.random.default_rng(p.seed),
    )
    option = {"refsmmat_csm": r_csm, "refsmmat_lm_desired": r_des} if p.desired_on else {}
    mode = p.mode()
    k = 3 if mode == 1 else 2
    try:
        eigen = solver.docked_torquing_angles(
            r.csm_gimbals[:k],
            r.lm_gimbals[:k],
            mode=mode,
            x_axis_attitude=p.x_axis_attitude if mode == 2 else 1,
            **option,
        )
    except solver.DegenerateGeometryError:
        eigen = None
    conv = solver.transfer_torquing_angles(
        r.csm_gimbals[0], r.lm_gimbals[0], docking_index=p.docking_index * DEG, **option
    )

    def residual(t: np.ndarray) -> float:
        return float(solver.platform_error(solver.torque_platform(r_lm, t), r_des)) / ARCSEC

    return Expected(
        r, eigen, conv, None if eigen is None else residual(eigen.torquing), residual(conv.torquing)
    )


ROW = re.compile(
    r"^\|\s*(?:▶\s*)?(?P<name>[^|]+?)\s*\|\s*(?P<x>[^|]+)\|\s*(?P<y>[^|]+)\|\s*(?P<z>[^|]+)\|\s*(?P<res>[^|]*)\|?\s*$"
)


def parse_readout(text: str) -> dict[str, tuple[float, ...]]:
    """``{"eigen": (x, y, z, residual), "conventional": ..., "true": (x, y, z)}`` in degrees
    and arcsec, from the readout's markdown table."""
    out: dict[str, tuple[float, ...]] = {}
    for line in text.splitlines():
        m = ROW.match(line.strip())
        if not m or m["x"].strip().startswith(("X (OT)", "--:", "—")):
            continue
        name = m["name"].lower()
        key = (
            "lsq"
            if name.startswith("least")
            else "eigen"
            if name.startswith("eigen")
            else "conventional"
            if name.startswith("conv")
            else "true"
        )
        vals = [float(m[a]) for a in "xyz"]
        res = m["res"].strip()
        if res and res != "—":
            vals.append(float(res))
        out[key] = tuple(vals)
    return out


def quat_matrix(wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a scalar-first quaternion (via scipy, independent of the explorer)."""
    from scipy.spatial.transform import Rotation

    w, x, y, z = wxyz
    return Rotation.from_quat([x, y, z, w]).as_matrix()
