"""The ``imu-solve`` commands that solve one case: ``docked``, ``stars``, ``transfer`` and
``plan``, each from its decoded JSON input to its output object and display."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

from .cli_base import CliError
from .cli_display import show_docked, show_docked_lsq, show_plan, show_stars, show_transfer
from .cli_signals import EXIT_DEGENERATE, EXIT_INPUT
from .errors import DegenerateGeometryError
from .jsonio import (
    docked_output,
    in_json_words,
    lsq_output,
    plan_output,
    read_docked,
    read_options,
    read_plan,
    read_stars,
    read_transfer,
    stars_output,
    torquing_output,
    transfer_output,
)
from .problems import Comparison, DockedProblem, LeastSquaresProblem, compare_conventional
from .units import ARCSEC, DEG


def _conventional_output(comparison: Comparison) -> dict[str, Any]:
    """The ``conventional`` object of the docked output: the comparison the explorer shows."""
    return {
        "torquing_deg": torquing_output(comparison.conventional.torquing),
        "difference_arcsec": comparison.difference / ARCSEC,
        "warnings": list(comparison.conventional.warnings),
    }


def _comparison(
    problem: DockedProblem | LeastSquaresProblem, torquing: Any, out: dict[str, Any]
) -> Comparison | None:
    """The conventional transfer from attitude 1's pair beside the eigen solution, when the
    input gave the docking index (added to ``out`` as ``conventional``)."""
    if problem.docking_index is None:
        return None
    comparison = compare_conventional(problem, torquing, problem.docking_index)
    out["conventional"] = _conventional_output(comparison)
    return comparison


def docked(doc: Any) -> tuple[dict[str, Any], str]:
    """``imu-solve docked``."""
    problem = read_docked(doc)
    index = problem.docking_index
    index_deg = None if index is None else index / DEG
    if isinstance(problem, LeastSquaresProblem):
        lsq = problem.solve()
        out = lsq_output(lsq)
        comparison = _comparison(problem, lsq.torquing, out)
        return out, show_docked_lsq(lsq, index_deg, comparison)
    sol = problem.solve()
    out = docked_output(sol)
    comparison = _comparison(problem, sol.torquing, out)
    predicted_arcsec = float(problem.predicted().total) / ARCSEC
    return out, show_docked(sol, predicted_arcsec, index_deg, comparison)


def stars(doc: Any) -> tuple[dict[str, Any], str]:
    """``imu-solve stars``."""
    sol = read_stars(doc).solve()
    return stars_output(sol), show_stars(sol)


def transfer(doc: Any) -> tuple[dict[str, Any], str]:
    """``imu-solve transfer``: the LM's predicted gimbal angles, and the torquing angles to
    them when the LM's readings are given."""
    problem = read_transfer(doc)
    order = read_options(doc).gimbal_order
    # The LM platform goes to the one the predicted angles assume: refsmmat_lm (or common).
    sol = None if problem.lm_gimbals is None else problem.solve()
    predicted = problem.lm_gimbals_predicted()
    out = transfer_output(predicted, None if sol is None else sol.torquing, order)
    if sol is not None:
        out["warnings"] = list(sol.warnings)
    return out, show_transfer(predicted, problem.docking_index / DEG, order, sol)


def plan(doc: Any) -> tuple[dict[str, Any], str]:
    """``imu-solve plan``."""
    maneuvers = read_plan(doc).solve()
    return plan_output(maneuvers), show_plan(maneuvers)


Command = Callable[[Any], tuple[dict[str, Any], str]]

COMMANDS: dict[str, tuple[Command, str]] = {
    "docked": (
        docked,
        "LM torquing angles from docked CSM and LM readings (1969 eigen vector method)",
    ),
    "stars": (stars, "torquing angles from two star sightings (1972 Shuttle fine alignment)"),
    "transfer": (transfer, "LM gimbal angles predicted from CSM gimbal angles (nominal docking)"),
    "plan": (
        plan,
        "the docked attitudes to fly for the smallest predicted error, |MGA| within a limit",
    ),
}
"""Each solving command: its function and its one-line help."""

TOO_LARGE = "the input's numbers are too large to compute with: the result is not finite"


def solve(command: str, doc: Any) -> tuple[dict[str, Any], str]:
    """The output object and display of ``command`` (``"docked"``, ...) on the decoded
    input ``doc``; raises CliError with the message ``imu-solve`` prints."""
    try:
        out, text = COMMANDS[command][0](doc)
    except DegenerateGeometryError as exc:
        raise CliError(f"degenerate geometry: {exc}", EXIT_DEGENERATE) from None
    except OverflowError:
        raise CliError(TOO_LARGE, EXIT_INPUT) from None
    except ValueError as exc:
        raise CliError(in_json_words(str(exc)), EXIT_INPUT) from None
    try:  # a number that overflowed on the way must not print as NaN or Infinity
        json.dumps(out, allow_nan=False)
    except ValueError:
        raise CliError(TOO_LARGE, EXIT_INPUT) from None
    return out, text
