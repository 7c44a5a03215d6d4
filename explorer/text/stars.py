"""The two-star tab's readout: the 1972 method's angles, the star angle check, the warnings
(pure functions of the view, no solver calls)."""

from __future__ import annotations

from solver import DEG

from ..scenario.stars import StarView
from .words import deg, escape


def star_check_line(view: StarView) -> str:
    """The star angle difference check with its tolerance, and whether it passes."""
    check = view.check
    assert check is not None
    verdict = (
        "**pass**"
        if check.passed
        else "**FAIL**: a mark is bad or a star was misidentified; the crew marks again "
        "instead of torquing"
    )
    return (
        f"**Star angle check:** sighted {check.sighted / DEG:.4f} deg, catalogue "
        f"{check.catalogue / DEG:.4f} deg, difference {check.difference / DEG:+.4f} deg, "
        f"tolerance {check.tolerance / DEG:.4f} deg: {verdict}."
    )


def star_markdown(view: StarView, *, torqued: bool = False) -> str:
    """The readout of the two-star tab."""
    s1, s2 = view.stars
    wrong = view.misidentified
    lines = [
        f"**Two-star torquing angles** ({s1.code} {s1.name}, {s2.code} {s2.name})",
        "",
    ]
    if wrong is not None:
        really = view.really_sighted[wrong]
        entered = view.stars[wrong]
        lines += [
            f"**Misidentified:** for star {wrong + 1} the crew entered {entered.code} "
            f"{entered.name} but sighted {really.code} {really.name}.",
            "",
        ]
    name = "1972 method, unchecked" if wrong is not None else "1972 method"
    lines += [
        "| | X (OT), deg | Y (IN), deg | Z (MI), deg |",
        "|:--|--:|--:|--:|",
    ]
    if view.solution is not None:
        t = view.solution.torquing
        lines.append(f"| {name} | {deg(t[0])} | {deg(t[1])} | {deg(t[2])} |")
    lines.append(f"| True | {deg(view.truth[0])} | {deg(view.truth[1])} | {deg(view.truth[2])} |")
    lines.append("")
    if view.solution is None:
        lines.append(f"**Refused:** {escape(view.error or '')}")
        return "\n".join(lines)
    sol = view.solution
    assert view.residual is not None
    lines += [star_check_line(view), ""]
    if wrong is not None:
        lines += [
            f"**If nobody checked:** torquing by these angles would leave the platform "
            f"{view.residual:.0f} arcsec ({view.residual / 3600:.2f} deg) from the desired one.",
        ]
    else:
        lines.append(f"Residual after torquing: {view.residual:.2f} arcsec.")
    lines += [
        "",
        "**Present platform shown:** "
        + (
            (
                "torqued by the unchecked solution."
                if wrong is not None
                else "torqued by the 1972 solution."
            )
            if torqued
            else "before torquing (press *Torque*)."
        ),
        "",
        "**Warnings:** " + ("none" if not sol.warnings else ""),
    ]
    lines += [f"- {escape(w)}" for w in sol.warnings]
    return "\n".join(lines)
