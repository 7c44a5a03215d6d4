"""The "Plan maneuvers" button's computation: no viser here.

:func:`plan_for` runs :func:`solver.plan_docked_maneuvers` from the scenario's
attitude 1 for its method (mode 1, mode 2, or least squares with its attitude
count; the conventional transfer needs no maneuver, so it plans for mode 1),
with the docking index and the LM platform the scenario sets, through the
nominal docking as the planner does (no one knows the navigation-base
misalignment before the alignment).  It then flies each planned maneuver in
small steps and reads both IMUs' middle gimbal along it, for the readout and
for the |MGA|-along-the-path plot (:func:`explorer.text.plan.mga_plot`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

import solver
from solver import DEG
from solver import simulate as sim
from solver.policy import GIMBAL_LOCK_WARN
from solver.rotations import rotation_from_vector, rotation_vector

from .params import Method, Params

FloatArray = npt.NDArray[np.float64]

MAX_MGA_DEG = GIMBAL_LOCK_WARN / DEG
"""Where the Apollo computer lit GIMBAL LOCK: the plan keeps both IMUs within it."""
SAMPLES = 601
"""Points along each maneuver where the plot and the readout read the gimbals (0.25 deg
apart on a 150 deg rotation)."""


@dataclass(frozen=True)
class PlanView:
    """A plan made for scenario ``params`` and its |MGA| along the path."""

    params: Params
    plan: solver.ManeuverPlan
    mga_csm_deg: FloatArray  # (k - 1, SAMPLES) CSM MGA along each maneuver, deg
    mga_lm_deg: FloatArray  # (k - 1, SAMPLES) LM MGA, deg

    @property
    def changes(self) -> dict[str, float]:
        """The slider values of attitudes 2..k (deg; IGA and OGA in 0..360)."""
        g = self.plan.csm_gimbals / DEG
        out: dict[str, float] = {}
        for j in range(1, g.shape[0]):
            iga, mga, oga = (float(v) for v in g[j])
            out |= {f"iga{j + 1}": iga % 360.0, f"mga{j + 1}": mga, f"oga{j + 1}": oga % 360.0}
        return out

    @property
    def start(self) -> dict[str, float]:
        """The slider values of attitude 1 the plan started from."""
        return {key: self.params.value(key) for key in ("iga1", "mga1", "oga1")}

    def fits(self, p: Params) -> bool:
        """Whether scenario ``p`` still flies this plan: the same method's plan, from the
        same attitude 1 to the same attitudes."""
        if plan_mode(p) != plan_mode(self.params):
            return False
        return all(p.value(key) == value for key, value in {**self.changes, **self.start}.items())

    def leg_max_deg(self) -> list[tuple[float, float]]:
        """The largest |MGA| of the CSM and of the LM along each maneuver, deg."""
        return [
            (float(np.abs(c).max()), float(np.abs(m).max()))
            for c, m in zip(self.mga_csm_deg, self.mga_lm_deg, strict=True)
        ]


def plan_mode(p: Params) -> tuple[solver.PlanMode, int]:
    """The planner's mode and attitude count for the scenario's method."""
    if p.method is Method.MODE2:
        return solver.PlanMode.MODE_2, 2
    if p.method is Method.LSQ:
        return solver.PlanMode.LSQ, p.lsq_attitudes
    return solver.PlanMode.MODE_1, 3


def lm_platform_estimate(p: Params) -> FloatArray:
    """The LM platform the scenario sets (the planner's estimate of it)."""
    return solver.torquing_matrix(np.array([p.lmp_x, p.lmp_y, p.lmp_z]) * DEG)


def path_mga(
    csm_gimbals: FloatArray, refsmmat_lm: FloatArray, docking_index: float
) -> tuple[FloatArray, FloatArray]:
    """CSM and LM MGA (deg), ``(k - 1, SAMPLES)`` each, along the single-axis maneuvers
    between consecutive attitudes ``csm_gimbals (k, 3)`` (radians; CSM platform = inertial),
    the LM docked nominally at ``docking_index`` (radians)."""
    b = sim.nav_base_attitudes(csm_gimbals, np.eye(3))
    d = sim.nominal_docking(docking_index)
    f = np.linspace(0.0, 1.0, SAMPLES)
    csm, lm = [], []
    for j in range(b.shape[0] - 1):
        rel = rotation_vector(b[j].T @ b[j + 1])  # the shortest rotation, as flown
        path = b[j] @ rotation_from_vector(f[:, None] * rel)
        csm.append(sim.gimbal_angles(path)[:, 1])
        lm.append(sim.gimbal_angles(d @ path @ refsmmat_lm.T)[:, 1])
    return np.array(csm) / DEG, np.array(lm) / DEG


def plan_for(p: Params) -> PlanView:
    """Plan from attitude 1 of ``p`` (raises ValueError when no plan exists, e.g. a start
    beyond the limit)."""
    mode, k = plan_mode(p)
    start = p.csm_gimbals_deg(1)[0] * DEG
    r_lm = lm_platform_estimate(p)
    plan = solver.plan_docked_maneuvers(
        start,
        attitudes=k,
        mode=mode,
        max_mga=MAX_MGA_DEG * DEG,
        docking_index=p.docking_index * DEG,
        refsmmat_csm=np.eye(3),
        refsmmat_lm=r_lm,
    )
    csm, lm = path_mga(plan.csm_gimbals, r_lm, p.docking_index * DEG)
    return PlanView(params=p, plan=plan, mga_csm_deg=csm, mga_lm_deg=lm)
