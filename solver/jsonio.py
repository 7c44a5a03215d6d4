"""The JSON forms of the three problems, in degrees, read strictly and written exactly.

Readers turn a decoded JSON object into keyword arguments (radians) for the
solver, refusing unknown keys, wrong types, wrong shapes and non-finite
numbers with a message that names the key.  Writers turn a solution into the
documented output object.  The CLI and the explorer's "Export readings" both
go through here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .checks import attitude_numbers
from .echo import clip as clip
from .json_dispersion import DISPERSION_ATTITUDES as DISPERSION_ATTITUDES
from .json_dispersion import DISPERSION_KEYS as DISPERSION_KEYS
from .json_dispersion import DISPERSION_RANGES_DEG as DISPERSION_RANGES_DEG
from .json_dispersion import GAUSS_ARCSEC as GAUSS_ARCSEC
from .json_dispersion import MAX_THRESHOLD_ARCSEC as MAX_THRESHOLD_ARCSEC
from .json_dispersion import MAX_THRESHOLDS as MAX_THRESHOLDS
from .json_dispersion import MIN_THRESHOLD_ARCSEC as MIN_THRESHOLD_ARCSEC
from .json_dispersion import MISALIGNMENT_SIGMA_MAX_DEG as MISALIGNMENT_SIGMA_MAX_DEG
from .json_dispersion import read_dispersion as read_dispersion
from .json_output import PLAN_OUTPUT_KEYS as PLAN_OUTPUT_KEYS
from .json_output import docked_input as docked_input
from .json_output import docked_output as docked_output
from .json_output import lsq_output as lsq_output
from .json_output import plan_output as plan_output
from .json_output import stars_output as stars_output
from .json_output import torquing_output as torquing_output
from .json_output import transfer_output as transfer_output
from .json_values import MATRIX_FORM as MATRIX_FORM
from .json_values import MAX_DEPTH as MAX_DEPTH
from .json_values import RETIRED_KEYS as RETIRED_KEYS
from .json_values import GimbalOrder as GimbalOrder
from .json_values import (
    degrees_or,
    json_object,
    json_text,
    list_of_triples,
    scaled_down,
    triples,
)
from .json_values import gimbal_order as gimbal_order
from .json_values import loads as loads
from .json_values import nesting_depth as nesting_depth
from .json_values import numbers as numbers
from .least_squares import MAX_ATTITUDES, fewest_attitudes
from .planner import PlanMode
from .problems import (
    DockedProblem,
    LeastSquaresProblem,
    PlanProblem,
    StarProblem,
    TransferProblem,
)
from .units import DEG

FloatArray = npt.NDArray[np.float64]

DOCKED_KEYS = (
    "mode",
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "x_axis_attitude",
    "refsmmat_csm",
    "refsmmat_lm_desired",
    "gimbal_order",
    "docking_index_deg",
    "about",
)
LSQ_KEYS = (
    "mode",
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "x_axis_attitudes",
    "refsmmat_csm",
    "refsmmat_lm_desired",
    "gimbal_order",
    "docking_index_deg",
    "about",
)
"""The docked input with ``"mode": "lsq"`` (least squares over any number of attitudes)."""
PLAN_KEYS = (
    "csm_gimbals_deg",
    "attitudes",
    "mode",
    "max_mga_deg",
    "docking_index_deg",
    "refsmmat_csm",
    "refsmmat_lm",
    "about",
)
STARS_KEYS = ("stars_present", "stars_reference", "m_r_ds", "about")
TRANSFER_KEYS = (
    "csm_gimbals_deg",
    "lm_gimbals_deg",
    "docking_index_deg",
    "refsmmat_csm",
    "refsmmat_lm",
    "gimbal_order",
    "about",
)


@dataclass(frozen=True)
class InputOptions:
    """What an input says about its own form, apart from the solver's arguments.

    ``gimbal_order``: the order of every triple, in and out.  ``docking_index``:
    radians (the crew's reading, flown sign), or None when not given.
    """

    gimbal_order: GimbalOrder
    docking_index: float | None


def read_options(doc: dict[str, Any]) -> InputOptions:
    """The :class:`InputOptions` of a docked or transfer input already read by its reader."""
    return InputOptions(gimbal_order(doc), degrees_or(doc, "docking_index_deg", None))


def _refsmmat_pair(doc: dict[str, Any], a: str, b: str) -> dict[str, FloatArray]:
    if (a in doc) != (b in doc):
        raise ValueError(
            f"Expected `{a}` and `{b}` both or neither, got only `{a if a in doc else b}`"
        )
    if a not in doc:
        return {}
    return {a: numbers(a, doc[a], (3, 3), MATRIX_FORM), b: numbers(b, doc[b], (3, 3), MATRIX_FORM)}


def read_docked(doc: object) -> DockedProblem | LeastSquaresProblem:
    """The problem of the docked JSON form: the eigen vector method's (modes 1 and 2), or with
    ``"mode": "lsq"`` the least squares'.

    Parameters
    ----------
    doc : object
        A decoded JSON document (``json.loads`` of an ``imu-solve docked`` input): its angles
        in degrees, as :doc:`/cli` gives every key.

    Returns
    -------
    DockedProblem or LeastSquaresProblem
        The typed problem, angles in radians; ``solve()`` solves it.

    Raises
    ------
    ValueError
        A document that is not the docked form: the message names the JSON key, the expected
        form (in degrees) and what came, as ``imu-solve docked`` prints it.

    See Also
    --------
    solver.problems.DockedProblem : The problem it returns (modes 1 and 2).

    Examples
    --------
    >>> import json
    >>> from pathlib import Path
    >>> import numpy as np
    >>> from solver.jsonio import read_docked
    >>> case = read_docked(json.loads(Path("assets/examples/docked_mode1.json").read_text()))
    >>> print(type(case).__name__, case.mode, case.csm_gimbals.shape)
    DockedProblem 1 (3, 3)
    >>> print(np.degrees(case.solve().torquing).round(5))
    [-1.17821  2.28439 -0.74585]
    >>> lsq = read_docked(json.loads(Path("assets/examples/docked_lsq.json").read_text()))
    >>> print(type(lsq).__name__)
    LeastSquaresProblem
    """
    if isinstance(doc, dict) and doc.get("mode") == "lsq":
        return read_docked_lsq(doc)
    d = json_object(doc, DOCKED_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked")
    mode = d.get("mode", 1)
    if mode not in (1, 2) or isinstance(mode, bool) or not isinstance(mode, int):
        raise ValueError(f'Expected `mode` to be 1, 2 or "lsq", got {json_text(mode)}')
    k = 3 if mode == 1 else 2
    out: dict[str, Any] = {"mode": mode}
    order = gimbal_order(d)
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        form = f"a list of {k} attitudes [IGA, MGA, OGA] in degrees for mode {mode}"
        out[key.removesuffix("_deg")] = triples(d, key, (k, 3), form, order)
    out["docking_index"] = degrees_or(d, "docking_index_deg", None)
    if "x_axis_attitude" in d:
        xa = d["x_axis_attitude"]
        if mode != 2:
            raise ValueError("Expected `x_axis_attitude` only with mode 2, got it with mode 1")
        if xa not in (1, 2) or isinstance(xa, bool) or not isinstance(xa, int):
            raise ValueError(f"Expected `x_axis_attitude` to be 1 or 2, got {json_text(xa)}")
        out["x_axis_attitude"] = xa
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return DockedProblem(**out)


def read_docked_lsq(doc: object) -> LeastSquaresProblem:
    """The least-squares problem of the docked JSON form with ``"mode": "lsq"``: any k >= 3
    attitudes (k >= 2 with ``x_axis_attitudes``)."""
    d = json_object(doc, LSQ_KEYS, ("csm_gimbals_deg", "lm_gimbals_deg"), "docked least-squares")
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):  # before any is converted
        if isinstance(d[key], list) and len(d[key]) > MAX_ATTITUDES:
            raise ValueError(
                f"Expected at most {MAX_ATTITUDES} attitudes in `{key}` for mode lsq, "
                f"got {len(d[key])}"
            )
    out: dict[str, Any] = {}
    order = gimbal_order(d)
    for key in ("csm_gimbals_deg", "lm_gimbals_deg"):
        out[key.removesuffix("_deg")] = list_of_triples(d, key, "k >= 3 attitudes", order)
    out["docking_index"] = degrees_or(d, "docking_index_deg", None)
    k_csm, k_lm = len(out["csm_gimbals"]), len(out["lm_gimbals"])
    if k_csm != k_lm:
        raise ValueError(
            f"Expected `lm_gimbals_deg` to have as many attitudes as `csm_gimbals_deg` "
            f"({k_csm}), got {k_lm}"
        )
    if "x_axis_attitudes" in d:
        xa = d["x_axis_attitudes"]
        numbers_ = attitude_numbers(xa, k_csm) if isinstance(xa, list) else None
        if numbers_ is None:
            raise ValueError(
                f"Expected `x_axis_attitudes` to be a list of distinct attitude numbers 1 to "
                f"{k_csm}, got {json_text(xa)}"
            )
        out["x_axis_attitudes"] = numbers_
    need = fewest_attitudes(bool(out.get("x_axis_attitudes")))
    if k_csm < need:
        raise ValueError(
            f"Expected at least {need} attitudes in `csm_gimbals_deg` for mode lsq"
            f"{'' if need == 2 else ' (2 with x_axis_attitudes)'}, got {k_csm}"
        )
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm_desired"))
    return LeastSquaresProblem(**out)


LIBRARY_NAMES = {
    "csm_gimbals": "csm_gimbals_deg",
    "lm_gimbals": "lm_gimbals_deg",
    "csm_gimbals_start": "csm_gimbals_deg",
    "max_mga": "max_mga_deg",
    "docking_index": "docking_index_deg",
}
"""The library's argument names in its messages, and the JSON keys they came from: what
the JSON checks leave to the library (a plan beyond ``max_mga``, say) is reported in the
input's words.  Values the library quotes in radians are checked here first, in degrees."""


def in_json_words(message: str) -> str:
    """A library message with its argument names replaced by the JSON keys."""
    for name, key in LIBRARY_NAMES.items():
        message = message.replace(f"`{name}`", f"`{key}`")
    return message


def read_plan(doc: object) -> PlanProblem:
    """The :class:`solver.problems.PlanProblem` of the plan JSON form."""
    d = json_object(doc, PLAN_KEYS, ("csm_gimbals_deg",), "plan")
    out: dict[str, Any] = {
        "csm_gimbals_start": triples(
            d, "csm_gimbals_deg", (3,), "[IGA, MGA, OGA] in degrees", GimbalOrder.IGA_MGA_OGA
        )
    }
    mode = d.get("mode", 1)
    if mode not in (1, 2, "lsq") or isinstance(mode, bool) or isinstance(mode, float):
        raise ValueError(f'Expected `mode` to be 1, 2 or "lsq", got {json_text(mode)}')
    out["mode"] = PlanMode.parse(mode)
    if "attitudes" in d:
        k = d["attitudes"]
        if isinstance(k, bool) or not isinstance(k, int):
            raise ValueError(
                f"Expected `attitudes` to be a whole number of attitudes, got {json_text(k)}"
            )
        out["attitudes"] = k
    for key, name in (("max_mga_deg", "max_mga"), ("docking_index_deg", "docking_index")):
        if key in d:
            out[name] = degrees_or(d, key, None)
    if "max_mga_deg" in d and not 0.0 < out["max_mga"] < 90.0 * DEG:  # in degrees, here
        raise ValueError(
            f"Expected `max_mga_deg` to be an angle in (0, 90) degrees, got "
            f"{json_text(d['max_mga_deg'])}"
        )
    for key in ("refsmmat_csm", "refsmmat_lm"):
        if key in d:
            out[key] = numbers(key, d[key], (3, 3), MATRIX_FORM)
    return PlanProblem(**out)


def read_stars(doc: object) -> StarProblem:
    """The :class:`solver.problems.StarProblem` of the stars JSON form."""
    d = json_object(doc, STARS_KEYS, STARS_KEYS[:3], "stars")
    form = "two star vectors as a list of 2 lists of 3 numbers"
    return StarProblem(
        stars_present=scaled_down(numbers("stars_present", d["stars_present"], (2, 3), form)),
        stars_reference=scaled_down(numbers("stars_reference", d["stars_reference"], (2, 3), form)),
        m_r_ds=numbers("m_r_ds", d["m_r_ds"], (3, 3), MATRIX_FORM),
    )


def read_transfer(doc: object) -> TransferProblem:
    """The :class:`solver.problems.TransferProblem` of the transfer JSON form (with the LM's
    readings when given: :func:`read_transfer_lm`)."""
    d = json_object(doc, TRANSFER_KEYS, ("csm_gimbals_deg",), "transfer")
    order = gimbal_order(d)
    form = "[IGA, MGA, OGA] in degrees"
    out: dict[str, Any] = {
        "csm_gimbals": triples(d, "csm_gimbals_deg", (3,), form, order),
        "docking_index": degrees_or(d, "docking_index_deg", 0.0),
        "lm_gimbals": read_transfer_lm(d),
    }
    out.update(_refsmmat_pair(d, "refsmmat_csm", "refsmmat_lm"))
    return TransferProblem(**out)


def read_transfer_lm(doc: object) -> FloatArray | None:
    """The transfer input's optional ``lm_gimbals_deg`` as (IGA, MGA, OGA) radians, or None."""
    d = json_object(doc, TRANSFER_KEYS, ("csm_gimbals_deg",), "transfer")
    if "lm_gimbals_deg" not in d:
        return None
    return triples(d, "lm_gimbals_deg", (3,), "[IGA, MGA, OGA] in degrees", gimbal_order(d))
