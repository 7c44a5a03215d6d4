"""Teaching presets: whole scenarios with two or three sentences each.

Attitudes are built from the geometry each preset is about (a start attitude,
two inertial rotation axes and two rotation angles) with the ground-truth
simulator, then rounded to the sliders' 0.1 deg.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from solver import DEG
from solver import simulate as sim

from .params import METHODS, Params

AXES_90 = ((0.11, 0.957, -0.269), (0.274, -0.289, -0.917))
"""Two inertial axes 90 deg apart, chosen so the default readings stay far from gimbal lock."""


def attitudes(
    start_deg: tuple[float, float, float],
    axes: npt.ArrayLike,
    phi_deg: tuple[float, float],
) -> dict[str, float]:
    """CSM gimbal sliders for a stack that starts at ``start_deg`` and turns by ``phi_deg``
    about the inertial ``axes`` in turn (REFSMMAT_CSM = I)."""
    a = np.asarray(axes, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b1 = sim.nav_base_attitudes(np.array(start_deg) * DEG, np.eye(3))
    g = np.round(sim.gimbal_angles(sim.maneuver(b1, a, np.array(phi_deg) * DEG)) / DEG, 1)
    g[:, [0, 2]] = np.mod(g[:, [0, 2]], 360.0)
    return {
        f"{n}{j + 1}": float(g[j, i]) for j in range(3) for i, n in enumerate(("iga", "mga", "oga"))
    }


@dataclass(frozen=True)
class Preset:
    name: str
    text: str
    changes: dict[str, Any]

    def params(self) -> Params:
        return Params().with_(**self.changes)


_NOMINAL = attitudes((20.0, 10.0, 30.0), AXES_90, (60.0, 60.0))

PRESETS: tuple[Preset, ...] = (
    Preset(
        "Nominal docked alignment",
        "The LM platform starts 2.6 deg off the CSM's, the vehicles are docked exactly as "
        "designed and the readings are exact. Three attitudes 60 deg apart about axes 90 deg "
        "apart: both methods bring the LM platform onto the CSM's to a tiny fraction of an arcsec.",
        {**_NOMINAL, "noise": "none"},
    ),
    Preset(
        "Large navigation-base misalignment",
        "The LM navigation base is turned 7.1 deg from the nominal docked orientation. The "
        "conventional transfer assumes nominal docking and leaves the LM platform off by exactly "
        "those 7.1 deg; the eigen vector method never uses the docking geometry and is not moved.",
        {**_NOMINAL, "mis_x": 3.0, "mis_y": -4.0, "mis_z": 5.0, "noise": "none"},
    ),
    Preset(
        "Poor geometry (small phi, small theta)",
        "The stack turns only about 10 deg between attitudes, about axes 20 deg apart. The eigen "
        "axes are then poorly determined: CDU quantization of the readings becomes a platform "
        "error of arcminutes, and the warnings say why.",
        {
            **attitudes(
                (20.0, 10.0, 30.0), ((0.11, 0.957, -0.269), (0.4, 0.9, -0.1)), (10.0, 12.0)
            ),
            "noise": "CDU quantization",
        },
    ),
    Preset(
        "Mode 2",
        "Two attitudes and the docked X axis instead of a second eigen axis. Because the LM and "
        "CSM X axes are exactly antiparallel here, mode 2 is as good as mode 1 with one maneuver "
        "less.",
        {**_NOMINAL, "method": METHODS[1], "noise": "CDU quantization"},
    ),
    Preset(
        "Mode 2, X-axis assumption violated",
        "The LM navigation base is tilted 1.8 deg off the docking axis. Mode 2 takes the two X "
        "axes as antiparallel, so the tilt goes straight into its answer and the CSM and LM "
        "disagree on theta; mode 1 is not affected (switch the method to see).",
        {
            **_NOMINAL,
            "method": METHODS[1],
            "mis_y": 1.5,
            "mis_z": -1.0,
            "noise": "CDU quantization",
        },
    ),
    Preset(
        "CDU-resolution noise",
        "Every reading is rounded to a whole CDU count, 2^-15 revolution = 39.55 arcsec, as the "
        "Apollo computers read them. With good geometry the platform comes out within a few tens "
        "of arcsec: the accuracy of an optical (AOT) alignment, as the 1969 note claims.",
        {**_NOMINAL, "noise": "CDU quantization", "lmp_x": 25.0, "lmp_y": -40.0, "lmp_z": 10.0},
    ),
    Preset(
        "Tunnel flex",
        "The docking tunnel flexes 0.3 deg between attitudes, against the method's unstated "
        "assumption of a rigid stack. The CSM and the LM then measure different rotations, the "
        "eigen axes split, and the consistency warnings fire.",
        {**_NOMINAL, "flex": 0.3, "noise": "CDU quantization"},
    ),
    Preset(
        "Gimbal lock danger",
        "At attitude 2 the CSM's middle gimbal reads 75 deg. The Apollo computer lit GIMBAL "
        "LOCK above 70 deg and forced a coarse align above 85: the formulas still work, but "
        "such a reading is not one to trust, and the warning says so.",
        {
            **attitudes((20.0, 45.0, 30.0), ((0, 0, 1.0), (1.0, 0, 0)), (38.0, 50.0)),
            "noise": "CDU quantization",
        },
    ),
)
PRESET_NAMES = tuple(p.name for p in PRESETS)


def preset(name: str) -> Preset:
    return next(p for p in PRESETS if p.name == name)
