"""The one enum of the docked methods: what a plan is for (:func:`solver.plan_docked_maneuvers`,
where it is also named ``PlanMode``) and what a dispersion study runs
(:class:`solver.DispersionProblem`)."""

from __future__ import annotations

import enum

import numpy as np

from .echo import shown


class Method(enum.Enum):
    """A docked alignment method.

    Attributes
    ----------
    MODE1 : Method
        The eigen vector method, mode 1 (three attitudes), value ``"mode1"``; also
        ``MODE_1``, and ``Method(1)``.
    MODE2 : Method
        The eigen vector method, mode 2 (two attitudes and the docked X axis), ``"mode2"``;
        also ``MODE_2``, and ``Method(2)``.
    LSQ : Method
        Least squares over the attitudes (:func:`solver.docked_least_squares`), ``"lsq"``.
    CONVENTIONAL : Method
        The conventional transfer from attitude 1, nominal docking and the read index
        assumed, ``"conventional"`` (a dispersion study's, not a plan's).
    MODE_1 : Method
        The planner's name of ``MODE1`` (an alias: the same member).
    MODE_2 : Method
        The planner's name of ``MODE2`` (an alias: the same member).

    Examples
    --------
    >>> from solver import Method, PlanMode
    >>> Method("lsq"), Method.MODE2.fits(2), Method.MODE2.fits(3)
    (<Method.LSQ: 'lsq'>, True, False)
    >>> PlanMode is Method, Method(1) is Method.MODE_1 is Method.MODE1
    (True, True)
    >>> [m.code for m in Method.plan_modes()]
    [1, 2, 'lsq']
    """

    MODE1 = "mode1"
    """The eigen vector method, mode 1 (three attitudes)."""
    MODE2 = "mode2"
    """The eigen vector method, mode 2 (two attitudes and the docked X axis)."""
    LSQ = "lsq"
    """Least squares over the attitudes (:func:`solver.docked_least_squares`)."""
    CONVENTIONAL = "conventional"
    """The conventional transfer from attitude 1, nominal docking and the read index assumed."""
    MODE_1 = "mode1"
    """The planner's name of :attr:`MODE1` (an alias: the same member)."""
    MODE_2 = "mode2"
    """The planner's name of :attr:`MODE2` (an alias: the same member)."""

    @classmethod
    def _missing_(cls, value: object) -> Method | None:
        # The planner's numbers: Method(1) is mode 1, Method(2) mode 2 (not 1.0 or True).
        if isinstance(value, int | np.integer) and not isinstance(value, bool):
            return {1: cls.MODE1, 2: cls.MODE2}.get(int(value))
        return None

    @property
    def code(self) -> int | str:
        """1, 2 or ``"lsq"``: the mode as the plan's JSON and the eigen kernels number it
        (``"conventional"`` for the conventional transfer)."""
        return {Method.MODE1: 1, Method.MODE2: 2}.get(self, self.value)

    @property
    def mode(self) -> int:
        """The eigen vector method's mode, 1 or 2 (the kernels' ``mode``)."""
        if self is Method.MODE1:
            return 1
        if self is Method.MODE2:
            return 2
        raise ValueError(f"{self} is not a mode of the eigen vector method")

    @classmethod
    def plan_modes(cls) -> tuple[Method, ...]:
        """The methods a plan can be for: mode 1, mode 2 and least squares."""
        return (cls.MODE1, cls.MODE2, cls.LSQ)

    @classmethod
    def parse(cls, value: object) -> Method:
        """The plan mode ``value`` names: a Method of :meth:`plan_modes`, 1, 2 or ``"lsq"``."""
        if isinstance(value, cls) and value in cls.plan_modes():
            return value
        if isinstance(value, int | np.integer) and not isinstance(value, bool):
            key: object = int(value)  # 1 and 2, not 1.0 or True
        elif isinstance(value, str):
            key = value
        else:
            key = None
        for m in cls.plan_modes():
            if type(key) is type(m.code) and key == m.code:
                return m
        raise ValueError(f'Expected `mode` to be 1, 2, "lsq" or a PlanMode, got {shown(value)}')

    def fits(self, attitudes: int) -> bool:
        """Whether the method runs on this many attitudes (least squares on two uses the
        docked X axis at ``x_axis_attitude``, as mode 2 does)."""
        if self is Method.MODE1:
            return attitudes == 3
        if self is Method.MODE2:
            return attitudes == 2
        if self is Method.LSQ:
            return 2 <= attitudes <= 6
        return attitudes >= 1


PlanMode = Method
"""The planner's name of :class:`Method` (one enum: ``PlanMode.MODE_1 is Method.MODE1``)."""

__test__ = {
    "PlanMode": """The planner's old forms name the same members:

    >>> import solver
    >>> solver.PlanMode(1), solver.PlanMode("lsq"), solver.PlanMode.parse(2)
    (<Method.MODE1: 'mode1'>, <Method.LSQ: 'lsq'>, <Method.MODE2: 'mode2'>)
    >>> solver.PlanMode.MODE_1 is solver.Method.MODE1
    True
    """
}
"""Doctests of the name ``PlanMode``, found as the other examples are (``doctest``'s
``__test__``)."""
