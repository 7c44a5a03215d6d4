"""The two-star tab's panel (1972): the readout, Torque, the stars and the sightings.

Built inside the panel's "Two-star alignment (1972)" folder.
"""

from __future__ import annotations

from ..scenario.params import Misidentified
from ..scenario.stars import Star
from ..text import legends
from .controls import Choice
from .widgets import Builder
from .worker import Action, Request


class StarPanel:
    """The two-star folder's widgets; only its readout is written to afterwards."""

    def __init__(self, build: Builder, catalog: list[Star]) -> None:
        gui, c, b = build.gui, build.controls, build.buttons
        gui.add_markdown(legends.STARS_INTRO)
        self.readout = gui.add_markdown("**Two-star torquing angles**\n\ncomputing ...")
        b.torque_stars = build.button(
            "Torque platform",
            Request(Action.TORQUE, stars=True),
            "turn the present platform about its Y, Z, X gyros by the 1972 solution",
        )
        with gui.add_folder("Legend"):
            gui.add_markdown(legends.STARS_LEGEND)
        names = tuple(f"{s.code} {s.name}" for s in catalog)
        stars = Choice(names, tuple(range(len(names))))
        c.dropdown("star1", "Star 1", stars, "first star sighted")
        c.dropdown("star2", "Star 2", stars, "second star sighted")
        for key in ("smis_x", "smis_y", "smis_z", "ssigma"):
            c.slider(key)
        b.reseed_stars = build.button(
            "New sighting sample",
            Request(Action.RESEED, stars=True),
            "draw the sighting noise again (its own sample: the docked tab's noise stays)",
        )
        c.dropdown(
            "misidentified",
            "Misidentified star",
            Choice.of_enum(Misidentified),
            "the crew marks another star than the one entered: which entered star is wrong",
        )
        c.dropdown(
            "actual_star",
            "Crew really sighted",
            stars,
            "the catalogue star the crew marked instead of the misidentified one",
        )
