"""The "Dispersion of this plan" button's study: what it runs (no viser here).

After "Plan maneuvers", the tab can run :func:`solver.dispersion` on the planned attitudes:
:data:`CASES` simulated alignments, each drawing what the plan does not control (the
navigation-base misalignment, the LM platform before torquing, the readings' noise, tunnel
flex, the docking index's reading).  The scenario gives the reading noise, the tunnel flex
(as its 1-sigma) and the docking index; the rest are ``imu-solve dispersion``'s defaults, so
:func:`cli_document` run through the CLI with ``--cases 100000`` prints the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import solver
from solver import ARCSEC, DEG, Dispersion, DispersionProblem

from .params import Noise, Params
from .plan import PlanView

CASES = 100_000
"""Cases per study: about a second on two cores, and P(> 60 arcsec) to within about
+-0.05 percentage points at 0.5 % (its 95 % interval)."""
SEED = 1969
"""The study's seed (the CLI's default): the same plan gives the same numbers."""
THRESHOLD_ARCSEC = 60.0
"""The residual whose chance the table gives (one of the study's default thresholds)."""


def problem_for(view: PlanView, p: Params) -> DispersionProblem:
    """The study of the plan ``view`` under scenario ``p``'s reading noise, tunnel flex (its
    1-sigma) and docking index; the planner's mode 2 reads the X axis at attitude 1."""
    noise: float | str
    if p.noise is Noise.CDU:
        noise = "cdu"
    else:
        noise = p.sigma * ARCSEC if p.noise is Noise.GAUSSIAN else 0.0
    return DispersionProblem(
        view.plan.csm_gimbals,
        noise=noise,
        flex_sigma=p.flex * DEG,
        docking_index=p.docking_index * DEG,
    )


def cli_document(problem: DispersionProblem) -> dict[str, Any]:
    """``imu-solve dispersion``'s input for ``problem`` (degrees; only what is not a default)."""
    doc: dict[str, Any] = {
        "csm_gimbals_deg": [[round(float(v) / DEG, 9) for v in g] for g in problem.csm_gimbals]
    }
    if problem.noise != "cdu":
        doc["noise"] = {"gauss_arcsec": round(float(problem.noise) / ARCSEC, 9)}
    if problem.flex_sigma:
        doc["flex_sigma_deg"] = round(problem.flex_sigma / DEG, 9)
    if problem.docking_index:
        doc["docking_index_deg"] = round(problem.docking_index / DEG, 9)
    return doc


def run(
    view: PlanView, p: Params, progress: Callable[[int, int], None] | None = None
) -> Dispersion:
    """The study of the plan ``view`` under scenario ``p`` (:func:`problem_for`), its
    ``progress(done, total)`` told between blocks (it may raise to stop the study)."""
    return solver.dispersion(problem_for(view, p), cases=CASES, seed=SEED, progress=progress)
