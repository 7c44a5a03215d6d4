"""No silent wrong answer from a huge angle: one bound, :data:`solver.checks.MAX_ANGLE_DEG`,
for every command and every public function, beyond which an angle is refused (never
reduced), and within which an angle 360 deg k away gives the same answer as its residue.

3600000000000012.0 is exactly 12 mod 360 in float64, but its radians are not: ``transfer``
answered [191.58, -8, 265.14] for it instead of [192, -8, 265], with exit 0.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_cli_hostile import check_line

import solver
from solver import cli
from solver.checks import MAX_ANGLE, MAX_ANGLE_DEG

ARCSEC = solver.ARCSEC
HUGE_DEG = 3600000000000012.0
BOUND_TEXT = f"+-{MAX_ANGLE_DEG:,.0f} degrees"
MODE1_CSM = [[20.0, 10.0, 30.0], [110.0, 10.0, 30.0], [20.0, 10.0, 120.0]]
LSQ_CSM = [[20.0, 10.0, 30.0], [110.0, 10.0, 30.0], [20.0, 10.0, 120.0], [60.0, -20.0, 80.0]]


def run(capsys, tmp_path, command: str, doc: dict) -> tuple[int, str]:
    path = tmp_path / "in.json"
    path.write_text(json.dumps(doc))
    status = cli.main([command, str(path)])
    out, err = capsys.readouterr()
    assert out == ""
    return status, err


def lm_of(csm: list[list[float]]) -> list[list[float]]:
    """Readings of a docked LM with no misalignment (the simulator's), in degrees."""
    truth = solver.simulate.simulate_docked(
        solver.smnb(np.radians(csm)), refsmmat_csm=np.eye(3), refsmmat_lm=np.eye(3)
    )
    return np.degrees(truth.lm_gimbals).tolist()


CASES = [
    ("transfer", {"csm_gimbals_deg": [HUGE_DEG, 8, 3600000000000035.0]}, "csm_gimbals_deg"),
    (
        "transfer",
        {"csm_gimbals_deg": [12, 8, 35], "lm_gimbals_deg": [192, -8, -HUGE_DEG]},
        "lm_gimbals_deg",
    ),
    (
        "transfer",
        {"csm_gimbals_deg": [12, 8, 35], "docking_index_deg": 3.6e12},
        "docking_index_deg",
    ),
    (
        "transfer",
        {"csm_gimbals_deg": [HUGE_DEG, 12, 8], "gimbal_order": "n20"},
        "csm_gimbals_deg",
    ),
    (
        "docked",
        {"csm_gimbals_deg": [[3.6e12, 10, 30], *MODE1_CSM[1:]], "lm_gimbals_deg": lm_of(MODE1_CSM)},
        "csm_gimbals_deg",
    ),
    (
        "docked",
        {
            "mode": "lsq",
            "csm_gimbals_deg": LSQ_CSM,
            "lm_gimbals_deg": [*lm_of(LSQ_CSM)[:3], [1e7, 0, 0]],
        },
        "lm_gimbals_deg",
    ),
    ("plan", {"csm_gimbals_deg": [12, 8, 1000000.5]}, "csm_gimbals_deg"),
    ("plan", {"csm_gimbals_deg": [12, 8, 35], "docking_index_deg": -1e300}, "docking_index_deg"),
    ("dispersion", {"csm_gimbals_deg": [[HUGE_DEG, 8, 35]]}, "csm_gimbals_deg"),
]


@pytest.mark.parametrize(("command", "doc", "key"), CASES, ids=lambda v: str(v)[:30])
def test_every_command_refuses_an_angle_beyond_the_bound(command, doc, key, capsys, tmp_path):
    status, err = run(capsys, tmp_path, command, doc)
    line = check_line(err)
    assert status == cli.EXIT_INPUT, line
    assert f"`{key}`" in line and BOUND_TEXT in line and "refused, not reduced" in line


@pytest.mark.parametrize("turns", [1, 1000, int(MAX_ANGLE_DEG // 360) - 1])
def test_within_the_bound_an_angle_and_its_residue_give_the_same_answer(turns, capsys, tmp_path):
    """The flown relations (IGA_LM = IGA_CSM + 180, MGA_LM = -MGA_CSM, OGA_LM = 300 + index
    - OGA_CSM) are periodic: 12 + 360 k deg must answer as 12 deg does, to a micro-arcsecond."""
    k = 360.0 * turns
    near = json.loads(cli.run(["transfer", "assets/examples/transfer.json", "--json"]))
    path = tmp_path / "far.json"
    path.write_text(json.dumps({"csm_gimbals_deg": [12.0 + k, 8.0, 35.0 - k]}))
    far = json.loads(cli.run(["transfer", str(path), "--json"]))
    diff = (np.subtract(far["lm_gimbals_deg"], near["lm_gimbals_deg"]) + 180) % 360 - 180
    assert np.abs(diff).max() * 3600 < 1e-6
    assert np.allclose(near["lm_gimbals_deg"], [192.0, -8.0, 265.0], atol=1e-9)


def test_the_bound_itself_is_taken_and_answered_to_a_micro_arcsecond(capsys, tmp_path):
    # 1e6 = 280 (mod 360): IGA_LM = 280 + 180 = 100, OGA_LM = 300 + 1e6 = 220 (mod 360).
    path = tmp_path / "in.json"
    path.write_text(json.dumps({"csm_gimbals_deg": [MAX_ANGLE_DEG, 8, -MAX_ANGLE_DEG]}))
    lm = json.loads(cli.run(["transfer", str(path), "--json"]))["lm_gimbals_deg"]
    assert np.abs(np.subtract(lm, [100.0, -8.0, 220.0])).max() * 3600 < 1e-6
    path.write_text(json.dumps({"csm_gimbals_deg": [[MAX_ANGLE_DEG, 10, 30], *MODE1_CSM[1:]]}))
    out = json.loads(cli.run(["dispersion", str(path), "--json", "--cases", "10"]))
    assert out["cases"] == 10


BIG = MAX_ANGLE * (1 + 1e-12)
G3 = np.radians(MODE1_CSM)
LM3 = np.radians(lm_of(MODE1_CSM))
G4 = np.radians(LSQ_CSM)
LM4 = np.radians(lm_of(LSQ_CSM))


def spoiled(g: np.ndarray, value: float) -> np.ndarray:
    g = np.array(g, dtype=float)
    g.reshape(-1)[-1] = value
    return g


LIBRARY = [
    ("csm_gimbals", lambda v: solver.transfer_lm_gimbals(spoiled([12, 8, 35.0], v))),
    ("docking_index", lambda v: solver.transfer_lm_gimbals(G3[0], docking_index=v)),
    ("lm_gimbals", lambda v: solver.transfer_torquing_angles(G3[0], spoiled(LM3[0], v))),
    (
        "csm_gimbals",
        lambda v: solver.transfer_torquing_angles(spoiled(G3[0], v), LM3[0], on_invalid="nan"),
    ),
    ("csm_gimbals", lambda v: solver.docked_torquing_angles(spoiled(G3, v), LM3)),
    ("lm_gimbals", lambda v: solver.docked_torquing_angles(G3, spoiled(LM3, v), on_invalid="nan")),
    ("lm_gimbals", lambda v: solver.docked_least_squares(G4, spoiled(LM4, v))),
    ("csm_gimbals", lambda v: solver.predicted_docked_error(spoiled(G3, -v), LM3)),
    ("csm_gimbals_start", lambda v: solver.plan_docked_maneuvers(spoiled([0.2, 0.1, 0.5], v))),
    ("docking_index", lambda v: solver.plan_docked_maneuvers([0.2, 0.1, 0.5], docking_index=v)),
    (
        "csm_gimbals",
        lambda v: solver.dispersion(solver.DispersionProblem(spoiled(G3, v)), cases=10),
    ),
    ("docking_index", lambda v: solver.simulate.nominal_docking(v)),
    ("gimbals", lambda v: solver.simulate.nav_base_attitudes(spoiled(G3, v), np.eye(3))),
]


@pytest.mark.parametrize(
    ("name", "call"), LIBRARY, ids=[f"{i}-{n}" for i, (n, _) in enumerate(LIBRARY)]
)
def test_every_public_function_refuses_an_angle_beyond_the_bound(name, call):
    with pytest.raises(ValueError, match=f"^Expected `{name}` to be .*within") as info:
        call(BIG)
    assert f"{MAX_ANGLE_DEG:,.0f}" in str(info.value)
    call(MAX_ANGLE * 0.5)  # within it: an answer (or, for the start of a plan, a plan)
