"""The walk-through's texts for the chosen method: least squares and the conventional
transfer here, modes 1 and 2 in :func:`readout.walk_markdown`.

Every number is the solver's: the least-squares observations, weights, ``B`` and ``A``
come from ``docked_least_squares(details=True)`` (the view's), the transfer's from
:func:`walkthrough.transfer_numbers`, and the final angles are the readout's row.
"""

from __future__ import annotations

import numpy as np

from solver import DEG

from . import readout
from .model import DockedView
from .params import Method
from .readout import NO_TRUTH, gimbals_text, matrix_text, vector_text
from .state import walk_refusal
from .walkthrough import TITLES, Kind, Step, tour, transfer_numbers


def walk_markdown(view: DockedView, index: int) -> str:
    """Step ``index`` (0-based) of the chosen method's walk-through, with its numbers."""
    p = view.params
    steps = tour(p)
    head = f"**Step {index + 1} of {len(steps)}, {TITLES[p.method]}.** "
    why = walk_refusal(view)
    if why is not None:
        return head + f"The {TITLES[p.method]} refuses this scenario ({why}); fix it first."
    if p.method is Method.LSQ:
        return _lsq(view, steps[index], head)
    if p.method is Method.CONVENTIONAL:
        return _conventional(view, steps[index], head)
    return readout.walk_markdown(view, index)


def angles_line(torquing: np.ndarray) -> str:
    """The torquing angles in the order they are torqued, to the readout's 0.0001 deg."""
    x, y, z = (round(float(v) / DEG, 4) + 0.0 for v in torquing)
    return f"Y = {y:+.4f} deg, Z = {z:+.4f} deg, X = {x:+.4f} deg"


def _arcsec(x: float | None) -> str:
    return "(refused)" if x is None else f"{x:.1f} arcsec"


def _truth(view: DockedView, torquing: np.ndarray) -> str:
    if view.truth is None:
        return NO_TRUTH
    return (
        f"The true angles are {angles_line(view.truth)}: the difference is the readings' "
        "error (and, for the conventional transfer, the docking it assumed)."
    )


def _lsq(view: DockedView, step: Step, head: str) -> str:
    s = view.lsq
    assert s is not None and s.observations_csm is not None and s.observations_lm is not None
    assert s.b is not None and s.a is not None
    r, k = view.readings, len(view.readings.csm_gimbals)
    if step.kind is Kind.READ:
        lines = [
            head + f"Fly the docked stack through {k} attitudes and read both IMUs at each, at "
            "the same moment (the note's three, and more). Each reading gives that IMU's SMNB "
            "(eq 1).",
            "",
            "| attitude | CSM | LM |",
            "|:--|:--|:--|",
        ]
        lines += [
            f"| {j + 1} | {gimbals_text(r.csm_gimbals[j])} | {gimbals_text(r.lm_gimbals[j])} |"
            for j in range(k)
        ]
        return "\n".join(lines)
    if step.kind is Kind.OBSERVATIONS:
        lines = [
            head + f"Each consecutive pair of attitudes gives one eigen axis (eqs 2-7), seen "
            f"in both platforms: u_i in the CSM platform's coordinates, v_i in the LM's, "
            f"{k - 1} observations of the same inertial directions. The scene draws the "
            "first two (RV1, RV2).",
            "",
            "| i | phi_i, deg | u_i (CSM) | v_i (LM) |",
            "|:--|--:|:--|:--|",
        ]
        for i, (u, v) in enumerate(zip(s.observations_csm, s.observations_lm, strict=True)):
            lines.append(
                f"| {i + 1} | {float(s.phi[i]) / DEG:.2f} | {vector_text(u)} | {vector_text(v)} |"
            )
        return "\n".join(lines)
    if step.kind is Kind.WEIGHTS:
        lines = [
            head + "Not every observation is as good: an axis from a small rotation is "
            "poorly determined (its predicted error grows as 1 / sin(phi / 2)), and how far "
            "each reading's error moves it depends on its attitudes' gimbal angles too. Each "
            "gets the weight 1 / (its predicted variance, both effects together), normalized to "
            "a sum of 1: at equal phi the weights still differ by the gimbal angles.",
            "",
            "| i | phi_i, deg | weight w_i |",
            "|:--|--:|--:|",
        ]
        lines += [
            f"| {i + 1} | {float(s.phi[i]) / DEG:.2f} | {float(w):.3f} |"
            for i, w in enumerate(s.weights)
        ]
        lines += ["", f"Spread of the observations: theta = {float(s.theta) / DEG:.1f} deg."]
        return "\n".join(lines)
    if step.kind is Kind.FIT:
        u, sv, vt = np.linalg.svd(s.b)
        d = float(np.linalg.det(u) * np.linalg.det(vt))
        return "\n".join(
            [
                head + "The rotation that best takes every v_i onto its u_i (Wahba's "
                "problem): B = sum w_i u_i v_i^T, its SVD B = U S V^T, and A = U diag(1, 1, "
                "det U det V) V^T, the note's A = N^T M found from all the observations at "
                "once.",
                "",
                f"```\nB =\n{matrix_text(s.b)}\nU =\n{matrix_text(u)}\nS = {vector_text(sv)}\nV^T =\n{matrix_text(vt)}\n"
                f"det U det V = {d:+.0f}\nA =\n{matrix_text(s.a)}\n```",
            ]
        )
    if step.kind is Kind.ANGLES:
        return "\n".join(
            [
                head + "The torquing angles are the gimbal angles of A (eqs 13-16, as in "
                "mode 1; with the REFSMMAT option of A1 = REFSMMAT_LM,desired "
                "REFSMMAT_CSM^T A): Y first, then Z, then X.",
                "",
                angles_line(s.torquing),
                "",
                _truth(view, s.torquing),
            ]
        )
    return "\n".join(
        [
            head + f"Torque the LM platform, in this order: {angles_line(s.torquing)}. It lands "
            f"{view.residual_eigen:.1f} arcsec from the desired platform (teal triad on the "
            "black dashed one).",
            "",
            f"Mode 1 on attitudes 1-3 alone would leave it {_arcsec(view.residual_mode1)} "
            f"off; the conventional transfer {_arcsec(view.residual_conventional)} (pink "
            "triad).",
        ]
    )


