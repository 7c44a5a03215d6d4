"""The predicted 1-sigma platform error (:class:`PredictedError`) from a Jacobian, shared by
the docked and the two-star predictions of :mod:`solver.accuracy`, and the refusal of a
geometry the solver would refuse (there is no solution to predict the error of)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .checks import (
    first_index,
    index_text,
)
from .policy import DEGENERATE_SIN, DegenerateGeometryError, Reason
from .units import DEG

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class PredictedError:
    """1-sigma platform error after torquing, radians; batch shape ``(...)``.

    Attributes
    ----------
    total : (...)
        RMS of the error angle, ``sqrt(trace(covariance))``.
    per_axis : (..., 3)
        About the desired platform's X, Y and Z axes.
    covariance : (..., 3, 3)
        Of the small error rotation vector.
    jacobian : (..., 3, P)
        Error rotation per radian of each input error: for the docked method
        the CSM readings then the LM readings, attitude by attitude, (IGA,
        MGA, OGA) within each; for the stars, star 1 then star 2, two
        directions across each line of sight.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> stars = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    >>> pred = solver.predicted_star_error(stars, stars, np.eye(3), sigma=10 * solver.ARCSEC)
    >>> pred.per_axis.shape, pred.covariance.shape, pred.jacobian.shape
    ((3,), (3, 3), (3, 4))
    >>> bool(np.isclose(pred.total, np.sqrt(np.trace(pred.covariance))))
    True
    """

    total: FloatArray
    per_axis: FloatArray
    covariance: FloatArray
    jacobian: FloatArray


def refuse_degenerate(
    checks: list[tuple[str, Reason, FloatArray, FloatArray]],
    sources: tuple[str, str] = ("CSM readings", "LM readings"),
) -> None:
    """Raise DegenerateGeometryError where the solver would refuse the case for a 0/0 in a
    unit vector (sin < 1e-3, CSM or LM): the prediction is of a solution that does not exist.

    Each entry's arrays have the two sources (vehicles, or sighted and catalogued stars)
    first.
    """
    for quantity, reason, sine, angle in checks:
        with np.errstate(invalid="ignore"):
            bad = ~(sine.min(axis=0) >= DEGENERATE_SIN)
        if bad.any():
            idx = first_index(bad)
            pair = [float(x[idx]) for x in sine]
            vehicle = int(np.argmin(pair))
            value = float(angle[vehicle][idx]) / DEG
            raise DegenerateGeometryError(
                f"{quantity} = {value:.4f} deg (sin {quantity} = "
                f"{pair[vehicle]:.2e} < {DEGENERATE_SIN:g}, "
                f"{sources[vehicle]}): the solver refuses this geometry, so "
                f"there is no solution to predict the error of{index_text(idx)}",
                quantity=quantity,
                value=value,
                index=idx,
                reason=int(reason),
            )


def predicted_of(jac: FloatArray, cov: FloatArray, sigma: float) -> PredictedError:
    """From the Jacobian ``(..., 3, P)`` and ``J J^T`` ``(..., 3, 3)``."""
    cov = sigma**2 * cov
    diag = np.diagonal(cov, axis1=-2, axis2=-1)
    return PredictedError(
        total=np.sqrt(diag.sum(-1))[()],
        per_axis=np.sqrt(diag),
        covariance=cov,
        jacobian=jac,
    )


def gram(jac: FloatArray) -> FloatArray:
    """``J J^T`` ``(3, 3, n)`` of component-major Jacobians ``(3, P, n)``."""
    out = np.empty((3, 3, jac.shape[-1]))
    for i in range(3):
        for j in range(i, 3):
            out[i, j] = out[j, i] = np.einsum("qn,qn->n", jac[i], jac[j])
    return out
