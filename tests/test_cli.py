"""``imu-solve``: outputs on the examples, the JSON forms, and every error path."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers.cli import run, write

from solver import DEG, cli, smnb

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "assets" / "examples"

DOCKED_MODE1 = json.loads((EXAMPLES / "docked_mode1.json").read_text())


def assert_one_line_error(status: int, out: str, err: str, expected_status: int, text: str) -> None:
    assert status == expected_status
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("imu-solve: error: ")
    assert text in err, err
    assert "Traceback" not in err


def test_docked_display_is_rtcc_style(capsys):
    status, out, err = run(capsys, "docked", str(EXAMPLES / "docked_mode1.json"))
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert lines[0] == "LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE 1"
    assert [ln.split()[:2] for ln in lines[2:5]] == [["X", "OT"], ["Y", "IN"], ["Z", "MI"]]
    assert "PHI1" in out and "PHI2" in out and "THETA" in out
    assert "WARNINGS   NONE" in out


def test_docked_json_has_exactly_the_documented_keys(capsys):
    status, out, _ = run(capsys, "docked", str(EXAMPLES / "docked_mode1.json"), "--json")
    doc = json.loads(out)
    assert status == 0
    assert list(doc) == ["torquing_deg", "phi1_deg", "phi2_deg", "theta_deg", "warnings"]
    assert list(doc["torquing_deg"]) == ["x", "y", "z"]
    assert isinstance(doc["phi2_deg"], float) and doc["warnings"] == []


def test_mode2_json_has_null_phi2(capsys):
    status, out, _ = run(capsys, "docked", str(EXAMPLES / "docked_mode2.json"), "--json")
    assert status == 0 and json.loads(out)["phi2_deg"] is None


def test_stars_json_keys(capsys):
    _status, out, _ = run(capsys, "stars", str(EXAMPLES / "stars.json"), "--json")
    doc = json.loads(out)
    assert list(doc) == [
        "torquing_deg",
        "star_angle_present_deg",
        "star_angle_reference_deg",
        "warnings",
    ]


def test_transfer_json_and_display(capsys):
    status, out, _ = run(capsys, "transfer", str(EXAMPLES / "transfer.json"), "--json")
    assert status == 0
    assert json.loads(out) == {"lm_gimbals_deg": pytest.approx([192.0, -8.0, 265.0], abs=1e-9)}
    status, out, _ = run(capsys, "transfer", str(EXAMPLES / "transfer.json"))
    assert "IGA            192.00000" in out


def test_transfer_with_refsmmats(capsys, tmp_path):
    # Different platforms: the LM gimbals must give the same NB attitude as predicted.
    rc = smnb(np.array([10.0, 20.0, 30.0]) * DEG)
    rl = smnb(np.array([-5.0, 15.0, 100.0]) * DEG)
    g = [40.0, 10.0, 70.0]
    doc = {
        "csm_gimbals_deg": g,
        "docking_index_deg": 2.0,
        "refsmmat_csm": rc.tolist(),
        "refsmmat_lm": rl.tolist(),
    }
    _status, out, _ = run(capsys, "transfer", write(tmp_path, doc), "--json")
    lm = np.array(json.loads(out)["lm_gimbals_deg"]) * DEG
    from solver.simulate import nominal_docking

    b_csm = smnb(np.array(g) * DEG) @ rc
    b_lm = nominal_docking(2.0 * DEG) @ b_csm
    np.testing.assert_allclose(smnb(lm) @ rl, b_lm, atol=1e-12)


def test_stdin(capsys, monkeypatch):
    import io

    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(DOCKED_MODE1)))
    status, out, _ = run(capsys, "docked", "-", "--json")
    assert status == 0 and "torquing_deg" in out


@pytest.mark.slow
def test_console_script_and_module_entry_points():
    for cmd in (["imu-solve"], [sys.executable, "-m", "solver"]):
        exe = cmd if cmd[0] != "imu-solve" else [str(Path(sys.executable).parent / "imu-solve")]
        p = subprocess.run(
            [*exe, "docked", "-", "--json"],
            input=json.dumps(DOCKED_MODE1),
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert p.returncode == 0, p.stderr
        assert "torquing_deg" in json.loads(p.stdout)
        bad = subprocess.run(
            [*exe, "docked", "/nonexistent.json"], capture_output=True, text=True, timeout=60
        )
        assert bad.returncode == 1 and bad.stdout == ""
        assert (
            bad.stderr.strip()
            == "imu-solve: error: cannot read /nonexistent.json: No such file or directory"
        )


def test_help_and_version(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "docked" in out and "stars" in out and "transfer" in out and "exit status" in out
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == "imu-solve 0.1.0"


@pytest.mark.parametrize(
    ("argv", "text"),
    [
        (["--json"], "the following arguments are required: COMMAND"),
        (["docked"], "the following arguments are required: FILE"),
        (["solve", "x.json"], "invalid choice: 'solve'"),
        (["docked", "x.json", "--frobnicate"], "unrecognized arguments: --frobnicate"),
    ],
)
def test_usage_errors(capsys, argv, text):
    assert_one_line_error(*run(capsys, *argv), 2, text)


def test_unreadable_inputs(capsys, tmp_path):
    assert_one_line_error(*run(capsys, "docked", str(tmp_path)), 1, "cannot read")
    p = tmp_path / "latin1.json"
    p.write_bytes(b'{"mode": "\xe9"}')
    assert_one_line_error(*run(capsys, "docked", str(p)), 1, "it is not UTF-8 text")
    assert_one_line_error(
        *run(capsys, "docked", write(tmp_path, "{not json")),
        1,
        "is not valid JSON: Expecting property name",
    )
    assert_one_line_error(*run(capsys, "docked", write(tmp_path, "")), 1, "is not valid JSON")


def doc_with(**changes: object) -> dict:
    d = dict(DOCKED_MODE1)
    d.update(changes)
    return {k: v for k, v in d.items() if v is not ...}


@pytest.mark.parametrize(
    ("doc", "text"),
    [
        ([1, 2], "Expected the docked input to be a JSON object, got a list of 2"),
        (doc_with(foo=1), "Unknown key `foo` in the docked input"),
        (doc_with(csm_gimbals_deg=...), "Expected key `csm_gimbals_deg` in the docked input"),
        (doc_with(mode=3), 'Expected `mode` to be 1, 2 or "lsq", got 3'),
        (doc_with(mode=True), 'Expected `mode` to be 1, 2 or "lsq", got true'),
        (doc_with(mode="1"), 'Expected `mode` to be 1, 2 or "lsq", got "1"'),
        (doc_with(x_axis_attitude=1), "Expected `x_axis_attitude` only with mode 2"),
        (
            doc_with(csm_gimbals_deg=[[0, 0, 0]] * 2),
            "Expected `csm_gimbals_deg` to be a list of 3 attitudes [IGA, MGA, OGA] in degrees for mode 1, got a list of 2",
        ),
        (
            doc_with(lm_gimbals_deg=[[0, 0, "1"]] * 3),
            "Expected `lm_gimbals_deg` to be a list of 3 attitudes",
        ),
        (doc_with(lm_gimbals_deg=[[0, 0, True]] * 3), "Expected `lm_gimbals_deg`"),
        (doc_with(lm_gimbals_deg=[[0, 0, None]] * 3), "null"),
        (
            doc_with(refsmmat_csm=np.eye(3).tolist()),
            "Expected `refsmmat_csm` and `refsmmat_lm_desired` both or neither, got only `refsmmat_csm`",
        ),
        (
            doc_with(
                refsmmat_csm=(np.eye(3) * 1.1).tolist(), refsmmat_lm_desired=np.eye(3).tolist()
            ),
            "Expected `refsmmat_csm` to be a rotation matrix",
        ),
        (
            doc_with(refsmmat_csm=[[1, 0], [0, 1]], refsmmat_lm_desired=np.eye(3).tolist()),
            "Expected `refsmmat_csm` to be a 3x3 rotation matrix as a list of 3 rows of 3 numbers",
        ),
    ],
)
def test_docked_input_errors(capsys, tmp_path, doc, text):
    assert_one_line_error(*run(capsys, "docked", write(tmp_path, doc)), 1, text)


def test_mode2_x_axis_errors(capsys, tmp_path):
    d = json.loads((EXAMPLES / "docked_mode2.json").read_text())
    d["x_axis_attitude"] = 3
    assert_one_line_error(
        *run(capsys, "docked", write(tmp_path, d)),
        1,
        "Expected `x_axis_attitude` to be 1 or 2, got 3",
    )


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_non_finite_json_numbers(capsys, tmp_path, token):
    text = json.dumps(DOCKED_MODE1).replace(str(DOCKED_MODE1["csm_gimbals_deg"][0][0]), token, 1)
    assert token in text
    assert_one_line_error(
        *run(capsys, "docked", write(tmp_path, text)), 1, "every value must be finite"
    )


def test_degenerate_geometry_exit_status(capsys, tmp_path):
    d = doc_with(csm_gimbals_deg=[[10, 5, 20], [10, 5, 20], [40, 5, 20]])
    assert_one_line_error(
        *run(capsys, "docked", write(tmp_path, d)), 3, "degenerate geometry: phi1 = 0.0000 deg"
    )


@pytest.mark.parametrize(
    ("doc", "text"),
    [
        (
            {"stars_present": [[1, 0, 0], [0, 1, 0]], "stars_reference": [[1, 0, 0], [0, 1, 0]]},
            "Expected key `m_r_ds`",
        ),
        (
            {
                "stars_present": [[1, 0, 0]],
                "stars_reference": [[1, 0, 0], [0, 1, 0]],
                "m_r_ds": np.eye(3).tolist(),
            },
            "Expected `stars_present` to be two star vectors as a list of 2 lists of 3 numbers, got a list of 1",
        ),
        (
            {
                "stars_present": [[0, 0, 0], [0, 1, 0]],
                "stars_reference": [[1, 0, 0], [0, 1, 0]],
                "m_r_ds": np.eye(3).tolist(),
            },
            "Expected `stars_present` to hold nonzero star direction vectors",
        ),
        (
            {
                "stars_present": [[1, 0, 0], [0, 1, 0]],
                "stars_reference": [[1, 0, 0], [0, 1, 0]],
                "m_r_ds": np.eye(3).tolist(),
                "extra": 0,
            },
            "Unknown key `extra` in the stars input",
        ),
    ],
)
def test_stars_input_errors(capsys, tmp_path, doc, text):
    assert_one_line_error(*run(capsys, "stars", write(tmp_path, doc)), 1, text)


def test_stars_degenerate(capsys, tmp_path):
    doc = {
        "stars_present": [[1, 0, 0], [1, 0, 0]],
        "stars_reference": [[1, 0, 0], [1, 0, 0]],
        "m_r_ds": np.eye(3).tolist(),
    }
    assert_one_line_error(
        *run(capsys, "stars", write(tmp_path, doc)),
        3,
        "degenerate geometry: the sighted stars are 0.0000 deg apart",
    )
    # Sighted 90 deg apart, catalogued 0.05 deg apart: the catalogued pair is named, with
    # its own angle and sine (it was reported with the sighted pair's 90 deg).
    sin = float(np.sin(np.radians(0.05)))
    doc = {
        **doc,
        "stars_present": [[0, 0, 1], [0, 1, 0]],
        "stars_reference": [[1, 0, 0], [1, sin, 0]],
    }
    assert_one_line_error(
        *run(capsys, "stars", write(tmp_path, doc)),
        3,
        "degenerate geometry: the catalogued stars are 0.0500 deg apart (sin = 8.73e-04 < 0.001)",
    )


@pytest.mark.parametrize(
    ("doc", "text"),
    [
        (
            {"csm_gimbals_deg": [1, 2]},
            "Expected `csm_gimbals_deg` to be [IGA, MGA, OGA] in degrees, got a list of 2",
        ),
        (
            {"csm_gimbals_deg": [1, 2, 3], "docking_index_deg": "0"},
            "Expected `docking_index_deg` to be a number of degrees, got str",
        ),
        (
            {"csm_gimbals_deg": [1, 2, 3], "refsmmat_lm": np.eye(3).tolist()},
            "both or neither, got only `refsmmat_lm`",
        ),
        ({"csm_gimbals_deg": [1, 2, 3], "ring": 0}, "Unknown key `ring` in the transfer input"),
    ],
)
def test_transfer_input_errors(capsys, tmp_path, doc, text):
    assert_one_line_error(*run(capsys, "transfer", write(tmp_path, doc)), 1, text)


def test_warnings_are_printed(capsys, tmp_path):
    d = doc_with(csm_gimbals_deg=[[10, 75, 20], [40, 75, 20], [40, 60, 50]])
    # LM readings inconsistent with these CSM ones: the disagreement warnings must show.
    status, out, _ = run(capsys, "docked", write(tmp_path, d))
    assert status == 0
    assert "|MGA| = 75.00 deg" in out and "disagree" in out
    status, out, _ = run(capsys, "docked", write(tmp_path, d), "--json")
    assert any("GIMBAL LOCK" in w for w in json.loads(out)["warnings"])


def test_accuracy_command_json(capsys):
    status, out, err = run(capsys, "accuracy", "--cases", "940", "--json", "--seed", "2")
    assert status == 0 and err == ""
    doc = json.loads(out)
    assert list(doc) == ["mode1", "mode2", "conventional"]
    assert len(doc["mode1"]) == len(doc["mode2"]) == 20
    assert all(c["predicted_arcsec"] > 0 for c in doc["mode1"])


@pytest.mark.slow
def test_accuracy_command_table_plot_and_gauss(capsys, tmp_path):
    png = tmp_path / "acc.png"
    status, out, _ = run(
        capsys, "accuracy", "--cases", "470", "--noise", "gauss:10", "--plot", str(png)
    )
    assert status == 0
    assert "MODE 1" in out and "MODE 2" in out and "CONVENTIONAL TRANSFER" in out
    assert "Gaussian, sigma = 10 arcsec" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("argv", "status", "text"),
    [
        (
            ["accuracy", "--noise", "gauss:abc"],
            2,
            "--noise: Expected the noise to be 'cdu' or 'gauss:SIGMA_ARCSEC'",
        ),
        (["accuracy", "--cases", "0"], 2, "expected 1 to 1,000,000,000 cases, got 0"),
        (["accuracy", "--cases", "many"], 2, "expected a whole number of cases"),
        (
            ["accuracy", "--cases", "47", "--plot", "/nonexistent/dir/x.png"],
            2,
            "argument --plot: cannot write /nonexistent/dir/x.png",
        ),
    ],
)
def test_accuracy_command_errors(capsys, argv, status, text):
    assert_one_line_error(*run(capsys, *argv), status, text)


def test_docked_display_carries_the_predicted_error(capsys):
    from solver import ARCSEC, predicted_docked_error
    from solver.jsonio import read_docked

    status, out, _ = run(capsys, "docked", str(EXAMPLES / "docked_mode1.json"))
    problem = read_docked(DOCKED_MODE1)
    pred = predicted_docked_error(problem.csm_gimbals, problem.lm_gimbals)
    m = re.search(
        r"PREDICTED 1-SIGMA PLATFORM ERROR +([\d.]+) ARCSEC \(CDU-QUANTIZED READINGS\)", out
    )
    assert status == 0 and m
    assert float(m.group(1)) == pytest.approx(float(pred.total) / ARCSEC, abs=0.06)
