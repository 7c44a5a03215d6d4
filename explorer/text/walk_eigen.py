"""The walk-through's texts for modes 1 and 2: every step with the scenario's numbers and
the note's equation numbers (pure functions of :class:`~explorer.scenario.walk.Walk`).
"""

from __future__ import annotations

from solver import DEG

from ..scenario.prediction import x_axis_tilt_deg
from ..scenario.tour import Kind
from ..scenario.walk import Walk
from .docked import NO_TRUTH
from .words import gimbals_text, matrix_text, vector_text


def markdown(walk: Walk) -> str:
    """A step of mode 1's or mode 2's walk-through, with this scenario's numbers and the
    note's equations."""
    view, step, n = walk.view, walk.step, walk.numbers
    head = f"**Step {walk.index + 1} of {len(walk.steps)}, mode {view.mode}.** "
    if n is None:
        return head + "The eigen vector method refuses this scenario; fix the geometry first."
    vehicles = ("CSM", "LM")
    j = step.index - 1
    if step.kind in (Kind.READ, Kind.MANEUVER):
        verb = (
            "Read both IMUs at attitude 1"
            if step.kind is Kind.READ
            else f"Maneuver the docked stack to attitude {step.index} and read both IMUs again"
        )
        body = [
            head + verb + ", at the same moment. Each reading gives that IMU's SMNB "
            "(eq 1, SMNB = Q3(OGA) Q2(MGA) Q1(IGA)): its navigation base seen from its platform.",
            "",
        ]
        for v in (0, 1):
            body += [
                f"{vehicles[v]}: {gimbals_text(n.gimbals[v, j])}",
                "",
                f"```\nSMNB{step.index} {vehicles[v]} =\n{matrix_text(n.smnb[v, j])}\n```",
            ]
        return "\n".join(body)
    if step.kind is Kind.AXIS:
        eq_r = ("2a", "5a") if j == 0 else ("2b", "5b")
        body = [
            head + f"The rotation from attitude {step.index} to {step.index + 1} in each "
            f"platform: R{step.index} = SMNB{step.index}^T SMNB{step.index + 1} (eqs {eq_r[0]} "
            f"CSM, {eq_r[1]} LM). Its axis RV{step.index} = Unit[S32, S13, S21] of S = R^T - R "
            "(eqs 3-4 CSM, 6-7 LM) is the same inertial axis seen from each platform, whatever "
            "the docking: that is the whole trick. Its two sets of numbers below differ "
            "because each platform has its own axes; the two turned into inertial space agree "
            "(the strong and pale arrows in the scene coincide).",
            "",
        ]
        for v in (0, 1):
            body += [
                f"```\nR{step.index} {vehicles[v]} =\n{matrix_text(n.r[v, j])}\n```",
                f"RV{step.index} {vehicles[v]} = {vector_text(n.rv[v, j])}",
                "",
            ]
        body.append(f"phi{step.index} = {float(n.phi[j]) / DEG:.3f} deg (eq 17).")
        return "\n".join(body)
    if step.kind is Kind.XAXIS:
        xa = view.params.x_axis_attitude
        eqs = "20a and 22a" if xa == 1 else "20b and 22b"
        return "\n".join(
            [
                head + "Mode 2 needs no third attitude: docked nose to nose, the LM's +X is the "
                f"CSM's -X, so the docked X axis at attitude {xa} is the second axis: "
                f"RV2 CSM = -(row 1 of SMNB{xa} CSM), RV2 LM = +(row 1 of SMNB{xa} LM) (eqs "
                f"{eqs}). This assumes the X axes really are antiparallel.",
                "",
                f"RV2 CSM = {vector_text(n.rv[0, 1])}",
                "",
                f"RV2 LM = {vector_text(n.rv[1, 1])}",
            ]
        )
    if step.kind is Kind.FRAMES:
        return "\n".join(
            [
                head + "Each platform builds a frame from its two axes: UX = RV1, UY = "
                "Unit(RV1 x RV2), UZ = UX x UY; N from the CSM's (eqs 8-9), M from the LM's "
                "(eqs 10-11). Both are the same inertial frame (the dark triad), written in "
                "two platforms' coordinates.",
                "",
                f"```\nN =\n{matrix_text(n.frames[0])}\nM =\n{matrix_text(n.frames[1])}\n```",
                f"theta = {n.theta / DEG:.3f} deg (eq 18, the angle between the axes; near 0 or "
                "180 the frame is poorly defined).",
            ]
        )
    if step.kind is Kind.A:
        body = [
            head + "A = N^T M (eq 12): the CSM platform's axes in the LM platform's "
            "coordinates, which is what the LM platform must be turned onto.",
            "",
            f"```\nA =\n{matrix_text(n.a)}\n```",
        ]
        if view.params.desired_on:
            body += [
                "With the desired-REFSMMAT option, A1 = REFSMMAT_LM,desired "
                "REFSMMAT_CSM^T A (section 4) replaces A:",
                "",
                f"```\nA1 =\n{matrix_text(n.a1)}\n```",
            ]
        return "\n".join(body)
    e = view.eigen
    assert e is not None
    x, y, z = (float(v) / DEG for v in e.torquing)
    if step.kind is Kind.ANGLES:
        if view.truth is None:
            truth = NO_TRUTH
        else:
            tx, ty, tz = (float(v) / DEG for v in view.truth)
            tilt = x_axis_tilt_deg(view.params)
            truth = f"The true angles are Y = {ty:+.4f}, Z = {tz:+.4f}, X = {tx:+.4f} deg: " + (
                "the difference is the readings' error and the tilt of the LM's X axis "
                f"off the docking axis ({tilt:.2f} deg), which mode 2 takes as zero."
                if view.mode == 2 and tilt > 0
                else "the difference is the readings' error."
            )
        return "\n".join(
            [
                head + "The torquing angles are the gimbal angles of A (eqs 13-16, the "
                "inverse of eq 1): Y (IN) first, then Z (MI), then X (OT).",
                "",
                f"Y = {y:+.4f} deg, Z = {z:+.4f} deg, X = {x:+.4f} deg",
                "",
                truth,
            ]
        )
    conv = view.residual_conventional
    if view.flown is not None:
        return "\n".join(
            [
                head + f"Torque the LM platform, in this order: Y = {y:+.4f} deg, Z = {z:+.4f} "
                f"deg, X = {x:+.4f} deg, {view.residual_eigen:.1f} arcsec in all (teal triad; the black dashed one is "
                "the REFSMMAT its P52 had put it on).",
                "",
                (
                    "The readings give no docking index, so there is no conventional transfer "
                    "to compare."
                    if conv is None
                    else f"The conventional transfer would turn it {conv:.1f} arcsec (pink "
                    "triad). The readings cannot say which is right: see the readout."
                ),
            ]
        )
    return "\n".join(
        [
            head + "Torque the LM platform, in this order: "
            f"Y = {y:+.4f} deg, Z = {z:+.4f} deg, X = {x:+.4f} deg. "
            f"It lands {view.residual_eigen:.1f} arcsec from the desired platform (teal triad "
            "on the black dashed one).",
            "",
            f"The conventional transfer would have left it {conv:.1f} arcsec off (pink "
            "triad): it assumes the nominal docking"
            + (
                ", the eigen vector method never uses it."
                if view.mode == 1
                else ". Mode 2 assumes only part of it, that the two X axes are antiparallel"
                + (
                    f": here the LM navigation base is tilted {tilt:.2f} deg off the docking "
                    "axis, and the tilt goes into its answer (mode 1 does without it)."
                    if (tilt := x_axis_tilt_deg(view.params)) > 0
                    else ", which holds here."
                )
            ),
        ]
    )
