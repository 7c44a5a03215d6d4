"""The kernels' typed results, component-major: one frozen dataclass per kernel.

A kernel works on a chunk of m cases and returns one of these; :func:`solver._batch.run_chunked`
writes the chunks' fields into arrays of the whole batch, and the public functions build
their solutions from the fields.  Vectors are ``(3, m)``, matrices ``(3, 3, m)``, the rest
``(m,)``; a field another mode does not have is None.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ._batch import BoolArray, ChunkResult, FloatArray, IntArray


def _present(x: FloatArray | None, name: str) -> FloatArray:
    if x is None:
        raise ValueError(f"{name} is mode 1's only")
    return x


@dataclass(frozen=True)
class EigenChunk(ChunkResult):
    """The eigen vector method's answers (:func:`solver.eigen.kernel`), what every solution
    keeps.  Angles in radians."""

    torquing: FloatArray
    """(3, m): (theta_X, theta_Y, theta_Z), eqs 13-16."""
    phi1: FloatArray
    """(m,): eq 17, the CSM's rotation from attitude 1 to 2."""
    phi2: FloatArray | None
    """(m,): eq 17 from attitude 2 to 3; None in mode 2."""
    theta: FloatArray
    """(m,): eq 18, the CSM's angle between the eigen axes (mode 2: axis and X axis)."""
    reason: IntArray
    """(m,): the refusal bits (:class:`solver.policy.Reason`)."""
    flags: IntArray
    """(m,): the warning bits (:class:`solver.policy.Warn`)."""
    nonfinite: BoolArray
    """(m,): a reading was NaN or inf."""


@dataclass(frozen=True)
class EigenDetails(EigenChunk):
    """:class:`EigenChunk` and what the method computed on the way: both vehicles' eigen
    axes, the sines and cosines the refusals and the consistency warnings test, and A1."""

    cos_phi1: FloatArray
    cos_phi1_lm: FloatArray
    sin_phi1_csm: FloatArray
    sin_phi1: FloatArray
    """The smaller of the CSM's and the LM's sin phi1 (the refusal test)."""
    cos_phi2: FloatArray | None
    cos_phi2_lm: FloatArray | None
    sin_phi2_csm: FloatArray | None
    sin_phi2: FloatArray | None
    cos_theta: FloatArray
    cos_theta_lm: FloatArray
    sin_theta: FloatArray
    """The smaller of the two vehicles' sin theta (the refusal test)."""
    sin_theta_csm: FloatArray
    sin_theta_lm: FloatArray
    cos_z: FloatArray
    """cos theta_Z, the norm eq 13 divides by."""
    sin_mga_max: FloatArray
    """The largest |sin MGA| of a case's readings."""
    rv1_csm: FloatArray
    rv2_csm: FloatArray
    rv1_lm: FloatArray
    rv2_lm: FloatArray
    a1: FloatArray
    """(3, 3, m): A1, eq 12 and section 4."""

    def lean(self) -> EigenChunk:
        """The answers alone: a large batch copies no more out of each chunk."""
        return EigenChunk(**{f.name: getattr(self, f.name) for f in dataclasses.fields(EigenChunk)})

    def phi(self, j: int) -> FloatArray:
        """phi_j (j = 1 or 2), the CSM's."""
        return self.phi1 if j == 1 else _present(self.phi2, "phi2")

    def sin_phi(self, j: int) -> FloatArray:
        """The smaller of the two vehicles' sin phi_j."""
        return self.sin_phi1 if j == 1 else _present(self.sin_phi2, "sin_phi2")

    def cos_phi_lm(self, j: int) -> FloatArray:
        """cos phi_j of the LM's readings."""
        return self.cos_phi1_lm if j == 1 else _present(self.cos_phi2_lm, "cos_phi2_lm")


@dataclass(frozen=True)
class TransferChunk(ChunkResult):
    """The conventional transfer's answers (:func:`solver.transfer.kernel`).  Radians."""

    torquing: FloatArray
    """(3, m): (theta_X, theta_Y, theta_Z)."""
    a1: FloatArray
    """(3, 3, m): ``SMNB_CSM^T D^T SMNB_LM``, with the option's G in front."""
    cos_z: FloatArray
    sin_mga: FloatArray
    """(m,): the larger |sin MGA| of the two readings."""
    reason: IntArray
    flags: IntArray


@dataclass(frozen=True)
class StarsChunk(ChunkResult):
    """The two-star alignment's answers (:func:`solver.stars.kernel`).  Radians."""

    torquing: FloatArray
    """(3, m): (theta_X, theta_Y, theta_Z), 1972 eqs 12-15."""
    desired_in_present: FloatArray
    """(3, 3, m): eq 10, rows x_D, y_D, z_D."""
    angle_present: FloatArray
    """(m,): the sighted stars' separation."""
    angle_reference: FloatArray
    """(m,): the catalogued stars' separation."""
    sin_between: FloatArray
    """(m,): the smaller of the two pairs' sines (the refusal test)."""
    sin_present: FloatArray
    sin_reference: FloatArray
    cos_z: FloatArray
    reason: IntArray
    flags: IntArray


@dataclass(frozen=True)
class LeastSquaresChunk(ChunkResult):
    """Least squares' answers (:func:`solver.least_squares.kernel`) for k attitudes and
    ``o`` observations (k - 1 eigen axes, then the X axes).  Radians."""

    torquing: FloatArray
    """(3, m): (theta_X, theta_Y, theta_Z)."""
    cos_z: FloatArray
    cov: FloatArray
    """(3, 3, m): the torqued platform's error covariance per unit reading variance."""
    phi: FloatArray
    """(k - 1, m): each rotation's phi, the CSM's."""
    phi_lm: FloatArray
    """(k - 1, m): the LM's."""
    phi_disagree: BoolArray
    """(k - 1, m): the two vehicles' phi further apart than reading errors explain."""
    sin_phi: FloatArray
    """(k - 1, m): the smaller of the two vehicles' sin phi."""
    theta: FloatArray
    """(m,): the spread of the weighted observations."""
    sin_theta: FloatArray
    res_w: FloatArray
    """(m,): the weighted squared fit residual."""
    tol_w: FloatArray
    """(m,): what reading errors explain of it."""
    weights: FloatArray
    """(o, m): the observations' weights, summing to 1."""
    sin_mga_max: FloatArray
    info_ok: BoolArray
    """(m,): the information matrix could be inverted."""
    obs_csm: FloatArray | None
    """(o, 3, m) with ``details``: the CSM's observations (else None)."""
    obs_lm: FloatArray | None
    b: FloatArray | None
    """(3, 3, m) with ``details``: Wahba's B."""
    a: FloatArray | None
    """(3, 3, m) with ``details``: the fitted A."""


@dataclass(frozen=True)
class DockedJacobianChunk(ChunkResult):
    """The docked methods' predicted-error Jacobian (:mod:`solver.accuracy`), with the angles
    the refusals test, each of both vehicles: ``(2, m)``, the CSM's then the LM's."""

    jacobian: FloatArray
    """(3, 6k, m): the platform error's derivatives by the 6k readings."""
    gram: FloatArray
    """(3, 3, m): ``J J^T``."""
    phi1: FloatArray
    sin_phi1: FloatArray
    phi2: FloatArray | None
    """None in mode 2."""
    sin_phi2: FloatArray | None
    theta: FloatArray
    sin_theta: FloatArray
