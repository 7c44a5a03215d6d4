"""The walk-through's texts for the conventional transfer: its numbers from the solver's own
functions (:func:`explorer.scenario.walk.transfer_numbers`), the final angles the
readout's row."""

from __future__ import annotations

from ..scenario.tour import Kind
from ..scenario.walk import Walk
from .docked import truth_line
from .words import angles_line, arcsec_or_refused, gimbals_text, matrix_text


def markdown(walk: Walk, head: str) -> str:
    """A step of the conventional transfer's walk-through (``head``: its heading)."""
    view, step, n = walk.view, walk.step, walk.transfer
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
                truth_line(view, t),
            ]
        )
    eig = arcsec_or_refused(view.residual_eigen)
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
