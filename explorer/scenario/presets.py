"""Teaching presets: whole scenarios with two or three sentences each.

Attitudes are built from the geometry each preset is about (a start attitude,
two inertial rotation axes and two rotation angles) with the ground-truth
simulator, then rounded to the sliders' 0.1 deg.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from solver import DEG
from solver import simulate as sim
from solver.policy import COARSE_ALIGN_MGA, GIMBAL_LOCK_WARN

from .flown import FlownCase, ReadUp, load_flown, load_read_up
from .params import Method, Noise, Params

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
    slug: str
    """The preset's fixed name in links and on the command line (``/preset/<slug>``)."""
    text: str
    changes: dict[str, Any]
    read_up: ReadUp | None = field(default=None, compare=False)
    """A flown coarse alignment the preset starts from (its table is shown with the text)."""
    flown: FlownCase | None = field(default=None, compare=False)
    """Flown readings the preset shows as measured (its table is shown with the text)."""

    def params(self) -> Params:
        return Params().with_(**self.changes)


_NOMINAL = attitudes((20.0, 10.0, 30.0), AXES_90, (60.0, 60.0))
_NO_MISALIGNMENT = {"mis_x": 0.0, "mis_y": 0.0, "mis_z": 0.0}
_ROLL_ONLY = {"mis_x": 0.3, "mis_y": 0.0, "mis_z": 0.0}
"""Mode 2 needs the X axes antiparallel: a misalignment about the docking axis keeps them so."""
APOLLO13 = "Apollo 13, 058:02"
READ_UP = load_read_up()
"""Apollo 13's coarse alignment, read from ``explorer/data/flown/apollo13_058.json`` at run time."""

APOLLO16 = "Apollo 16, 095:23"
"""The one preset that is not simulated: the session shows the crew's readings as measured."""
FLOWN = load_flown()
"""Apollo 16's readings, read from ``explorer/data/flown/apollo16_095.json`` at run time."""
assert FLOWN.docking_index is not None


def flown_sliders(gimbals: npt.NDArray[np.float64]) -> dict[str, float]:
    """The CSM gimbal sliders of each flown attitude (IGA, MGA, OGA radians), to the 0.01 deg
    the crew read: where a simulated scenario starts when a control leaves the preset."""
    g = gimbals / DEG
    g[:, [0, 2]] = np.mod(g[:, [0, 2]], 360.0)
    g[:, 1] = (g[:, 1] + 180.0) % 360.0 - 180.0
    return {
        f"{n}{j + 1}": round(float(g[j, i]), 2)
        for j in range(len(g))
        for i, n in enumerate(("iga", "mga", "oga"))
    }


