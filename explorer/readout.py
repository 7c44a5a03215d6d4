"""The "Torquing angles" readout and the two-star readout, as markdown.

The numbers are formatted here and nowhere else, so that the browser test and
the headless tests can parse exactly what a student sees.
"""

from __future__ import annotations

import html

import numpy as np
import numpy.typing as npt

from solver import ARCSEC, DEG
from solver.accuracy import PredictedError
from solver.jsonio import docked_input

from .model import DockedView, StarView, eigen_readings, refsmmat_option

FloatArray = npt.NDArray[np.float64]


def _deg(x: float) -> str:
    return f"{round(float(x) / DEG, 4) + 0.0:+.4f}"


def _row(name: str, t: FloatArray | None, residual: float | None, marker: str = "") -> str:
    if t is None:
        return f"| {marker}{name} | — | — | — | — |"
    res = "—" if residual is None else f"{residual:.1f}"
    return f"| {marker}{name} | {_deg(t[0])} | {_deg(t[1])} | {_deg(t[2])} | {res} |"


ECHO_CHARS = 40
"""How much of a client's value the readout echoes back."""


def clip(value: object, limit: int = ECHO_CHARS) -> str:
    """A client's value as the readout may echo it: at most ``limit`` characters.

    A string is quoted, its control (non-printable) characters escaped as in
    ``repr``, and cut to a prefix with an ellipsis and its length: a 10 MB
    string sent to a dropdown makes a one-line note, not a 10 MB readout.
    Anything else is shown by its ``repr``, cut the same way.
    """
    if isinstance(value, str):
        text, total = value[: limit + 1], len(value)
    else:
        try:
            text = repr(value)
        except Exception:  # e.g. an int too long to print
            text = f"<{type(value).__name__}>"
        total = len(text)
    out: list[str] = []
    used = 0
    cut = total > limit
    for ch in text[:limit]:
        shown = ch if ch.isprintable() else repr(ch)[1:-1]
        if used + len(shown) > limit:
            cut = True
            break
        out.append(shown)
        used += len(shown)
    body = "".join(out) + ("…" if cut else "")
    if not isinstance(value, str):
        return body
    return f"'{body}'" + (f" ({total} characters)" if cut else "")


def _escape(text: str) -> str:
    return html.escape(text, quote=False)


def predicted_line(predicted: PredictedError | None, noise_label: str) -> str:
    """One line for the predicted 1-sigma platform error of the eigen vector solution."""
    if predicted is None:
        return "Predicted 1-sigma error: computing ..."
    t = float(predicted.total) / ARCSEC
    x, y, z = (float(v) / ARCSEC for v in predicted.per_axis)
    return (
        f"Predicted 1-sigma error ({noise_label}): **{t:.1f} arcsec** "
        f"(about X {x:.1f}, Y {y:.1f}, Z {z:.1f})"
    )


def docked_markdown(
    view: DockedView,
    *,
    after_torque: float | None = None,
    notes: tuple[str, ...] = (),
    predicted: str | None = None,
) -> str:
    """The readout of a docked scenario; ``predicted`` is the predicted-error line."""
    eigen_name = f"Eigen vector, mode {view.mode}"
    sel = view.selected
    eig_t = None if view.eigen is None else view.eigen.torquing
    conv_t = None if view.conventional is None else view.conventional.torquing
    lines = [
        "**Torquing angles** (deg; torque Y, then Z, then X)",
        "",
        "| method | X (OT) | Y (IN) | Z (MI) | residual (arcsec) |",
        "|:--|--:|--:|--:|--:|",
        _row(eigen_name, eig_t, view.residual_eigen, "▶ " if sel == "eigen" else ""),
        _row(
            "Conventional",
            conv_t,
            view.residual_conventional,
            "▶ " if sel == "conventional" else "",
        ),
        _row("True", view.truth, None),
        "",
    ]
    if view.eigen is not None:
        e = view.eigen
        phi2 = "—" if e.phi2 is None else f"{float(e.phi2) / DEG:.3f}"
        lines.append(
            f"phi1 = {float(e.phi1) / DEG:.3f}, phi2 = {phi2}, theta = {float(e.theta) / DEG:.3f} deg"
        )
    if view.eigen is not None and predicted is not None:
        lines.append("")
        lines.append(predicted)
    if view.eigen_error:
        lines.append(f"**Eigen vector method refused:** {_escape(view.eigen_error)}")
    if view.conventional_error:
        lines.append(f"**Conventional method refused:** {_escape(view.conventional_error)}")
    if after_torque is not None:
        lines.append(
            f"**After torquing:** the LM platform is {after_torque:.1f} arcsec from the desired one."
        )
    warnings = [] if view.eigen is None else list(view.eigen.warnings)
    if view.conventional is not None:
        warnings += [f"conventional: {w}" for w in view.conventional.warnings]
    lines.append("")
    lines.append("**Warnings:** " + ("none" if not warnings else ""))
    lines += [f"- {_escape(w)}" for w in warnings]
    lines += [f"- {_escape(n)}" for n in notes]
    return "\n".join(lines)


def star_markdown(view: StarView) -> str:
    """The readout of the two-star tab."""
    s1, s2 = view.stars
    lines = [
        f"**Two-star torquing angles** ({s1.code} {s1.name}, {s2.code} {s2.name}; deg)",
        "",
        "| | X (OT) | Y (IN) | Z (MI) |",
        "|:--|--:|--:|--:|",
    ]
    if view.solution is not None:
        t = view.solution.torquing
        lines.append(f"| 1972 method | {_deg(t[0])} | {_deg(t[1])} | {_deg(t[2])} |")
    lines.append(
        f"| True | {_deg(view.truth[0])} | {_deg(view.truth[1])} | {_deg(view.truth[2])} |"
    )
    lines.append("")
    if view.solution is None:
        lines.append(f"**Refused:** {_escape(view.error or '')}")
        return "\n".join(lines)
    sol = view.solution
    diff = float(sol.star_angle_present - sol.star_angle_reference) / DEG
    lines += [
        f"Star angle: sighted {float(sol.star_angle_present) / DEG:.4f}, catalog "
        f"{float(sol.star_angle_reference) / DEG:.4f}, difference {diff:+.4f} deg",
        "",
        f"Residual after torquing: {view.residual:.2f} arcsec",
        "",
        "**Warnings:** " + ("none" if not sol.warnings else ""),
    ]
    lines += [f"- {_escape(w)}" for w in sol.warnings]
    return "\n".join(lines)


def export_document(view: DockedView) -> dict[str, object]:
    """The scenario's readings as the JSON that ``imu-solve docked`` reads."""
    p, r = view.params, view.readings
    return docked_input(
        *eigen_readings(p, r),
        mode=view.mode,
        x_axis_attitude=p.x_axis_attitude,
        **refsmmat_option(p, r),
    )
