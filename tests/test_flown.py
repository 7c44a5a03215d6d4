"""Apollo's flown conventions: the docking index as the crews read it, and the DSKY's order.

The reference values are the crews' own numbers from the air-to-ground transcripts
(kept in each file's ``about``), the simulator's truth, and the published docked
relations; none comes from this code's output.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers.scenarios import single_case, wrap

import solver
from solver import DEG, cli
from solver import simulate as sim
from solver.rotations import random_rotations, rotation_about

ROOT = Path(__file__).resolve().parents[1]
FLOWN = ROOT / "explorer" / "data" / "flown"
EXAMPLES = ROOT / "assets" / "examples"


def solve(capsys, command: str, doc: dict, tmp_path: Path) -> dict:
    p = tmp_path / "in.json"
    p.write_text(json.dumps(doc))
    status = cli.main([command, str(p), "--json"])
    out, err = capsys.readouterr()
    assert status == 0, err
    return json.loads(out)


def angle_diff_deg(a, b) -> np.ndarray:
    return np.abs(wrap((np.asarray(a, float) - np.asarray(b, float)) * DEG)) / DEG


def test_apollo13_coarse_align_reproduces_the_crews_lm_angles():
    """058:02 GET: CSM 355.57, 167.78, 351.87 and index "minus 2.0" gave LM 302.43, 347.78, 008.13."""
    path = FLOWN / "apollo13_058.json"
    doc = json.loads(path.read_text())
    p = subprocess.run(
        [sys.executable, "-m", "solver", "transfer", str(path), "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    lm = json.loads(p.stdout)["lm_gimbals_deg"]
    assert doc["about"]["lm_entered_n20"] == [302.43, 347.78, 8.13]
    # The crew worked to 0.01 deg: our answer rounds to theirs.
    assert np.round(lm, 2).tolist() == doc["about"]["lm_entered_n20"]
    # In N20 order and DSKY range, as the crew read them.
    assert all(0.0 <= v < 360.0 for v in lm)


def test_apollo17_coarse_align_reproduces_the_crews_lm_angles(capsys, tmp_path):
    """109:09 GET: CSM 000.32, 104.40, 359.55, index +1.2, LM 300.88, "284", 000.45."""
    doc = json.loads((FLOWN / "apollo17_109.json").read_text())
    roll, pitch, yaw = solve(capsys, "transfer", doc, tmp_path)["lm_gimbals_deg"]
    want_roll, want_pitch, want_yaw = doc["about"]["lm_entered_n20"]
    assert angle_diff_deg(roll, want_roll) < 0.005
    assert angle_diff_deg(yaw, want_yaw) < 0.005
    assert int(pitch) == want_pitch == 284  # spoken only as "284"


@pytest.mark.parametrize("name", ["apollo13_058.json", "apollo17_109.json"])
def test_the_memos_sign_is_off_by_twice_the_index(capsys, tmp_path, name):
    """The index typed with the 1968 memo's sign misses the crew's roll by 2 |index|."""
    doc = json.loads((FLOWN / name).read_text())
    index = doc["docking_index_deg"]
    doc["docking_index_deg"] = -index
    roll = solve(capsys, "transfer", doc, tmp_path)["lm_gimbals_deg"][0]
    off = angle_diff_deg(roll, doc["about"]["lm_entered_n20"][0])
    assert off == pytest.approx(2 * abs(index), abs=0.01)


def test_the_flown_sign_against_the_simulator(rng):
    """The simulator, built physically, docks with OGA_LM = 300 + index - OGA_CSM."""
    n = 200
    g = np.stack([rng.uniform(0, 360, n), rng.uniform(-80, 80, n), rng.uniform(0, 360, n)], -1)
    index = rng.uniform(-5, 5, n)
    r = random_rotations(rng, (n,))
    b = sim.nav_base_attitudes(g * DEG, r)[:, None]
    truth = sim.simulate_docked(b, refsmmat_csm=r, refsmmat_lm=r, docking_index=index * DEG)
    predicted = solver.transfer_lm_gimbals(g * DEG, docking_index=index * DEG)
    np.testing.assert_allclose(wrap(predicted - truth.lm_gimbals[:, 0]), 0, atol=1e-11)
    assert np.all(angle_diff_deg(truth.lm_gimbals[:, 0, 2] / DEG, 300 + index - g[:, 2]) < 1e-9)


def test_ring_angle_deg_is_refused_with_its_replacement(capsys, tmp_path):
    for command, doc in (
        ("transfer", {"csm_gimbals_deg": [1, 2, 3], "ring_angle_deg": 2.0}),
        (
            "docked",
            {**json.loads((EXAMPLES / "docked_mode1.json").read_text()), "ring_angle_deg": 0},
        ),
    ):
        p = tmp_path / "in.json"
        p.write_text(json.dumps(doc))
        status = cli.main([command, str(p)])
        out, err = capsys.readouterr()
        assert status == 1 and out == "" and err.count("\n") == 1
        assert "`docking_index_deg`" in err and "as the crew read it" in err


def test_unknown_gimbal_order_is_refused(capsys, tmp_path):
    p = tmp_path / "in.json"
    p.write_text(json.dumps({"csm_gimbals_deg": [1, 2, 3], "gimbal_order": "n22"}))
    assert cli.main(["transfer", str(p)]) == 1
    _out, err = capsys.readouterr()
    assert 'Expected `gimbal_order` to be "iga_mga_oga" or "n20", got "n22"' in err


def to_n20(triples) -> list:
    """(IGA, MGA, OGA) -> (OGA, IGA, MGA), written out by hand."""
    return [[t[2], t[0], t[1]] for t in triples]


@pytest.mark.parametrize(
    "name", ["docked_mode1.json", "docked_mode2.json", "docked_refsmmat.json", "docked_lsq.json"]
)
def test_docked_input_in_n20_order_solves_the_same(capsys, tmp_path, name):
    doc = json.loads((EXAMPLES / name).read_text())
    n20 = {
        **doc,
        "gimbal_order": "n20",
        "csm_gimbals_deg": to_n20(doc["csm_gimbals_deg"]),
        "lm_gimbals_deg": to_n20(doc["lm_gimbals_deg"]),
    }
    assert solve(capsys, "docked", n20, tmp_path) == solve(capsys, "docked", doc, tmp_path)


def test_transfer_round_trip_through_n20(capsys, tmp_path, rng):
    for _ in range(20):
        g = [rng.uniform(0, 360), rng.uniform(-80, 80), rng.uniform(0, 360)]
        index = rng.uniform(-5, 5)
        lib = solve(
            capsys, "transfer", {"csm_gimbals_deg": g, "docking_index_deg": index}, tmp_path
        )
        n20 = solve(
            capsys,
            "transfer",
            {"csm_gimbals_deg": to_n20([g])[0], "docking_index_deg": index, "gimbal_order": "n20"},
            tmp_path,
        )
        # The same angles, in N20's places and the DSKY's 0-360 range.
        want = np.mod(to_n20([lib["lm_gimbals_deg"]])[0], 360)
        np.testing.assert_allclose(angle_diff_deg(n20["lm_gimbals_deg"], want), 0, atol=1e-9)
        assert all(0 <= v < 360 for v in n20["lm_gimbals_deg"])
        # Reading the output back as LM readings: the LM platform is where it should be.
        back = solve(
            capsys,
            "transfer",
            {
                "csm_gimbals_deg": to_n20([g])[0],
                "lm_gimbals_deg": n20["lm_gimbals_deg"],
                "docking_index_deg": index,
                "gimbal_order": "n20",
            },
            tmp_path,
        )
        assert max(abs(v) for v in back["torquing_deg"].values()) < 1e-9


@pytest.mark.parametrize("lm_offset_deg", [0.5, 40.0, 170.0])
def test_transfer_torquing_angles_against_the_simulators_truth(
    capsys, tmp_path, rng, lm_offset_deg
):
    """Readings of a nominally docked stack: the CLI's torquing angles are the true ones."""
    rc = random_rotations(rng)
    rl = rotation_about(rng.normal(size=3), lm_offset_deg * DEG) @ rc
    rd = random_rotations(rng)  # a desired LM REFSMMAT anywhere
    index = rng.uniform(-5, 5)
    truth = sim.simulate_docked(
        random_rotations(rng)[None],
        refsmmat_csm=rc,
        refsmmat_lm=rl,
        refsmmat_lm_desired=rd,
        docking_index=index * DEG,
    )
    doc = {
        "csm_gimbals_deg": (truth.csm_gimbals[0] / DEG).tolist(),
        "lm_gimbals_deg": (truth.lm_gimbals[0] / DEG).tolist(),
        "docking_index_deg": index,
        "refsmmat_csm": rc.tolist(),
        "refsmmat_lm": rd.tolist(),
    }
    out = solve(capsys, "transfer", doc, tmp_path)
    t = np.array([out["torquing_deg"][k] for k in "xyz"]) * DEG
    torqued = solver.torque_platform(rl, t)
    assert solver.platform_error(torqued, rd) < 1e-9
    want = sim.true_torquing_angles(rl, rd)
    np.testing.assert_allclose(wrap(t - want), 0, atol=1e-9)
    assert list(out) == ["lm_gimbals_deg", "torquing_deg", "warnings"]


