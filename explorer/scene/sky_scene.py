"""The two-star tab's scene: the platform at the centre of a celestial sphere of named stars.

- ``/stars/sky``: the catalogue's stars as points on the sphere (world = inertial, so each
  at its catalogue unit vector), each named, and the equator and two meridians, faint;
- ``/stars/entered/1``, ``/2``: the two stars the crew entered, highlighted; ``/stars/really``
  the star really sighted when one is misidentified (red);
- ``/stars/catalog/1``, ``/2``: the catalogue lines of sight to the entered stars (deep blue);
- ``/stars/sighted/1``, ``/2``: the sightings (orange), drawn as read on the desired platform
  and turned with the platform when it is torqued (:func:`explorer.scene.sky.sighting_directions`);
- ``/stars/present``, ``/stars/desired``: the platforms; the present one's error, like the
  sightings', drawn exaggerated, which the caption ``/stars/exaggeration`` says.
"""

from __future__ import annotations

from enum import Enum
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from ..scenario.stars import Star, StarView
from ..viser_door import Poser
from . import labels
from .colours import CATALOG_LINE, DESIRED, SIGHTED_LINE
from .exaggeration import exaggerated, exaggerated_axis
from .poses import wxyz_along, wxyz_of
from .sky import (
    HIGHLIGHT_PX,
    LABEL_PX,
    NAME_PX,
    SKY_RADIUS,
    Tag,
    catalogue_directions,
    crowded,
    screen_axes,
    sighting_directions,
    sky_view,
    star_points,
)
from .stack import solid_triad

FloatArray = npt.NDArray[np.float64]

SKY_STAR = (60, 70, 110)  # slate: a catalogue star
SKY_CIRCLE = (190, 195, 215)  # pale: equator and meridians
ENTERED_STAR = (250, 190, 0)  # gold: a star the crew entered
REALLY_SIGHTED = (220, 20, 40)  # red: the star sighted instead of an entered one
SIGHTED_LENGTH = 0.88 * SKY_RADIUS
"""The sightings (thicker) stop short of the sphere, so that where one lies on its catalogue
line (after *Torque*) the thin blue line still shows beyond its head, up to the star."""
Z = np.array([0.0, 0.0, 1.0])


class Sky(Enum):
    """The sky's nodes that the readout or the tests name."""

    ROOT = "/stars"
    POINTS = "/stars/sky/points"
    REALLY = "/stars/really"
    CAPTION = "/stars/exaggeration"


