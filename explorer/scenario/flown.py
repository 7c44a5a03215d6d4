"""Readings as measured: the crews' (``explorer/data/flown/``) and any opened in the page.

Each is read as ``imu-solve`` reads it (:mod:`solver.jsonio`), once.  No simulation, so
no ground truth.  Gimbals ``(k, 3)`` radians, (IGA, MGA, OGA); indices radians.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

import solver
from solver import DEG
from solver.jsonio import gimbal_order, read_docked, read_transfer
from solver.problems import DockedProblem, LeastSquaresProblem

from . import data

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class FlownCase:
    """Readings shown as measured: a crew's (``explorer/data/flown/apollo16_095.json``) or any
    ``imu-solve docked`` input opened in the page.  Compared by identity: these readings.
    Gimbals ``(k, 3)`` radians, (IGA, MGA, OGA); index radians (None: not given)."""

    mission: str
    get: tuple[str, ...]
    source: str
    mode: int
    x_axis_attitude: int
    csm_gimbals: FloatArray
    lm_gimbals: FloatArray
    docking_index: float | None
    problem: DockedProblem | LeastSquaresProblem
    file: str | None = None
    """The file the readings were opened from (None: the crew's, built in)."""

    @property
    def lsq(self) -> bool:
        return isinstance(self.problem, LeastSquaresProblem)

    @property
    def refsmmat(self) -> FloatArray:
        """The CSM platform's REFSMMAT: the inertial frame unless the readings give one."""
        given = self.problem.refsmmat_csm
        return np.eye(3) if given is None else np.asarray(given, dtype=np.float64)

    @property
    def desired(self) -> FloatArray:
        """Where the LM platform is to go: the readings' desired REFSMMAT, else the CSM's."""
        given = self.problem.refsmmat_lm_desired
        return self.refsmmat if given is None else np.asarray(given, dtype=np.float64)


def flown_case(
    problem: DockedProblem | LeastSquaresProblem,
    about: dict[str, Any] | None = None,
    file: str | None = None,
) -> FlownCase:
    """The :class:`FlownCase` of a docked problem as ``solver.jsonio`` read it."""
    about = about or {}
    get = about.get("get", ())
    index = problem.docking_index
    return FlownCase(
        mission=str(about.get("mission", file or "readings")),
        get=tuple(get) if isinstance(get, list) else ((str(get),) if get else ()),
        source=str(about.get("source", "")),
        mode=1 if isinstance(problem, LeastSquaresProblem) else problem.mode,
        x_axis_attitude=1 if isinstance(problem, LeastSquaresProblem) else problem.x_axis_attitude,
        csm_gimbals=np.asarray(problem.csm_gimbals, dtype=np.float64),
        lm_gimbals=np.asarray(problem.lm_gimbals, dtype=np.float64),
        docking_index=None if index is None else float(index),
        problem=problem,
        file=file,
    )


FLOWN_FILE = "apollo16_095.json"
READ_UP_FILE = "apollo13_058.json"


def load_flown(name: str = FLOWN_FILE) -> FlownCase:
    """Apollo 16's two pairs of readings (095:23:24 and 096:02:20 GET), as ``imu-solve`` reads
    them (``solver.jsonio``, Noun 20 order)."""
    doc = data.flown_document(name)
    problem = read_docked(doc)
    assert isinstance(problem, DockedProblem), "the flown case is for the eigen vector method"
    assert problem.docking_index is not None, "the flown case gives the docking index read"
    return flown_case(problem, doc["about"])


@dataclass(frozen=True)
class ReadUp:
    """A coarse alignment as flown (``explorer/data/flown/apollo13_058.json``): the CSM
    gimbals the crew read, the docking index, the LM gimbals the ground read up for the LM,
    and the LM gimbals the conventional transfer computes from the same CSM angles (common
    REFSMMAT).  Gimbals (IGA, MGA, OGA) radians; index radians."""

    mission: str
    get: str
    source: str
    csm_gimbals: FloatArray
    lm_read_up: FloatArray
    docking_index: float
    lm_transfer: FloatArray


def load_read_up(name: str = READ_UP_FILE) -> ReadUp:
    """The flown coarse alignment in ``name``, read as ``imu-solve transfer`` reads it."""
    doc = data.flown_document(name)
    problem = read_transfer(doc)
    about = doc["about"]
    lm = np.asarray(about["lm_entered_n20"], dtype=np.float64)
    csm = np.asarray(problem.csm_gimbals, dtype=np.float64)
    index = float(problem.docking_index)
    return ReadUp(
        mission=str(about["mission"]),
        get=str(about["get"]),
        source=str(about["source"]),
        csm_gimbals=csm,
        lm_read_up=gimbal_order(doc).to_library(lm) * DEG,
        docking_index=index,
        lm_transfer=solver.transfer_lm_gimbals(csm, docking_index=index),
    )
