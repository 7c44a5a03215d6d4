"""The docked tab's readout: the headline, the torquing angles, the predicted error and the
transfer's line, as pure functions of the view (no solver calls)."""

from __future__ import annotations

import numpy as np

from solver import ARCSEC, DEG

from ..scenario.prediction import Prediction, broken_assumptions
from ..scenario.view import DockedView, FloatArray
from .words import angles_line, code, deg, escape, n20, noise_label

NO_TRUTH = (
    "No *True* row: flown readings have no ground truth. Both platforms had just been aligned "
    "to the same REFSMMAT, so the true angles were near zero."
)


NO_TRUTH_FILE = (
    "No *True* row: measured readings have no ground truth. The LM platform is drawn on the "
    "CSM's REFSMMAT."
)


def eigen_method_name(view: DockedView) -> str:
    """The eigen vector method as the readout names it: least squares, or the mode."""
    if view.lsq_selected:
        return f"least squares over {view.params.lsq_attitudes} attitudes"
    return f"eigen vector method, mode {view.mode}"


def headline(view: DockedView) -> str:
    """One plain sentence comparing the two methods, with this scenario's numbers."""
    eig, conv = view.residual_eigen, view.residual_conventional
    if view.flown is not None and view.flown.file is not None and eig is not None:
        conventional = (
            f", the conventional transfer by {conv:.0f}"
            if conv is not None
            else " (they give no docking index: no conventional transfer)"
        )
        return (
            f"**The readings of {code(view.flown.file)}, as measured: the {eigen_method_name(view)} "
            f"would turn the LM platform by {eig:.0f} arcsec{conventional}.** Nothing is "
            "simulated, so nothing says which is right."
        )
    if view.flown is not None and eig is not None and conv is not None:
        f = view.flown
        assert view.eigen is not None
        pred = view.predicted_cdu
        assert pred is not None
        return (
            f"**{f.mission}'s own readings ({', '.join(f.get)} GET), as measured: the eigen "
            f"vector method would turn the LM platform by {eig:.0f} arcsec, the conventional "
            f"transfer by {conv:.0f}. The stack turned only phi = "
            f"{float(view.eigen.phi1) / DEG:.1f} deg between the readings, so the eigen "
            f"answer's own predicted error is {float(pred.total) / ARCSEC:.0f} arcsec** (for "
            "CDU-quantized readings). Nothing is simulated, so nothing says which is right."
        )
    if eig is None or conv is None:
        refused = (
            ("least squares method" if view.lsq_selected else "eigen vector method")
            if eig is None
            else "conventional transfer"
        )
        return f"**The {refused} refuses this case** (the reason is below)."
    mis = view.misalignment_arcsec
    broken = broken_assumptions(view.params)
    if view.lsq_selected:
        return (
            f"**Least squares over all {view.params.lsq_attitudes} attitudes is off by "
            f"{eig:.0f} arcsec, the conventional transfer by {conv:.0f}**"
            + (
                ""
                if view.residual_mode1 is None
                else f" (mode 1 on attitudes 1-3 alone: {view.residual_mode1:.0f})"
            )
            + "."
        )
    if broken:
        return (
            f"**Here the eigen vector method is off by {eig:.0f} arcsec and the conventional "
            f"transfer by {conv:.0f} arcsec:** this scenario breaks the eigen vector method's model ("
            + "; ".join(broken)
            + ")."
        )
    if mis == 0:
        return (
            f"**This simulation docks the vehicles with no navigation-base misalignment, so the "
            f"conventional transfer's one assumption holds:** it is off by {conv:.0f} arcsec, the "
            f"eigen vector method by {eig:.0f} arcsec."
        )
    if conv > eig:
        return (
            f"**The conventional transfer assumes nominal docking and is off by "
            f"{conv / 3600:.2f} deg ({conv:.0f} arcsec); the eigen vector method is off by "
            f"{eig:.0f} arcsec, "
            + (
                "whatever the docking.**"
                if view.mode == 1
                else "since here the two X axes are antiparallel, all that mode 2 assumes of "
                "the docking.**"
            )
        )
    return (
        f"**Here the eigen vector method is off by {eig:.0f} arcsec and the conventional "
        f"transfer by {conv:.0f} arcsec:** this scenario breaks an assumption of the eigen vector "
        "method (see the predicted error)."
    )


