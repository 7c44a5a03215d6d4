"""Typed errors raised by the solver."""

from __future__ import annotations


class DegenerateGeometryError(ValueError):
    """The geometry leaves the document's formulas undefined (a 0/0 in a unit vector).

    Attributes
    ----------
    quantity : str
        Name of the offending quantity, for example ``"phi1"`` or ``"theta_z"``.
    value : float
        Its value in degrees (or the raw magnitude for a unit-vector norm).
    index : tuple of int
        Batch index of the first offending case; ``()`` for a single case.
    reason : int
        The :class:`solver.flags.Reason` flag for this failure.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> # Three readings at one attitude: no rotation, no eigen axis.
    >>> g = np.radians([[20.0, 10.0, 30.0]] * 3)
    >>> try:
    ...     solver.docked_torquing_angles(g, g + [np.pi, 0.0, 0.0])
    ... except solver.DegenerateGeometryError as e:
    ...     print(e.quantity, e.reason == solver.Reason.PHI1_DEGENERATE, isinstance(e, ValueError))
    phi1 True True
    """

    def __init__(
        self, message: str, *, quantity: str, value: float, index: tuple[int, ...], reason: int
    ) -> None:
        super().__init__(message)
        self.quantity = quantity
        self.value = value
        self.index = index
        self.reason = reason