PRESETS: tuple[Preset, ...] = (
    Preset(
        "Nominal docked alignment",
        "nominal",
        "The LM platform starts 2.6 deg off the CSM's and the readings are exact. The vehicles "
        "are docked exactly as designed, which is the one thing the conventional transfer "
        "assumes, so here it does as well as the eigen vector method: both bring the LM platform "
        "onto the CSM's to a tiny fraction of an arcsec.",
        {**_NOMINAL, **_NO_MISALIGNMENT, "noise": Noise.NONE},
    ),
    Preset(
        "Large navigation-base misalignment",
        "large-misalignment",
        "The LM navigation base is turned 7.1 deg from the nominal docked orientation. The "
        "conventional transfer assumes nominal docking and leaves the LM platform off by exactly "
        "those 7.1 deg; the eigen vector method never uses the docking geometry and is not moved.",
        {**_NOMINAL, "mis_x": 3.0, "mis_y": -4.0, "mis_z": 5.0, "noise": Noise.NONE},
    ),
    Preset(
        "Poor geometry (small phi, small theta)",
        "poor-geometry",
        "The stack turns only about 10 deg between attitudes, about axes 20 deg apart. The eigen "
        "axes are then poorly determined: CDU quantization of the readings becomes a platform "
        "error of arcminutes, and the warnings say why. The conventional transfer needs no "
        "maneuver and is not affected.",
        {
            **attitudes(
                (20.0, 10.0, 30.0), ((0.11, 0.957, -0.269), (0.4, 0.9, -0.1)), (10.0, 12.0)
            ),
            "noise": Noise.CDU,
        },
    ),
    Preset(
        "Mode 2",
        "mode2",
        "Two attitudes and the docked X axis instead of a second eigen axis. The navigation "
        "base is rolled 0.3 deg about the docking axis, so the LM and CSM X axes stay exactly "
        "antiparallel: mode 2 is as good as mode 1 with one maneuver less, and the conventional "
        "transfer is off by the 0.3 deg.",
        {**_NOMINAL, **_ROLL_ONLY, "method": Method.MODE2, "noise": Noise.CDU},
    ),
    Preset(
        "Mode 2, X-axis assumption violated",
        "mode2-tilted",
        "The LM navigation base is tilted 1.8 deg off the docking axis. Mode 2 takes the two X "
        "axes as antiparallel, so the tilt goes straight into its answer and the CSM and LM "
        "disagree on theta; mode 1 is not affected (switch the method to see).",
        {
            **_NOMINAL,
            "method": Method.MODE2,
            "mis_y": 1.5,
            "mis_z": -1.0,
            "noise": Noise.CDU,
        },
    ),
    Preset(
        "CDU-resolution noise",
        "cdu-noise",
        "Every reading is rounded to a whole CDU count, 2^-15 revolution = 39.55 arcsec, as the "
        "Apollo computers read them. With good geometry the platform comes out within a few tens "
        "of arcsec: the accuracy of an optical (AOT) alignment, as the 1969 note claims. The "
        "conventional transfer is off by the 0.30 deg navigation-base misalignment.",
        {**_NOMINAL, "noise": Noise.CDU, "lmp_x": 25.0, "lmp_y": -40.0, "lmp_z": 10.0},
    ),
    Preset(
        "Tunnel flex",
        "tunnel-flex",
        "The docking tunnel flexes 0.3 deg between attitudes, against the method's unstated "
        "assumption of a rigid stack. The CSM and the LM then measure different rotations, the "
        "eigen axes split (drawn exaggerated), and the consistency warnings fire. The eigen "
        "solution loses accuracy; the conventional transfer, one attitude only, does not see "
        "the flex but is off by the misalignment.",
        {**_NOMINAL, "flex": 0.3, "noise": Noise.CDU, "attitude": 2},
    ),
    Preset(
        "Gimbal lock danger",
        "gimbal-lock",
        "At attitude 2 (shown) the middle gimbals read 75 deg. The Apollo computer lit GIMBAL "
        f"LOCK above {GIMBAL_LOCK_WARN / DEG:.0f} deg and forced a coarse align above "
        f"{COARSE_ALIGN_MGA / DEG:.0f}: the formulas still work, but "
        "such a reading is not one to trust, and the warning names it.",
        {
            **attitudes((20.0, 45.0, 30.0), ((0, 0, 1.0), (1.0, 0, 0)), (38.0, 50.0)),
            "noise": Noise.CDU,
            "attitude": 2,
        },
    ),
    Preset(
        APOLLO13,
        "apollo13",
        "Two hours after the oxygen tank exploded, the crew powered up the LM as a lifeboat, "
        "read the CSM's gimbal angles and the docking index, and Houston computed from them the "
        "LM gimbal angles to coarse align the LM platform to: the conventional transfer, "
        "compared in the table with the explorer's. Nobody measured the docking, so the "
        "simulation takes it as nominal; try a few tenths of a degree of misalignment. "
        "**Attitudes 2 and 3 are made up** (no maneuver was flown): they let the eigen vector "
        "method run beside.",
        {
            **attitudes(tuple(READ_UP.csm_gimbals / DEG), AXES_90, (60.0, 60.0)),
            # Attitude 1 as the crew read it, to the DSKY's 0.01 deg (not the sliders' 0.1).
            **flown_sliders(READ_UP.csm_gimbals[None]),
            **_NO_MISALIGNMENT,
            "docking_index": round(READ_UP.docking_index / DEG, 2),
            "lmp_x": 0.0,
            "lmp_y": 0.0,
            "lmp_z": 0.0,
            "method": Method.CONVENTIONAL,
            "noise": Noise.NONE,
        },
        read_up=READ_UP,
    ),
    Preset(
        APOLLO16,
        "apollo16",
        "On the fifth day of Apollo 16, after the LM's P52 had aligned both platforms to the "
        "same REFSMMAT, the crew voiced two simultaneous pairs of CM and LM gimbal angles 39 "
        "minutes apart (095:23:24 and 096:02:20 GET) and read the docking index as minus 3.5. "
        "The eigen vector method was never flown, but these are the readings its mode 2 needs. "
        "Nothing is simulated here: the scene and the numbers are the readings as measured, "
        "solved both ways; moving a gimbal, docking, platform or noise control leaves them for "
        "a simulated scenario.",
        {
            **flown_sliders(FLOWN.csm_gimbals),
            **_NO_MISALIGNMENT,
            "docking_index": round(FLOWN.docking_index / DEG, 2),
            "flex": 0.0,
            "lmp_x": 0.0,
            "lmp_y": 0.0,
            "lmp_z": 0.0,
            "desired_on": False,
            "method": Method.MODE2,
            "x_axis_attitude": FLOWN.x_axis_attitude,
            "noise": Noise.CDU,
            "attitude": 1,
            # The two answers are 0.24 and 0.45 deg turns: drawn x100 their triads separate.
            "exaggeration": 100.0,
        },
        flown=FLOWN,
    ),
)
PRESET_NAMES = tuple(p.name for p in PRESETS)

