"""The explorer's scenario parameters: their ranges, defaults and validation.

Everything a student can set is a named :class:`Spec` here, in degrees (or
arcseconds), so the GUI, the clamping of untrusted client values and the
presets all read one table.  :class:`Params` is one whole scenario; its CSM gimbal
angles are one typed ``(attitudes, 3)`` array, :class:`Gimbals`, which the sliders
``iga1`` .. ``oga6`` set one element at a time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from enum import Enum
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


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
GIMBAL_NAMES = ("iga", "mga", "oga")
GIMBAL_KEYS = tuple(f"{g}{j}" for j in range(1, MAX_ATTITUDES + 1) for g in GIMBAL_NAMES)
"""The gimbal sliders' keys, attitude by attitude: ``iga1, mga1, oga1, iga2, ...``."""


class Gimbals:
    """The CSM gimbal angles (IGA, MGA, OGA) of attitudes 1 to :data:`MAX_ATTITUDES`,
    degrees: a read-only ``(MAX_ATTITUDES, 3)`` array, compared and hashed by value.

    The slider ``mga2`` is element ``[1, 1]``: :meth:`index` says which element a key is.
    """

    __slots__ = ("_key", "deg")

    def __init__(self, deg: npt.ArrayLike) -> None:
        a = np.array(deg, dtype=np.float64)
        if a.shape != (MAX_ATTITUDES, 3):
            raise ValueError(f"expected ({MAX_ATTITUDES}, 3) gimbal angles, got {a.shape}")
        a.flags.writeable = False
        self.deg: FloatArray = a
        self._key = tuple(a.ravel().tolist())  # compared at every update: plain floats

    @staticmethod
    def index(key: str) -> tuple[int, int]:
        """(attitude - 1, gimbal) of a slider key: ``"oga3"`` is ``(2, 2)``."""
        return int(key[3:]) - 1, GIMBAL_NAMES.index(key[:3])

    def value(self, key: str) -> float:
        j, i = self.index(key)
        return float(self.deg[j, i])

    def with_(self, changes: dict[str, float]) -> Gimbals:
        """These angles with the sliders ``changes`` (key: degrees) set."""
        a = self.deg.copy()
        for key, v in changes.items():
            a[self.index(key)] = v
        return Gimbals(a)

    def values(self) -> dict[str, float]:
        """Every slider's value, by key."""
        return dict(zip(GIMBAL_KEYS, self._key, strict=True))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Gimbals) and self._key == other._key

    def __hash__(self) -> int:
        return hash(self._key)

    def __repr__(self) -> str:
        return f"Gimbals({self.deg.tolist()})"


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
    ranges = {"iga": (0.0, 360.0), "mga": (-89.0, 89.0), "oga": (0.0, 360.0)}
    names = {"iga": "inner", "mga": "middle", "oga": "outer"}
    return [
        Spec(
            key,
            key[:3].upper(),
            *ranges[key[:3]],
            0.1,
            f"CSM {names[key[:3]]} gimbal angle at attitude {key[3:]}, deg",
        )
        for key in GIMBAL_KEYS
    ]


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

DEFAULT_GIMBALS = Gimbals(
    [
        [20.0, 10.0, 30.0],
        # phi1 = phi2 = 60 deg about inertial axes 90 deg apart (see presets.attitudes).
        [75.9, 4.3, 45.8],
        [56.5, -3.5, 102.5],
        # Least squares only: three more attitudes, 60 deg rotations on from attitude 3.
        [53.8, 54.0, 121.4],
        [19.0, 63.3, 94.6],
        [144.1, 48.6, 338.9],
    ]
)


@dataclass(frozen=True)
class Params:
    """One whole scenario.  Angles in degrees, noise in arcseconds."""

    gimbals: Gimbals = DEFAULT_GIMBALS
    """The CSM gimbal angles of every attitude (the sliders ``iga1`` .. ``oga6``)."""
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

    def csm_gimbals_deg(self, k: int = 3) -> FloatArray:
        """CSM (IGA, MGA, OGA) of attitudes 1 to ``k``, deg, ``(k, 3)``."""
        return self.gimbals.deg[:k]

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

    def value(self, key: str) -> Any:
        """The value of control ``key`` (a field, or a gimbal slider such as ``"mga2"``)."""
        return self.gimbals.value(key) if key in _GIMBAL_SET else getattr(self, key)

    def values(self) -> dict[str, Any]:
        """Every control's value, by key (the gimbals slider by slider)."""
        out: dict[str, Any] = {}
        for name in FIELDS:
            if name == "gimbals":
                out |= self.gimbals.values()
            else:
                out[name] = getattr(self, name)
        return out

    def with_(self, **changes: Any) -> Params:
        """This scenario with ``changes`` (by control key: a gimbal slider, or a field)."""
        sliders = {k: changes.pop(k) for k in [k for k in changes if k in _GIMBAL_SET]}
        if sliders:
            changes["gimbals"] = changes.get("gimbals", self.gimbals).with_(sliders)
        unknown = set(changes) - _FIELD_SET
        if unknown:
            raise TypeError(f"Params has no control {sorted(unknown)}")
        # A copy with the fields set: what dataclasses.replace does, without calling
        # __init__ for every field (a control's update makes one at every message).
        new = object.__new__(Params)
        new.__dict__.update(self.__dict__, **changes)
        return new


FIELDS = tuple(f.name for f in fields(Params))
_GIMBAL_SET = frozenset(GIMBAL_KEYS)
_FIELD_SET = frozenset(FIELDS)
CONTROL_KEYS = tuple(k for k in Params().values())
"""Every control's key: the gimbal sliders, then the other fields in order."""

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
VIEW_KEYS = frozenset({"attitude", "show_nb", "exaggeration", "closeup"})
"""Keys that change only what is drawn, not the scenario."""
PHYSICS_KEYS = tuple(k for k in CONTROL_KEYS if k not in VIEW_KEYS | set(STAR_KEYS))
"""Keys of the docked scenario (the two-star tab's are :data:`STAR_KEYS`)."""
PHYSICS_FIELDS = tuple(f for f in FIELDS if f not in VIEW_KEYS | set(STAR_KEYS))
"""The fields behind :data:`PHYSICS_KEYS` (``gimbals`` for the eighteen sliders)."""


def changed(old: Params | None, new: Params, names: tuple[str, ...]) -> bool:
    """Whether any of the fields ``names`` differs between ``old`` (None: nothing yet) and
    ``new``."""
    return old is None or any(getattr(old, k) != getattr(new, k) for k in names)