def _circle(normal: FloatArray, n: int = 96) -> FloatArray:
    """(n, 2, 3) segments of a great circle of the sky with unit ``normal``."""
    a = np.cross(normal, [1.0, 0.0, 0.0] if abs(normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(normal, a)
    t = np.linspace(0.0, 2 * np.pi, n + 1)
    p = SKY_RADIUS * (np.outer(np.cos(t), a) + np.outer(np.sin(t), b))
    return np.stack([p[:-1], p[1:]], axis=1)


def caption(factor: float, used: float) -> str:
    """The sky's exaggeration caption; ``used``: the platform's factor after the cap."""
    if factor == 1:
        return "errors drawn at true size (the platform's and the sightings')"
    text = f"errors drawn x{factor:g} (the platform's and the sightings')"
    if used <= 1 < factor:
        text += "; the platform's at true size (60 deg or more off)"
    elif used < factor:
        text += f"; the platform's capped at 60 deg: x{used:.1f}"
    return text


class SkyScene:
    """Scene nodes of the two-star tab and the poses that show a :class:`StarView`.

    Its own root (``/stars``) at the origin, hidden while the docked tab is shown.
    """

    def __init__(self, scene: viser.SceneApi, catalog: list[Star]) -> None:
        self.root = scene.add_frame(Sky.ROOT.value, show_axes=False, visible=False)
        self.catalog = catalog
        self.points = star_points(catalog)
        circles = np.concatenate([_circle(np.array(n, float)) for n in np.eye(3)])
        scene.add_line_segments(
            "/stars/sky/circles", circles, SKY_CIRCLE, thickness=1.5, thickness_units="screen"
        )
        self.cloud = scene.add_point_cloud(
            Sky.POINTS.value,
            self.points,
            SKY_STAR,
            point_size=0.16,
            point_shape="circle",
            point_shading="flat",
            precision="float32",
        )
        self.star_labels = [
            scene.add_label(
                f"/stars/sky/name/{i + 1}",
                star.name,
                position=tuple(p * 1.02),
                font_screen_scale=NAME_PX / LABEL_PX,
                anchor="bottom-left",
            )
            for i, (star, p) in enumerate(zip(catalog, self.points, strict=True))
        ]
        self.present = scene.add_frame("/stars/present", axes_length=2.6, axes_radius=0.07)
        self.present_label = scene.add_label(
            "/stars/present/label", "present platform", position=(0.0, 0.0, 2.9)
        )
        self.desired, _ = solid_triad(
            scene, "/stars/desired", 3.2, DESIRED, "desired platform", (3.4, 0.0, -0.5)
        )
        self.entered: list[Any] = []
        self.entered_labels: list[Any] = []
        self.catalog_lines: list[Any] = []
        self.sighted: list[Any] = []
        self.sighted_labels: list[Any] = []
        for i in (1, 2):
            self.entered.append(
                scene.add_icosphere(f"/stars/entered/{i}", 0.3, ENTERED_STAR, subdivisions=2)
            )
            self.entered_labels.append(
                scene.add_label(
                    f"/stars/entered/{i}/label",
                    "",
                    position=(0.0, 0.0, 0.45),
                    anchor="bottom-left",
                    font_screen_scale=HIGHLIGHT_PX / LABEL_PX,
                )
            )
            line = scene.add_frame(f"/stars/catalog/{i}", show_axes=False)
            scene.add_arrows(
                f"/stars/catalog/{i}/arrow",
                np.array([[[0, 0, 0], [SKY_RADIUS - 0.3, 0, 0]]]),
                np.array(CATALOG_LINE, np.uint8),
                shaft_radius=0.03,
                head_radius=0.12,
                head_length=0.4,
            )
            self.catalog_lines.append(line)
            seen = scene.add_frame(f"/stars/sighted/{i}", show_axes=False)
            scene.add_arrows(
                f"/stars/sighted/{i}/arrow",
                np.array([[[0, 0, 0], [SIGHTED_LENGTH, 0, 0]]]),
                np.array(SIGHTED_LINE, np.uint8),
                shaft_radius=0.055,
                head_radius=0.17,
                head_length=0.5,
            )
            self.sighted_labels.append(
                scene.add_label(
                    f"/stars/sighted/{i}/label",
                    f"star {i} as sighted",
                    position=(0.55 * SKY_RADIUS, 0.0, -0.3),
                    anchor="top-left",
                )
            )
            self.sighted.append(seen)
        self.really = scene.add_icosphere(
            Sky.REALLY.value, 0.34, REALLY_SIGHTED, subdivisions=2, visible=False
        )
        self.really_label = scene.add_label(
            f"{Sky.REALLY.value}/label",
            "",
            position=(0.0, 0.0, 0.5),
            anchor="bottom-left",
            font_screen_scale=HIGHLIGHT_PX / LABEL_PX,
        )
        self.caption = scene.add_label(
            Sky.CAPTION.value,
            "",
            # under the sphere, below the stars near its rim (Fomalhaut, Peacock)
            position=tuple(-(SKY_RADIUS + 1.1) * screen_axes()[1]),
            anchor="top-center",
        )
        self.poser = {
            "present": Poser(self.present),
            **{f"sighted{i}": Poser(n) for i, n in enumerate(self.sighted)},
        }
        self._view: StarView | None = None
        self._exaggeration = 1.0
        self._camera: labels.View | None = None
        self._named: set[str] = set()
        self._sighted: FloatArray | None = None

    def show(self, view: StarView, exaggeration: float, platform: FloatArray | None = None) -> None:
        """Pose the sky for ``view``; ``platform`` is the present platform as it now is (the
        torqued one after *Torque*; default: as sighted)."""
        self._view, self._exaggeration = view, exaggeration
        self.desired.wxyz = wxyz_of(view.refsmmat_desired.T)
        for i, (star, direction) in enumerate(
            zip(view.stars, catalogue_directions(view), strict=True)
        ):
            self.entered[i].position = tuple(SKY_RADIUS * direction)
            self.entered_labels[i].text = f"star {i + 1}: {star.code} {star.name}"
            self.catalog_lines[i].wxyz = wxyz_along(direction)
        wrong = view.misidentified
        self._named = {s.code for s in (*view.stars, *view.really_sighted)}
        self.really.visible = wrong is not None
        self.really_label.visible = wrong is not None
        if wrong is not None:
            actual = view.really_sighted[wrong]
            self.really.position = tuple(SKY_RADIUS * actual.vector / np.linalg.norm(actual.vector))
            self.really_label.text = f"star {wrong + 1} really sighted: {actual.code} {actual.name}"
        for i in range(2):
            self.sighted_labels[i].text = (
                f"star {i + 1} as sighted (really {view.really_sighted[i].name})"
                if wrong == i
                else f"star {i + 1} as sighted"
            )
        self.pose_present(view.refsmmat_present if platform is None else platform)
        self.thin_names(self._camera)

    def thin_names(self, camera: labels.View | None) -> None:
        """Show each catalogue star's name unless ``camera`` (the page's; None: the framed
        default) puts it under a highlighted star or its label, which would print over it.
        The highlighted stars carry their own labels: their plain names would print twice."""
        self._camera = camera
        if self._sighted is None:
            return
        # The labels where the scene has them: a star's on its (unturned) marker, and a
        # sighting's along its line, its drop taken as world -Z (the line is near level).
        marked = list(zip(self.entered, self.entered_labels, strict=True))
        if self.really.visible:
            marked.append((self.really, self.really_label))
        highlighted = np.array([m.position for m, _ in marked], dtype=np.float64)
        tags: list[Tag] = [
            (np.add(m.position, t.position), t.text, HIGHLIGHT_PX, False) for m, t in marked
        ]
        tags += [  # "star 1 as sighted" hangs below its line
            (d * t.position[0] + t.position[2] * Z, t.text, LABEL_PX, True)
            for d, t in zip(self._sighted, self.sighted_labels, strict=True)
        ]
        near = crowded(
            camera or sky_view(), self.points, [s.name for s in self.catalog], highlighted, tags
        )
        for star, label, hidden in zip(self.catalog, self.star_labels, near, strict=True):
            shown = star.code not in self._named and not hidden
            if label.visible != shown:
                label.visible = shown

    def pose_present(self, refsmmat: FloatArray) -> None:
        """Turn the present platform to ``refsmmat`` and the sightings with it (exaggerated
        like the docked tab's errors); the torquing animation calls this frame by frame."""
        view, k = self._view, self._exaggeration
        if view is None:
            return
        des = view.refsmmat_desired
        drawn, used = exaggerated(refsmmat, des, k)
        self.poser["present"].wxyz(wxyz_of(drawn.T))
        text = caption(k, used)
        if self.caption.text != text:
            self.caption.text = text
        # Each sighting's error is shown against the star really sighted (a misidentified
        # sighting runs to that star, not to the entered star's catalogue line).
        really = np.stack([s.vector for s in view.really_sighted])
        drawn_dirs = []
        for i, seen in enumerate(sighting_directions(view, refsmmat)):
            drawn_dirs.append(exaggerated_axis(really[i], seen, k))
            self.poser[f"sighted{i}"].wxyz(wxyz_along(drawn_dirs[-1]))
        self._sighted = np.stack(drawn_dirs)