@pytest.mark.parametrize("mode", [1, "lsq"])
def test_docked_with_an_index_gives_the_conventional_solution_and_the_difference(
    capsys, tmp_path, mode
):
    """Exact readings: the conventional transfer is off by exactly the misalignment."""
    mis = np.array([0.2, -0.25, 0.1])
    s = single_case(misalignment_deg=tuple(mis), docking_index=-3.5 * DEG)
    r = s.readings
    doc = {
        "csm_gimbals_deg": (r.csm_gimbals / DEG).tolist(),
        "lm_gimbals_deg": (r.lm_gimbals / DEG).tolist(),
        "docking_index_deg": -3.5,
        "mode": mode,
    }
    out = solve(capsys, "docked", doc, tmp_path)
    conv = out["conventional"]
    t = np.array([conv["torquing_deg"][k] for k in "xyz"]) * DEG
    residual = solver.platform_error(
        solver.torque_platform(r.refsmmat_lm, t), r.refsmmat_lm_desired
    )
    assert residual / solver.ARCSEC == pytest.approx(np.linalg.norm(mis) * 3600, rel=1e-6)
    # The eigen solution is exact here, so the difference is the misalignment too.
    assert conv["difference_arcsec"] == pytest.approx(np.linalg.norm(mis) * 3600, rel=1e-6)
    # Without the index the output keeps exactly its documented keys.
    del doc["docking_index_deg"]
    assert "conventional" not in solve(capsys, "docked", doc, tmp_path)


