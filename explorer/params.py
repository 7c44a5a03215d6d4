"""The explorer's scenario parameters: their ranges, defaults and validation.

Everything a student can set is a named :class:`Spec` here, in degrees (or
arcseconds), so the GUI, the clamping of untrusted client values and the
presets all read one table.  :class:`Params` is one whole scenario.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from enum import Enum
from typing import Any


class Noise(Enum):
    """What is done to every gimbal reading.  The value is the GUI label."""

    NONE = "none"
    CDU = "CDU quantization"
    GAUSSIAN = "Gaussian"


class Method(Enum):
    """The solution the Torque button applies.  The value is the GUI label."""

    MODE1 = "Mode 1 (three attitudes)"
    MODE2 = "Mode 2 (two attitudes + X axis)"
    CONVENTIONAL = "Conventional (one attitude)"
    LSQ = "Least squares (k attitudes)"


class Misidentified(Enum):
    """Which entered star the crew actually sighted another star for.  The value is the label."""

    NONE = "none"
    STAR1 = "star 1"
    STAR2 = "star 2"


NOISE_MODES = tuple(Noise)
MAX_ATTITUDES = 6
"""Attitudes the explorer can simulate (least squares uses 3 to 6 of them)."""
LSQ_ATTITUDES = (3, 4, 5, 6)
METHODS = tuple(Method)


@dataclass(frozen=True)
class Spec:
    """A numeric parameter: GUI label, range, step, and where it lives in :class:`Params`."""

    key: str
    label: str
    lo: float
    hi: float
    step: float
    hint: str = ""

    def clamp(self, value: object) -> float | None:
        """The value clamped into range, or None if it is not a finite number."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return None
        v = float(value)
        if not math.isfinite(v):
            return None
        return min(max(v, self.lo), self.hi)


def _gimbal_specs() -> list[Spec]:
    out = []
    for j in range(1, MAX_ATTITUDES + 1):
        out += [
            Spec(f"iga{j}", "IGA", 0.0, 360.0, 0.1, f"CSM inner gimbal angle at attitude {j}, deg"),
            Spec(
                f"mga{j}", "MGA", -89.0, 89.0, 0.1, f"CSM middle gimbal angle at attitude {j}, deg"
            ),
            Spec(f"oga{j}", "OGA", 0.0, 360.0, 0.1, f"CSM outer gimbal angle at attitude {j}, deg"),
        ]
    return out


def _xyz(prefix: str, label: str, lo: float, hi: float, step: float, hint: str) -> list[Spec]:
    return [Spec(f"{prefix}_{a}", f"{label} {a.upper()}", lo, hi, step, hint) for a in "xyz"]


SPECS: dict[str, Spec] = {
    s.key: s
    for s in [
        *_gimbal_specs(),
        *_xyz(
            "mis",
            "NB misalign",
            -20.0,
            20.0,
            0.01,
            "LM navigation base turned from nominal docking about its own X, Y, Z, deg",
        ),
        Spec(
            "docking_index",
            "Docking index",
            -30.0,
            30.0,
            0.1,
            "docking index as the crew reads it in the tunnel, deg (OGA_LM = 300 + index - OGA_CSM)",
        ),
        *_xyz(
            "lmp",
            "LM platform",
            -180.0,
            180.0,
            0.1,
            "LM platform = CSM platform torqued by these angles (Y, then Z, then X), deg",
        ),
        *_xyz(
            "des",
            "Desired",
            -180.0,
            180.0,
            0.1,
            "desired LM platform = CSM platform torqued by these angles, deg",
        ),
        Spec(
            "flex",
            "Tunnel flex",
            0.0,
            2.0,
            0.01,
            "tunnel flex: the LM turns this much about its Y at attitude 2 and its Z at attitude 3 "
            "(then Y, Z, Y at attitudes 4 to 6), deg",
        ),
        Spec("sigma", "Noise sigma", 0.0, 600.0, 1.0, "Gaussian reading noise, arcsec"),
        *_xyz(
            "smis",
            "Platform error",
            -10.0,
            10.0,
            0.01,
            "present platform = desired platform turned by this rotation vector, deg",
        ),
        Spec(
            "exaggeration",
            "Error exaggeration",
            1.0,
            200.0,
            1.0,
            "the platform errors and the eigen-axis split are drawn this many times larger "
            "(1 = true size); the numbers are never exaggerated",
        ),
        Spec("ssigma", "Sighting noise", 0.0, 120.0, 0.5, "star sighting noise per axis, arcsec"),
    ]
}


