"""``imu-solve docked`` with ``"mode": "lsq"``: output forms, the example's truth, errors."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from helpers.cli import run, write

from solver import CDU_COUNT, DEG

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "assets" / "examples" / "docked_lsq.json"
DOC = json.loads(EXAMPLE.read_text())

spec = importlib.util.spec_from_file_location("make_examples", ROOT / "assets" / "make_examples.py")
assert spec and spec.loader
make_examples = importlib.util.module_from_spec(spec)
spec.loader.exec_module(make_examples)


def test_json_has_the_documented_keys_and_recovers_the_truth(capsys):
    status, out, err = run(capsys, "docked", str(EXAMPLE), "--json")
    assert status == 0 and err == ""
    doc = json.loads(out)
    assert list(doc) == ["torquing_deg", "predicted_error_arcsec", "phi_deg", "warnings"]
    _, truth = make_examples.examples()["docked_lsq.json"]
    got = [doc["torquing_deg"][k] for k in "xyz"]
    # Whole CDU counts (39.55 arcsec) in the readings: good to about a count.
    np.testing.assert_allclose(got, truth["torquing_deg"], atol=2 * CDU_COUNT / DEG)
    np.testing.assert_allclose(doc["phi_deg"], truth["phi_deg"], atol=2 * CDU_COUNT / DEG)
    assert 10.0 < doc["predicted_error_arcsec"] < 60.0 and doc["warnings"] == []


def test_display_is_rtcc_style(capsys):
    status, out, _ = run(capsys, "docked", str(EXAMPLE))
    lines = out.splitlines()
    assert status == 0
    assert (
        lines[0]
        == "LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  LEAST SQUARES  5 ATTITUDES"
    )
    assert [ln.split()[:2] for ln in lines[2:5]] == [["X", "OT"], ["Y", "IN"], ["Z", "MI"]]
    assert sum(ln.startswith("  EIGEN AXIS") for ln in lines) == 4
    assert "PREDICTED 1-SIGMA PLATFORM ERROR" in out and "WARNINGS   NONE" in out


def test_x_axis_attitudes_are_shown_and_used(capsys, tmp_path):
    doc = dict(DOC, x_axis_attitudes=[1, 3])
    status, out, _ = run(capsys, "docked", write(tmp_path, doc))
    assert status == 0
    assert "X AXIS  ATT 1" in out and "X AXIS  ATT 3" in out


@pytest.mark.parametrize(
    ("change", "status", "text"),
    [
        ({"csm_gimbals_deg": "x"}, 1, "Expected `csm_gimbals_deg` to be a list of"),
        ({"x_axis_attitudes": [0]}, 1, "Expected `x_axis_attitudes` to be a list of distinct"),
        ({"x_axis_attitudes": [2, 2]}, 1, "Expected `x_axis_attitudes`"),
        ({"x_axis_attitude": 1}, 1, "Unknown key `x_axis_attitude`"),
        ({"refsmmat_csm": np.eye(3).tolist()}, 1, "both or neither"),
        ({"mode": "LSQ"}, 1, 'to be 1, 2 or "lsq", got "LSQ"'),
    ],
)
def test_bad_input_is_one_line(capsys, tmp_path, change, status, text):
    got, out, err = run(capsys, "docked", write(tmp_path, dict(DOC, **change)))
    assert got == status and out == "" and text in err and err.count("\n") == 1


def test_attitude_counts(capsys, tmp_path):
    two = dict(DOC, csm_gimbals_deg=DOC["csm_gimbals_deg"][:2])
    two["lm_gimbals_deg"] = DOC["lm_gimbals_deg"][:2]
    status, _, err = run(capsys, "docked", write(tmp_path, two))
    assert status == 1 and "at least 3 attitudes" in err
    status, _, _ = run(capsys, "docked", write(tmp_path, dict(two, x_axis_attitudes=[1])))
    assert status == 0
    ragged = dict(DOC, lm_gimbals_deg=DOC["lm_gimbals_deg"][:4])
    status, _, err = run(capsys, "docked", write(tmp_path, ragged))
    assert status == 1 and "as many attitudes" in err


def test_degenerate_geometry_exits_3(capsys, tmp_path):
    doc = dict(DOC)
    doc["csm_gimbals_deg"] = [*DOC["csm_gimbals_deg"][:4], DOC["csm_gimbals_deg"][3]]
    doc["lm_gimbals_deg"] = [*DOC["lm_gimbals_deg"][:4], DOC["lm_gimbals_deg"][3]]
    status, out, err = run(capsys, "docked", write(tmp_path, doc))
    assert status == 3 and out == "" and "phi4 = 0.0000 deg" in err
