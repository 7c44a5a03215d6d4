"""How a solution shows itself: ``print(sol)`` is the display ``imu-solve`` prints for the
same case, and a notebook (``_repr_html_``) shows the RTCC's table of the torquing angles
with the rest of that display beneath it.

The displays are :mod:`solver.cli_display`'s own (their one home), and the solution classes live
layers below the CLI (``tests/test_layers.py``), so they cannot import it: this module, the
top layer, gives them ``__str__`` and ``_repr_html_`` when it is imported, which the
package's ``__init__`` does (``import solver`` runs it before any of its modules is used).
A batch of solutions is not one display, and shows its shape and fields instead.
"""

from __future__ import annotations

import dataclasses
import html as _html
from typing import Any

import numpy as np

from .dispersion import Dispersion
from .eigen import DockedSolution
from .least_squares import LeastSquaresSolution
from .planner import ManeuverPlan
from .stars import StarSolution
from .transfer import TransferSolution

SHOWN = (
    DockedSolution,
    LeastSquaresSolution,
    StarSolution,
    TransferSolution,
    ManeuverPlan,
    Dispersion,
)
"""The classes that show themselves so."""


def _batch_text(sol: Any) -> str:
    shape = np.shape(sol.torquing)[:-1]
    fields = ", ".join(f.name for f in dataclasses.fields(sol))
    return f"{type(sol).__name__}: a batch of shape {shape} (fields: {fields})"


def text(sol: Any) -> str:
    """The ``imu-solve`` display of a single-case solution (a batch: a one-line summary).

    Parameters
    ----------
    sol : DockedSolution, LeastSquaresSolution, StarSolution, TransferSolution, ManeuverPlan or Dispersion
        A solution of one case, or a dispersion study.

    Returns
    -------
    str
        The lines ``imu-solve`` prints for it (degrees), without the predicted error, which
        needs the readings.

    Raises
    ------
    TypeError
        ``sol`` is none of the solutions.

    See Also
    --------
    html : The same in a notebook.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> csm = np.radians([20.0, 10.0, 30.0])
    >>> print(solver.transfer_torquing_angles(csm, solver.transfer_lm_gimbals(csm)))
    LM IMU TORQUING ANGLES  DOCKED  CONVENTIONAL TRANSFER
      GYRO          TORQUING ANGLE (DEG)
      X   OT          +0.00000
      Y   IN          +0.00000
      Z   MI          +0.00000
      TORQUE ORDER Y (IN), Z (MI), X (OT)
      WARNINGS   NONE
    """
    from . import cli_display as show  # only when a solution is shown

    if isinstance(sol, ManeuverPlan):
        return show.show_plan(sol)
    if isinstance(sol, Dispersion):
        from .dispersion_display import show_dispersion

        return show_dispersion(sol)
    if not isinstance(sol, DockedSolution | LeastSquaresSolution | StarSolution | TransferSolution):
        raise TypeError(f"Expected a solution of solver, got {type(sol).__name__}")
    if np.ndim(sol.torquing) != 1:
        return _batch_text(sol)
    if isinstance(sol, DockedSolution):
        return show.show_docked(sol)
    if isinstance(sol, LeastSquaresSolution):
        return show.show_docked_lsq(sol)
    if isinstance(sol, StarSolution):
        return show.show_stars(sol)
    return show.show_torquing(sol)


def html(sol: Any) -> str:
    """The notebook's view of a solution: the display's title as the caption of the RTCC's
    table of gyro torquing angles, then the rest of the display as it prints.

    Parameters
    ----------
    sol : DockedSolution, LeastSquaresSolution, StarSolution, TransferSolution or ManeuverPlan
        A solution of one case (a batch shows its one-line summary).

    Returns
    -------
    str
        HTML, every text escaped.

    Raises
    ------
    TypeError
        ``sol`` is none of the solutions.

    See Also
    --------
    text : The display itself.

    Examples
    --------
    >>> import numpy as np
    >>> import solver
    >>> csm = np.radians([20.0, 10.0, 30.0])
    >>> page = solver.transfer_torquing_angles(csm, solver.transfer_lm_gimbals(csm))._repr_html_()
    >>> page.count("<tr>"), "<caption>LM IMU TORQUING ANGLES" in page
    (4, True)
    """
    lines = text(sol).splitlines()
    esc = _html.escape
    rows = [i for i, line in enumerate(lines) if line.strip()[:2] in ("X ", "Y ", "Z ")]
    if not rows or "TORQUING ANGLE" not in "".join(lines[:2]):
        return f'<pre class="imu-alignment">{esc(chr(10).join(lines))}</pre>'
    body = "".join(
        "<tr>"
        + "".join(
            f"<td>{esc(c)}</td>"
            for c in (
                " ".join(lines[i].split()[:2]),
                lines[i].split()[2],
            )
        )
        + "</tr>"
        for i in rows
    )
    rest = [line for i, line in enumerate(lines[1:], 1) if i not in rows and "GYRO" not in line]
    return (
        '<div class="imu-alignment"><table style="font-family: monospace">'
        f"<caption>{esc(lines[0])}</caption>"
        "<tr><th>GYRO</th><th>TORQUING ANGLE (DEG)</th></tr>"
        f"{body}</table>"
        f"<pre>{esc(chr(10).join(rest))}</pre></div>"
    )


def _str(self: Any) -> str:
    """The display ``imu-solve`` prints for this case (:func:`solver.display.text`)."""
    return text(self)


def _repr_html_(self: Any) -> str:
    """A notebook's view: the RTCC's table (:func:`solver.display.html`)."""
    return html(self)


for _cls in SHOWN:
    setattr(_cls, "__str__", _str)  # noqa: B010  (a method given to a class defined below)
    setattr(_cls, "_repr_html_", _repr_html_)  # noqa: B010