DEFAULT = Preset(
    "Default",
    "default",
    "a realistic docking, the LM navigation base 0.30 deg from nominal. Each other preset "
    "shows one lesson: where a method does well, and where it breaks.",
    {},
)
"""The opening scenario (every control at its default), a preset like the others."""
CHOICES = (DEFAULT.name, *PRESET_NAMES)
"""The preset selector's options; "(custom)" joins them only once a control leaves one."""


def preset(name: str) -> Preset:
    return DEFAULT if name == DEFAULT.name else next(p for p in PRESETS if p.name == name)


ALL = (DEFAULT, *PRESETS)
BY_SLUG = {p.slug: p for p in ALL}
"""Every preset by its slug (``imu-explorer --preset SLUG``, the link ``/preset/SLUG``)."""


OPENED_PREFIX = "Readings: "
"""The preset selector's option for readings opened in the page: this and the file's name."""


def readings_preset(case: FlownCase) -> Preset:
    """Readings opened from a file as a preset: shown as measured, like Apollo 16's, with
    the sliders where a simulation starts when a control leaves them."""
    if case.lsq:
        method: dict[str, Any] = {"method": Method.LSQ, "lsq_attitudes": len(case.csm_gimbals)}
    elif case.mode == 2:
        method = {"method": Method.MODE2, "x_axis_attitude": case.x_axis_attitude}
    else:
        method = {"method": Method.MODE1}
    index = 0.0 if case.docking_index is None else round(case.docking_index / DEG, 2)
    return Preset(
        f"{OPENED_PREFIX}{case.file}",
        "",
        "Your own readings, as measured: nothing is simulated. The scene and the numbers are "
        "the readings solved both ways, as `imu-solve docked` solves them; moving a gimbal, "
        "docking, platform or noise control leaves them for a simulated scenario.",
        {
            **flown_sliders(case.csm_gimbals),
            **_NO_MISALIGNMENT,
            "docking_index": max(-30.0, min(30.0, index)),
            "flex": 0.0,
            "lmp_x": 0.0,
            "lmp_y": 0.0,
            "lmp_z": 0.0,
            "desired_on": False,
            **method,
            "noise": Noise.CDU,
            "attitude": 1,
            "exaggeration": 100.0,
        },
        flown=case,
    )