@dataclass(frozen=True)
class Params:
    """One whole scenario.  Angles in degrees, noise in arcseconds."""

    iga1: float = 20.0
    mga1: float = 10.0
    oga1: float = 30.0
    # phi1 = phi2 = 60 deg about inertial axes 90 deg apart (see presets.attitudes).
    iga2: float = 75.9
    mga2: float = 4.3
    oga2: float = 45.8
    iga3: float = 56.5
    mga3: float = -3.5
    oga3: float = 102.5
    # Least squares only: three more attitudes, 60 deg rotations on from attitude 3.
    iga4: float = 53.8
    mga4: float = 54.0
    oga4: float = 121.4
    iga5: float = 19.0
    mga5: float = 63.3
    oga5: float = 94.6
    iga6: float = 144.1
    mga6: float = 48.6
    oga6: float = 338.9
    lsq_attitudes: int = 5
    # A realistic docking: the LM navigation base a few tenths of a degree from nominal
    # (0.30 deg in all), which the conventional transfer cannot know about.
    mis_x: float = 0.25
    mis_y: float = 0.12
    mis_z: float = -0.10
    docking_index: float = 0.0
    lmp_x: float = 1.5
    lmp_y: float = -2.0
    lmp_z: float = 0.8
    desired_on: bool = False
    des_x: float = 0.0
    des_y: float = 0.0
    des_z: float = 0.0
    flex: float = 0.0
    noise: Noise = Noise.CDU
    sigma: float = 20.0
    seed: int = 1
    method: Method = Method.MODE1
    x_axis_attitude: int = 1
    attitude: int = 1
    show_nb: bool = False
    exaggeration: float = 40.0
    star1: int = 0
    star2: int = 32
    smis_x: float = 0.15
    smis_y: float = -0.25
    smis_z: float = 0.1
    ssigma: float = 5.0
    star_seed: int = 1
    """The sighting noise's own seed ("New sighting sample"), apart from the readings' seed."""
    misidentified: Misidentified = Misidentified.NONE
    actual_star: int = 2
    """The catalogue star the crew really sighted for the misidentified one (an index)."""
    closeup: bool = False
    """View > IMU close-up: the docked tab shows both IMUs as gimbals instead of the stack."""
    extra: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    def csm_gimbals_deg(self, k: int = 3) -> list[list[float]]:
        """CSM (IGA, MGA, OGA) of attitudes 1 to ``k``, deg."""
        return [[getattr(self, f"{g}{j}") for g in ("iga", "mga", "oga")] for j in range(1, k + 1)]

    def mode(self) -> int:
        """The eigen vector method's mode: 2 for the mode-2 choice, else 1 (least squares
        shows mode 1 on attitudes 1-3 beside its own answer)."""
        return 2 if self.method is Method.MODE2 else 1

    @property
    def lsq(self) -> bool:
        return self.method is Method.LSQ

    def attitude_count(self) -> int:
        """Attitudes simulated: least squares' count, else the three of modes 1 and 2."""
        return self.lsq_attitudes if self.lsq else 3

    def with_(self, **changes: Any) -> Params:
        return replace(self, **changes)


STAR_KEYS = (
    "star1",
    "star2",
    "smis_x",
    "smis_y",
    "smis_z",
    "ssigma",
    "star_seed",
    "misidentified",
    "actual_star",
)
"""The two-star tab's own scenario: none of the docked tab's values change it."""

PARAM_NAMES = tuple(f.name for f in fields(Params) if f.name != "extra")
