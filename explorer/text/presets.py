"""The presets' texts: each preset's lesson and the flown numbers it is built on, the note
once a control leaves it, and the line with its link.  Pure functions, no solver calls."""

from __future__ import annotations

from solver import DEG

from ..scenario.flown import FlownCase, ReadUp
from ..scenario.links import PRESET_PATH, link, slug_list
from ..scenario.presets import Preset
from .words import N20_PLACES, cell, clip, code, n20_cells, wrap_deg

LEFT_FLOWN = (
    "*(custom):* a simulated scenario again. The Apollo 16 readings cannot follow a "
    "control, so the sliders now set a simulation (its CSM gimbals start at the crew's "
    "readings); pick **Apollo 16, 095:23** again to see the readings as measured."
)


LEFT_OPENED = (
    "The opened readings cannot follow a control, so the sliders now set a simulation (its "
    "CSM gimbals start at the readings); pick **{name}** again to see them as measured."
)


def read_up_markdown(read_up: ReadUp) -> str:
    """Apollo 13's coarse alignment: the CSM's gimbals as read, Houston's LM read-up, the
    explorer's conventional transfer from the same CSM angles, and the difference."""
    mine = n20_cells(read_up.lm_transfer)
    houston = n20_cells(read_up.lm_read_up)
    csm = n20_cells(read_up.csm_gimbals)
    diff = wrap_deg(read_up.lm_transfer[[2, 0, 1]] - read_up.lm_read_up[[2, 0, 1]])
    lines = [
        f"**{read_up.mission}, {read_up.get} GET, deg:** the CSM's gimbals as read, the LM's "
        "Houston read up, the LM's the transfer gives here from the same CSM angles, and the "
        f"difference (Noun 20; docking index {read_up.docking_index / DEG:+.1f} deg as read)",
        "",
        "| Noun 20 | CSM read | LM: Houston | LM: transfer | diff |",
        "|:--|--:|--:|--:|--:|",
    ]
    for k, place in enumerate(N20_PLACES):
        lines.append(f"| {place} | {csm[k]} | {houston[k]} | {mine[k]} | {diff[k]:+.2f} |")
    return "\n".join(lines)


def preset_markdown(preset: Preset) -> str:
    """A preset's name and text, and the table of the flown numbers it is built on."""
    opened = preset.flown is not None and preset.flown.file is not None
    # A file's name is the client's: a code span, shown, never rendered.
    text = f"{code(preset.name)}: {preset.text}" if opened else f"*{preset.name}:* {preset.text}"
    if preset.read_up is not None:
        text += "\n\n" + read_up_markdown(preset.read_up)
    if preset.flown is not None:
        text += "\n\n" + readings_markdown(preset.flown)
    return text


def readings_markdown(case: FlownCase) -> str:
    """The readings as measured at their 0.01 deg (Noun 20 order), and what is assumed."""
    index = (
        "no docking index given"
        if case.docking_index is None
        else f"docking index {case.docking_index / DEG:+.1f} deg as read"
    )
    what = (
        f"{case.mission}'s readings" if case.file is None else f"The readings of {code(case.file)}"
    )
    first = "GET" if case.get else "attitude"
    lines = [
        f"**{what}, deg** (Noun 20: R1 roll OGA, R2 pitch IGA, R3 yaw MGA; {index})",
        "",
        f"| {first} | CM R1 | CM R2 | CM R3 | LM R1 | LM R2 | LM R3 |",
        "|:--|--:|--:|--:|--:|--:|--:|",
    ]
    for j in range(len(case.csm_gimbals)):
        cells = (*n20_cells(case.csm_gimbals[j]), *n20_cells(case.lm_gimbals[j]))
        label = str(case.get[j]) if j < len(case.get) else str(j + 1)
        if case.file is not None:  # a file's own labels: shown, never rendered
            label = cell(label)
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    if case.file is None:
        assumed = (
            "both platforms on one REFSMMAT (the LM's P52 had just aligned them), drawn as "
            "the inertial frame"
        )
    else:
        assumed = (
            "the LM platform on the CSM's REFSMMAT"
            + (" (the file's)" if case.problem.refsmmat_csm is not None else ", the inertial frame")
            + ", each vehicle where its own readings place it"
        )
    lines += [
        "",
        f"*Assumed, not read:* {assumed}. The sliders round the readings to 0.1 deg; the "
        "explorer solves the readings above.",
    ]
    return "\n".join(lines)


def unknown_link_note(slug: str) -> str:
    """The note above the default preset when a link's slug names none: the slug, which
    anyone can write into a link, as a code span (never a link, an image or an element)."""
    return (
        f"*The link's preset* {clip(slug)} *is not one of these: {slug_list()}. Showing the "
        "default.*"
    )


def left_note(control: str, name: str) -> str:
    """What the preset's text becomes once ``control`` changes its scenario."""
    return (
        f"*(custom):* You changed {control}; this is no longer the {name} preset. "
        "**Reset to default**, or pick a preset, to start again."
    )


def link_markdown(base: str | None, preset: Preset | None) -> str:
    """The panel's "Link to this preset" line (``preset`` None: a scenario of one's own)."""
    if preset is None:
        return (
            "**Link to this preset:** none, the scenario is your own; *Export readings* "
            "saves its readings to pass on."
        )
    if base is None:
        return f"**Link to this preset:** `{PRESET_PATH}{preset.slug}` on this server"
    return f"**Link to this preset:** `{link(base, preset)}`"