def predicted_markdown(
    pred: Prediction | None, mode: int, *, exact: bool, flown: bool = False
) -> str:
    """The predicted 1-sigma error of both methods, naming each method and the noise
    (``flown``: the readings were flown, so the docking misalignment is unknown)."""
    if pred is None:
        return "Predicted 1-sigma error: computing ..."
    t = float(pred.eigen.total) / ARCSEC
    x, y, z = (float(v) / ARCSEC for v in pred.eigen.per_axis)
    noise = noise_label(pred.noise, pred.sigma_arcsec)
    lines = [
        f"**Predicted 1-sigma error after torquing**, for {noise}"
        + (
            " (this scenario's readings are exact, so it shows what CDU quantization costs)"
            if exact
            else ""
        )
        + ":",
        "",
        f"- eigen vector method, mode {mode}: **{t:.1f} arcsec** (about X {x:.1f}, Y {y:.1f}, "
        f"Z {z:.1f}), by linear propagation of the reading errors through the note's equations",
        f"- conventional transfer: **{pred.conventional_arcsec:.1f} arcsec**, the "
        f"{pred.misalignment_arcsec:.0f} arcsec navigation-base misalignment and "
        f"{np.sqrt(6.0) * pred.sigma_arcsec:.1f} arcsec from the readings, in quadrature",
    ]
    if flown:  # no one measured the docking: only the readings' part is known
        lines[-1] = (
            f"- conventional transfer: {np.sqrt(6.0) * pred.sigma_arcsec:.1f} arcsec from the "
            "readings, plus whatever the docking adds (a navigation-base misalignment, a "
            "misread index): unknown for flown readings"
        )
    if pred.lsq is not None:
        ls = pred.lsq
        sx, sy, sz = (float(v) / ARCSEC for v in np.sqrt(np.diag(ls.covariance)))
        lines.insert(
            2,
            f"- least squares over {ls.phi.shape[-1] + 1} attitudes: "
            f"**{float(ls.predicted_error) / ARCSEC:.1f} arcsec** (about X {sx:.1f}, Y {sy:.1f}, "
            f"Z {sz:.1f}), every eigen axis weighted by its predicted variance",
        )
        lines[3] = lines[3].replace(f"mode {mode}:", f"mode {mode} on attitudes 1-3 alone:")
    if pred.broken:
        lines += [
            "",
            "The eigen prediction assumes the method's model holds, and this scenario breaks it: "
            + "; ".join(pred.broken)
            + ". The residual above shows what that costs.",
        ]
    return "\n".join(lines)


def torque_line(view: DockedView, torqued: bool) -> str:
    """Which LM platform the scene shows."""
    if view.flown is not None and not torqued:
        return (
            "**LM platform shown:** on the REFSMMAT the LM's P52 aligned it to, the CSM "
            "platform's; each vehicle where its own IMU's readings place it (press *Torque LM "
            "platform*)."
        )
    if not torqued:
        return "**LM platform shown:** as it is now, before torquing (press *Torque LM platform*)."
    conventional = view.conventional_selected
    name = "the conventional transfer" if conventional else f"the {eigen_method_name(view)}"
    residual = view.residual_conventional if conventional else view.residual_eigen
    if view.flown is not None:
        return (
            f"**LM platform shown:** torqued by {name}, {residual:.1f} arcsec from where its "
            "P52 had put it (it stays torqued until the scenario changes)."
        )
    return (
        f"**LM platform shown:** torqued by {name}; it is {residual:.1f} arcsec from the desired "
        "platform (it stays torqued until the scenario changes)."
    )


def row(name: str, t: FloatArray | None, residual: float | None, marker: str = "") -> str:
    if t is None:
        return f"| {marker}{name} | — | — | — | — |"
    res = "—" if residual is None else f"{residual:.1f}"
    return f"| {marker}{name} | {deg(t[0])} | {deg(t[1])} | {deg(t[2])} | {res} |"


