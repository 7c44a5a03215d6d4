""" "Export readings": the scenario's readings as the JSON that ``imu-solve docked`` reads.

A pure function of the view, written here whole (modes 1 and 2 and least squares alike):
the gimbal angles rounded to the 0.01 deg the DSKY shows, the REFSMMATs to 1e-9.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from solver import DEG

from ..scenario.docked import eigen_readings, refsmmat_option
from ..scenario.view import DockedView, FloatArray

CDU_READOUT_DEG = 0.01
"""What the DSKY shows of a gimbal angle (Noun 20, degrees to 0.01)."""


def _readout_deg(g: FloatArray) -> list[list[float]]:
    """Gimbal angles (radians) as the DSKY shows them: degrees, to 0.01."""
    step = CDU_READOUT_DEG * DEG
    shown = np.round(g / step) * step / DEG
    return [[round(float(v), 2) for v in row] for row in shown]


def _matrix(m: Any) -> list[list[float]]:
    return [[round(float(v), 9) for v in row] for row in np.asarray(m, dtype=np.float64)]


def export_document(view: DockedView) -> dict[str, object]:
    """The scenario's readings as the JSON that ``imu-solve docked`` reads: the selected
    method's (every attitude for least squares), its REFSMMAT option and the docking index
    (the conventional transfer's: without it, no comparison)."""
    p, r = view.params, view.readings
    csm, lm = (r.csm_gimbals, r.lm_gimbals) if view.lsq_selected else eigen_readings(p, r)
    option = refsmmat_option(p, r)
    index: float | None = p.docking_index * DEG
    if view.flown is not None:  # the readings' own REFSMMATs and index, not the sliders'
        problem = view.flown.problem
        option = {}
        if problem.refsmmat_csm is not None and problem.refsmmat_lm_desired is not None:
            option = {
                "refsmmat_csm": problem.refsmmat_csm,
                "refsmmat_lm_desired": problem.refsmmat_lm_desired,
            }
        index = view.flown.docking_index
    doc: dict[str, object] = {
        "mode": "lsq" if view.lsq_selected else view.mode,
        "csm_gimbals_deg": _readout_deg(csm),
        "lm_gimbals_deg": _readout_deg(lm),
    }
    if not view.lsq_selected and view.mode == 2:
        doc["x_axis_attitude"] = p.x_axis_attitude
    for key in ("refsmmat_csm", "refsmmat_lm_desired"):
        if key in option:
            doc[key] = _matrix(option[key])
    if index is not None:
        doc["docking_index_deg"] = round(index / DEG, 4) + 0.0
    return doc
