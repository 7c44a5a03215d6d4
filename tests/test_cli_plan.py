"""``imu-solve plan``: output forms, the example, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from helpers.cli import run, write

from solver import DEG
from solver import simulate as sim

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "assets" / "examples" / "plan.json"
DOC = json.loads(EXAMPLE.read_text())


def test_json_has_the_documented_keys_and_tindall_lm_angles(capsys):
    status, out, err = run(capsys, "plan", str(EXAMPLE), "--json")
    assert status == 0 and err == ""
    doc = json.loads(out)
    assert list(doc) == [
        "csm_gimbals_deg",
        "lm_gimbals_deg",
        "phi_deg",
        "theta_deg",
        "predicted_error_arcsec",
        "max_mga_deg",
    ]
    csm, lm = np.array(doc["csm_gimbals_deg"]), np.array(doc["lm_gimbals_deg"])
    assert csm.shape == lm.shape == (3, 3) and len(doc["phi_deg"]) == 2
    np.testing.assert_allclose(csm[0], DOC["csm_gimbals_deg"], atol=1e-9)
    # A common REFSMMAT and index 0: the LM reads IGA + 180, -MGA, 300 - OGA (Tindall).
    tindall = np.stack([csm[:, 0] + 180, -csm[:, 1], 300 - csm[:, 2]], -1)
    np.testing.assert_allclose(np.mod(lm - tindall + 180, 360) - 180, 0, atol=1e-9)
    assert doc["max_mga_deg"] <= 70.0 and doc["predicted_error_arcsec"] < 30.0


def test_display_reads_like_a_pad(capsys):
    status, out, _ = run(capsys, "plan", str(EXAMPLE))
    lines = out.splitlines()
    assert status == 0
    assert lines[0] == "DOCKED ALIGNMENT MANEUVER PLAN  EIGEN VECTOR METHOD  MODE 1  3 ATTITUDES"
    assert [ln.split()[0] for ln in lines[2:5]] == ["1", "2", "3"]
    assert "1 TO 2" in out and "2 TO 3" in out and "PREDICTED 1-SIGMA PLATFORM ERROR" in out


def test_platforms_and_index_are_used(capsys, tmp_path):
    rc = sim.nominal_docking(0.3)  # any rotation will do as a platform
    doc = dict(DOC, mode="lsq", attitudes=4, refsmmat_csm=rc.tolist(), docking_index_deg=2.0)
    doc["refsmmat_lm"] = (sim.nominal_docking(0.35) @ rc).tolist()
    status, out, _ = run(capsys, "plan", write(tmp_path, doc), "--json")
    assert status == 0
    got = json.loads(out)
    b = sim.nav_base_attitudes(np.array(got["csm_gimbals_deg"]) * DEG, rc)
    r = sim.simulate_docked(
        b, refsmmat_csm=rc, refsmmat_lm=np.array(doc["refsmmat_lm"]), docking_index=2.0 * DEG
    )
    np.testing.assert_allclose(r.lm_gimbals / DEG, got["lm_gimbals_deg"], atol=1e-7)


@pytest.mark.parametrize(
    ("change", "text"),
    [
        ({"mode": "LSQ"}, 'Expected `mode` to be 1, 2 or "lsq"'),
        ({"mode": 1.0}, "Expected `mode`"),
        ({"attitudes": 4}, "Expected `attitudes` to be 3 for mode 1"),
        ({"attitudes": "3"}, "Expected `attitudes` to be a whole number"),
        ({"max_mga_deg": 5}, "Expected the start attitude within `max_mga_deg` = 5.00 deg"),
        # The JSON key and degrees (it said `max_mga` ... in radians, got 1.5707963267948966).
        ({"max_mga_deg": 90}, "Expected `max_mga_deg` to be an angle in (0, 90) degrees, got 90"),
        (
            {"max_mga_deg": -1.5},
            "Expected `max_mga_deg` to be an angle in (0, 90) degrees, got -1.5",
        ),
        ({"csm_gimbals_deg": [1, 2]}, "Expected `csm_gimbals_deg`"),
        ({"refsmmat_lm": [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}, "Expected `refsmmat_lm`"),
        ({"ring_angle_deg": 0}, "docking_index_deg"),
        ({"x_axis_attitude": 1}, "Unknown key `x_axis_attitude`"),
    ],
)
def test_bad_input_is_one_line(capsys, tmp_path, change, text):
    status, out, err = run(capsys, "plan", write(tmp_path, dict(DOC, **change)))
    assert status == 1 and out == "" and text in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("section", "argv"),
    [
        ("## Maneuver planner", ["plan", str(EXAMPLE)]),
        ("## Least squares", ["docked", str(ROOT / "assets" / "examples" / "docked_lsq.json")]),
    ],
)
def test_documented_displays_are_what_the_cli_prints(capsys, section, argv):
    readme = (ROOT / "docs" / "least-squares.md").read_text()
    block = readme.split(section, 1)[1].split("\n## ", 1)[0]
    shown = block.split("```sh\n", 1)[1].split("```\n\n```\n", 1)[1].split("```", 1)[0]
    status, out, _ = run(capsys, *argv)
    assert status == 0 and out == shown


def test_about_is_accepted_in_every_command(capsys, tmp_path):
    examples = Path(__file__).resolve().parents[1] / "assets" / "examples"
    for command, name in [
        ("plan", "plan.json"),
        ("stars", "stars.json"),
        ("docked", "docked_mode1.json"),
        ("docked", "docked_lsq.json"),
        ("transfer", "transfer.json"),
    ]:
        doc = json.loads((examples / name).read_text())
        plain = run(capsys, command, write(tmp_path, doc), "--json")
        noted = run(
            capsys, command, write(tmp_path, {**doc, "about": {"note": [1, "x"]}}), "--json"
        )
        assert noted == plain and plain[0] == 0, (command, noted[2])