def _conventional(view: DockedView, step: Step, head: str) -> str:
    n = transfer_numbers(view)
    assert n is not None and view.conventional is not None
    t = view.conventional.torquing
    if step.kind is Kind.READ:
        return "\n".join(
            [
                head + "One attitude is enough: read both IMUs at attitude 1, at the same "
                "moment, and the docking index in the tunnel.",
                "",
                f"CSM: {gimbals_text(n.csm)}",
                "",
                f"LM: {gimbals_text(n.lm)}",
                "",
                f"Docking index: {view.params.docking_index:+.2f} deg.",
            ]
        )
    if step.kind is Kind.DOCKING:
        return "\n".join(
            [
                head + "The method assumes the vehicles are docked exactly as designed: the "
                "LM's +X along the CSM's -X, turned about it by 300 deg plus the docking "
                "index. That is the matrix D from the CSM's navigation base to the LM's:",
                "",
                f"```\nD = Q3(300 deg + index) diag(-1, 1, -1) =\n{matrix_text(n.docking)}\n```",
                "Any misalignment of the real docking (the Docking sliders) is not in D, "
                "and it goes straight into the answer.",
            ]
        )
    if step.kind is Kind.LM_GIMBALS:
        return "\n".join(
            [
                head + "Through D, the CSM's reading says what the LM's gimbals would read if "
                "its platform were on the desired one:",
                "",
                f"expected LM: {gimbals_text(n.lm_predicted)}",
                "",
                f"read LM: {gimbals_text(n.lm)}",
                "",
                "The difference is the LM platform's error (as far as D is right). In "
                "matrices: A1 = SMNB_CSM^T D^T SMNB_LM (with the REFSMMAT option, times "
                "REFSMMAT_LM,desired REFSMMAT_CSM^T):",
                "",
                f"```\nA1 =\n{matrix_text(n.a1)}\n```",
            ]
        )
    if step.kind is Kind.ANGLES:
        return "\n".join(
            [
                head + "The torquing angles are the gimbal angles of A1 (eqs 13-16): Y first, "
                "then Z, then X.",
                "",
                angles_line(t),
                "",
                _truth(view, t),
            ]
        )
    eig = _arcsec(view.residual_eigen)
    return "\n".join(
        [
            head + f"Torque the LM platform, in this order: {angles_line(t)}. It lands "
            f"{view.residual_conventional:.1f} arcsec from the desired platform (pink triad; "
            "the black dashed one is the desired platform): off by the docking misalignment "
            "D did not know.",
            "",
            f"The eigen vector method would have left it {eig} off (teal triad): "
            "it never uses the docking geometry.",
        ]
    )
