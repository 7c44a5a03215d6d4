"""The docked stack's meshes, built once from trimesh primitives, roughly to scale.

Each vehicle is built in its own navigation-base frame (+X along the vehicle's
axis), with the docking interface at the origin:

- the CSM points its +X (the command module's apex and docking probe) at the
  origin and extends along -X: command module cone (3.5 m), service module
  (4.7 m), SPS engine bell (2.7 m): 10.9 m in all;
- the LM's +X (up, through the overhead docking hatch) also points at the
  origin, so the LM extends along its own -X: docking tunnel, ascent stage,
  descent stage and four legs: 7.0 m in all.

Docked nose to nose, LM +X is antiparallel to CSM +X, and both meshes sit at
the world origin; the scene turns them by their attitudes.  Colours are vertex
colours (per-face colours would pull in scipy through trimesh's GLB export).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import numpy.typing as npt
import trimesh

FloatArray = npt.NDArray[np.float64]

CSM_IMU = np.array([-2.3, 0.0, 0.4])
"""Where the CSM IMU sits (lower equipment bay of the command module), CSM NB frame, m."""
LM_IMU = np.array([-1.7, 0.0, 0.9])
"""Where the LM IMU sits (navigation base behind the AOT, ascent stage), LM NB frame, m."""

CM_WHITE = (214, 214, 220)
SM_GREY = (150, 152, 160)
BELL_DARK = (70, 70, 78)
LM_ASCENT = (176, 176, 168)
LM_GOLD = (212, 166, 52)
LM_DARK = (95, 95, 90)


@dataclass(frozen=True)
class Part:
    """One single-coloured piece of a vehicle, in that vehicle's NB frame (m)."""

    name: str
    mesh: trimesh.Trimesh
    rgb: tuple[int, int, int]


def _frustum(r_base: float, r_top: float, length: float, sections: int = 48) -> trimesh.Trimesh:
    """A closed truncated cone along +Z from z=0 (radius r_base) to z=length (r_top)."""
    angles = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], -1)
    base = np.column_stack([ring * r_base, np.zeros(sections)])
    top = np.column_stack([ring * r_top, np.full(sections, length)])
    verts: FloatArray = np.vstack([base, top, np.array([[0.0, 0, 0], [0, 0, length]])])
    faces = []
    for i in range(sections):
        j = (i + 1) % sections
        faces += [[i, j, sections + j], [i, sections + j, sections + i]]
        faces += [[2 * sections, j, i], [2 * sections + 1, sections + i, sections + j]]
    return trimesh.Trimesh(verts, np.array(faces), process=True)


def _span(mesh: trimesh.Trimesh, x_from: float) -> trimesh.Trimesh:
    """A +Z primitive turned onto -X, its z = 0 end at ``x_from`` (the vehicles grow along -X)."""
    mesh = mesh.copy()
    mesh.apply_transform(trimesh.transformations.rotation_matrix(-np.pi / 2, [0, 1, 0]))
    mesh.apply_translation([x_from, 0, 0])
    return mesh


@cache
def csm_parts() -> tuple[Part, ...]:
    """Docking probe, command module, service module and SPS bell, CSM NB frame."""
    return (
        Part("probe", _span(_frustum(0.12, 0.05, 0.35), 0.35), BELL_DARK),
        Part("cm", _span(_frustum(0.25, 1.96, 3.5), 0.0), CM_WHITE),  # apex at the probe
        Part("sm", _span(_frustum(1.96, 1.96, 4.7), -3.5), SM_GREY),
        Part("bell", _span(_frustum(0.5, 1.25, 2.7), -8.2), BELL_DARK),
    )


@cache
def lm_parts() -> tuple[Part, ...]:
    """Docking tunnel, ascent stage, descent stage and four legs, LM NB frame."""
    descent = trimesh.creation.box(extents=[1.7, 4.2, 4.2])
    descent.apply_translation([-3.85, 0, 0])
    legs = []
    for k in range(4):
        a = np.pi / 4 + k * np.pi / 2
        foot = np.array([-7.0, 4.1 * np.cos(a), 4.1 * np.sin(a)])
        hip = np.array([-3.6, 2.0 * np.cos(a), 2.0 * np.sin(a)])
        legs.append(
            trimesh.creation.cylinder(radius=0.09, segment=np.stack([hip, foot]), sections=12)
        )
        pad = trimesh.creation.cylinder(radius=0.45, height=0.1, sections=24)
        pad.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
        pad.apply_translation(foot + np.array([0.05, 0.0, 0.0]))
        legs.append(pad)
    return (
        Part("tunnel", _span(_frustum(0.5, 0.5, 0.6), 0.0), LM_DARK),
        Part("ascent", _span(_frustum(1.5, 2.1, 2.4), -0.6), LM_ASCENT),
        Part("descent", descent, LM_GOLD),
        Part("legs", _concatenate(legs), LM_DARK),
    )


def _concatenate(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    out = trimesh.util.concatenate(meshes)
    assert isinstance(out, trimesh.Trimesh)
    return out


def extent(parts: tuple[Part, ...]) -> float:
    """Length of a vehicle along its X axis, m."""
    xs = np.concatenate([p.mesh.vertices[:, 0] for p in parts])
    return float(xs.max() - xs.min())
