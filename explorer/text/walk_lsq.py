"""The walk-through's texts for least squares: every number is the solver's (the
observations, weights, ``B`` and ``A`` from ``docked_least_squares(details=True)``, the
view's), and the final angles are the readout's row."""

from __future__ import annotations

from solver import DEG

from ..scenario.tour import Kind
from ..scenario.walk import Walk
from .docked import truth_line
from .words import angles_line, arcsec_or_refused, gimbals_text, matrix_text, vector_text


def markdown(walk: Walk, head: str) -> str:
    """A step of least squares' walk-through (``head``: its heading)."""
    view, step, s = walk.view, walk.step, walk.view.lsq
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
        f = walk.fit
        assert f is not None
        u, sv, vt, d = f.u, f.s, f.vt, f.det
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
                truth_line(view, s.torquing),
            ]
        )
    return "\n".join(
        [
            head + f"Torque the LM platform, in this order: {angles_line(s.torquing)}. It lands "
            f"{view.residual_eigen:.1f} arcsec from the desired platform (teal triad on the "
            "black dashed one).",
            "",
            f"Mode 1 on attitudes 1-3 alone would leave it {arcsec_or_refused(view.residual_mode1)} "
            f"off; the conventional transfer {arcsec_or_refused(view.residual_conventional)} (pink "
            "triad).",
        ]
    )