def test_docked_display_shows_the_comparison(capsys):
    status = cli.main(["docked", str(FLOWN / "apollo16_095.json")])
    out, err = capsys.readouterr()
    assert status == 0, err
    assert "CONVENTIONAL TRANSFER FROM ATTITUDE 1" in out
    assert "DOCKING INDEX   -3.50 DEG" in out
    assert "EIGEN MINUS CONVENTIONAL" in out


def test_apollo16_readings_through_both_methods(capsys, tmp_path):
    """Apollo 16, 095:23 and 096:02 GET: the file solves; the eigen answer is the note's own
    (tests/literal.py, section 4 line by line) and the conventional one follows from the
    published docked relations."""
    from helpers import literal

    doc = json.loads((FLOWN / "apollo16_095.json").read_text())
    out = solve(capsys, "docked", doc, tmp_path)
    # N20 (roll, pitch, yaw) = (OGA, IGA, MGA), converted by hand.
    csm = np.array([[g[1], g[2], g[0]] for g in doc["csm_gimbals_deg"]]) * DEG
    lm = np.array([[g[1], g[2], g[0]] for g in doc["lm_gimbals_deg"]]) * DEG
    lit = literal.docked(csm, lm, mode=2)
    got = np.array([out["torquing_deg"][k] for k in "xyz"]) * DEG
    np.testing.assert_allclose(got, lit["torquing"], atol=1e-12)
    assert out["phi1_deg"] == pytest.approx(lit["phi1"] / DEG, abs=1e-9)
    assert out["theta_deg"] == pytest.approx(lit["theta"] / DEG, abs=1e-9)
    # Conventional: the LM angles the published relations predict from the CSM's (index as
    # read), against those the LM read; A1 = SMNB(predicted)^T SMNB(read).
    i, m, o = csm[0] / DEG
    predicted = np.array([i + 180, -m, 300 + doc["docking_index_deg"] - o]) * DEG
    want = literal.extract(literal.smnb(predicted).T @ literal.smnb(lm[0]))
    conv = np.array([out["conventional"]["torquing_deg"][k] for k in "xyz"]) * DEG
    np.testing.assert_allclose(conv, want, atol=1e-12)
    # Only 6.5 deg between the readings: the method warns that phi1 is small.
    assert out["phi1_deg"] == pytest.approx(6.48, abs=0.01)
    assert any("phi1" in w and "below 30 deg" in w for w in out["warnings"])