def docked_markdown(
    view: DockedView,
    *,
    torqued: bool = False,
    notes: tuple[str, ...] = (),
    predicted: str | None = None,
) -> str:
    """The readout of a docked scenario; ``predicted`` is the predicted-error paragraph."""
    eigen_name = f"Eigen vector, mode {view.mode}"
    conv_sel = view.conventional_selected
    eig_t = None if view.eigen is None else view.eigen.torquing
    conv_t = None if view.conventional is None else view.conventional.torquing
    flown = view.flown is not None
    last = "turns the platform by, arcsec" if flown else "residual, arcsec"
    rows = [row(eigen_name, eig_t, view.residual_eigen, "" if conv_sel else "▶ ")]
    if view.lsq_selected:
        lsq_t = None if view.lsq is None else view.lsq.torquing
        rows = [
            row(
                f"Least squares, {view.params.lsq_attitudes} attitudes",
                lsq_t,
                view.residual_eigen,
                "▶ ",
            ),
            row("Eigen vector, mode 1 (attitudes 1-3)", eig_t, view.residual_mode1),
        ]
    lines = [
        headline(view),
        "",
        "**Torquing angles** (torque Y, then Z, then X; ▶ the method *Torque* applies)",
        "",
        f"| method | X (OT), deg | Y (IN), deg | Z (MI), deg | {last} |",
        "|:--|--:|--:|--:|--:|",
        *rows,
        row("Conventional", conv_t, view.residual_conventional, "▶ " if conv_sel else ""),
    ]
    if view.truth is not None:
        lines.append(row("True", view.truth, None))
    lines.append("")
    if flown and view.eigen is not None and view.conventional is not None:
        assert view.flown is not None
        diff = view.conventional_difference
        assert diff is not None
        lines += [
            (NO_TRUTH if view.flown.file is None else NO_TRUTH_FILE)
            + " The last column is how far each answer would turn the LM platform from that "
            f"REFSMMAT; the two answers differ by {float(diff) / ARCSEC:.1f} arcsec. The "
            "conventional transfer uses attitude 1 and the docking index as read, "
            f"{view.params.docking_index:+.1f} deg.",
            "",
        ]
    elif flown:
        lines += [NO_TRUTH_FILE, ""]
    else:
        lines += [
            "The residual is the LM platform's error after torquing by that row's angles.",
            "",
        ]
    if view.eigen is not None:
        e = view.eigen
        phi2 = "—" if e.phi2 is None else f"{float(e.phi2) / DEG:.3f}"
        theta_of = "RV1 and RV2" if view.mode == 1 else "RV1 and the docked X axis"
        lines.append(
            f"Geometry: phi1 = {float(e.phi1) / DEG:.3f} deg, phi2 = {phi2} deg, "
            f"theta = {float(e.theta) / DEG:.3f} deg (between {theta_of})."
        )
        lines.append("")
    if view.lsq is not None:
        phis = ", ".join(f"{float(v) / DEG:.1f}" for v in view.lsq.phi)
        weights = ", ".join(f"{float(v):.2f}" for v in view.lsq.weights)
        lines.append(
            f"Least squares: phi = {phis} deg, weights {weights}, spread theta = "
            f"{float(view.lsq.theta) / DEG:.1f} deg."
        )
        lines.append("")
    if view.eigen is not None and predicted is not None:
        lines.append(predicted)
        lines.append("")
    if view.eigen_error:
        lines.append(f"**Eigen vector method refused:** {escape(view.eigen_error)}")
        lines.append("")
    if view.lsq_error:
        lines.append(f"**Least squares refused:** {escape(view.lsq_error)}")
        lines.append("")
    if view.conventional_error:
        lines.append(f"**Conventional method refused:** {escape(view.conventional_error)}")
        lines.append("")
    lines.append(torque_line(view, torqued))
    warnings = [] if view.eigen is None else list(view.eigen.warnings)
    if view.lsq is not None:
        warnings = [f"least squares: {w}" for w in view.lsq.warnings] + [
            f"mode 1 (attitudes 1-3): {w}" for w in warnings
        ]
    if view.conventional is not None:
        warnings += [f"conventional: {w}" for w in view.conventional.warnings]
    lines.append("")
    lines.append("**Warnings:** " + ("none" if not warnings and not notes else ""))
    lines += [f"- {escape(w)}" for w in warnings]
    # Notes are ours, with every client value in a code span (clip): escaping them again
    # would show "&lt;" inside the span, where markdown renders nothing anyway.
    lines += [f"- {n}" for n in notes]
    return "\n".join(lines)


def transfer_line(view: DockedView, pred: Prediction) -> str:
    """The LM gimbal angles the conventional transfer computes (drawn once the controls rest)."""
    g = pred.transfer_lm
    if g is None:
        return ""
    return (
        "Conventional transfer: the LM gimbals that would put the LM platform on the desired "
        f"one, from the CSM's at attitude 1 and the docking index "
        f"{view.params.docking_index:+.1f} deg (Noun 20 order OGA, IGA, MGA): {n20(g)}."
        + ("" if view.flown is None else f" The LM's IMU read {n20(view.readings.lm_gimbals[0])}.")
    )


def truth_line(view: DockedView, torquing: FloatArray) -> str:
    """The walk-through's line on the true angles (flown readings: why there are none)."""
    if view.truth is None:
        return NO_TRUTH
    return (
        f"The true angles are {angles_line(view.truth)}: the difference is the readings' "
        "error (and, for the conventional transfer, the docking it assumed)."
    )
