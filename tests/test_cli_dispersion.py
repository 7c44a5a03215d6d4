"""``imu-solve dispersion``: a plan as its input, its output keys, hostile input and flags,
the progress bar on a terminal and the refusal of --scheduler without Dask."""

from __future__ import annotations

import json
import os
import pty
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_cli_hostile import check_line

from solver import cli

ROOT = Path(__file__).resolve().parents[1]
EXE = str(Path(sys.executable).parent / "imu-solve")
PLAN_INPUT = str(ROOT / "assets" / "examples" / "plan.json")


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    """What `imu-solve plan --json` writes for the example, as a file."""
    text = cli.run(["plan", PLAN_INPUT, "--json"])
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(text)
    return path


def test_a_plan_is_an_input_as_it_stands(plan_file, capsys):
    plan = json.loads(plan_file.read_text())
    assert {"lm_gimbals_deg", "phi_deg", "predicted_error_arcsec"} <= set(plan)
    out = json.loads(cli.run(["dispersion", str(plan_file), "--cases", "3000", "--json"]))
    assert out["cases"] == 3000 and out["seed"] == 1969
    assert list(out["methods"]) == ["mode1", "lsq", "conventional"]  # all that fit 3
    keys = {
        "solved", "rms_arcsec", "mean_arcsec", "p50_arcsec", "p90_arcsec", "p99_arcsec",
        "p999_arcsec", "max_arcsec", "exceed", "predicted_arcsec", "refused",
    }  # fmt: skip
    for m in out["methods"].values():
        assert set(m) == keys
        assert [e["threshold_arcsec"] for e in m["exceed"]] == [30, 60, 120]
        for e in m["exceed"]:
            assert e["ci95"][0] <= e["p"] <= e["ci95"][1]
        assert m["p50_arcsec"] <= m["p90_arcsec"] <= m["p99_arcsec"] <= m["p999_arcsec"]
        assert m["p999_arcsec"] <= m["max_arcsec"] * 1.006
    # The planner predicted its plan's error; the study predicts it at the nominal case.
    assert out["methods"]["mode1"]["predicted_arcsec"] == pytest.approx(
        plan["predicted_error_arcsec"], rel=1e-3
    )
    # And the cases bear it out (3000 cases: the RMS to a few per cent).
    assert out["methods"]["mode1"]["rms_arcsec"] == pytest.approx(
        plan["predicted_error_arcsec"], rel=0.06
    )
    text = cli.run(["dispersion", str(plan_file), "--cases", "3000"])
    assert text.startswith("DISPERSION OF A DOCKED ALIGNMENT PLAN  3 ATTITUDES  3,000 CASES")
    assert "CONVENTIONAL" in text and "> 60 ARCSEC" in text


def test_the_seed_and_the_inputs_change_the_answer(plan_file, tmp_path):
    a = cli.run(["dispersion", str(plan_file), "--cases", "500", "--json", "--seed", "1"])
    b = cli.run(["dispersion", str(plan_file), "--cases", "500", "--json", "--seed", "1"])
    c = cli.run(["dispersion", str(plan_file), "--cases", "500", "--json", "--seed", "2"])
    assert a == b != c
    doc = json.loads(plan_file.read_text())
    doc.update(
        methods=["conventional"],
        misalignment_sigma_deg=[0, 0, 0],
        docking_index_sigma_deg=0,
        noise={"gauss_arcsec": 1},
        thresholds_arcsec=[5],
    )
    p = tmp_path / "quiet.json"
    p.write_text(json.dumps(doc))
    out = json.loads(cli.run(["dispersion", str(p), "--cases", "2000", "--json"]))
    conv = out["methods"]["conventional"]
    # Nothing but 1-arcsec reading noise left: the transfer's error is sigma sqrt(6).
    assert conv["rms_arcsec"] == pytest.approx(6**0.5, rel=0.05)
    assert list(out["methods"]) == ["conventional"]


HOSTILE = [
    ({}, "Expected key `csm_gimbals_deg`"),
    ({"csm_gimbals_deg": []}, "csm_gimbals_deg"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 7}, "at most 6 attitudes"),
    ({"csm_gimbals_deg": [[1, 2]]}, "csm_gimbals_deg"),
    ({"csm_gimbals_deg": [[1, 2, "x"]] * 3}, "csm_gimbals_deg"),
    ({"csm_gimbals_deg": [[1, 2, 1e300]] * 3}, "1,000,000 degrees"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "thresholds_arcsec": [5e-324]}, "thresholds_arcsec"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "bogus": 1}, "Unknown key `bogus`"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "methods": ["mode2"]}, 'method "mode2"'),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "methods": []}, "methods"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "methods": ["lsq", "lsq"]}, "once"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "methods": ["magic"]}, "methods"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "methods": "mode1"}, "methods"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "x_axis_attitude": 3}, "x_axis_attitude"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "x_axis_attitude": True}, "x_axis_attitude"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "misalignment_sigma_deg": [1, 2]}, "misalignment"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "misalignment_sigma_deg": [-1, 0, 0]}, "from 0"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "lm_platform_offset_deg": 181}, "0 to 180"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "lm_platform_offset_deg": "5"}, "offset"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "noise": "gauss"}, "noise"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "noise": {"gauss_arcsec": 0}}, "gauss_arcsec"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "noise": {"gauss_arcsec": 1, "x": 2}}, "noise"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "flex_sigma_deg": -0.1}, "flex_sigma_deg"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "docking_index_deg": 400}, "docking_index_deg"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "docking_index_sigma_deg": 11}, "docking_index"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "thresholds_arcsec": [0]}, "thresholds"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "thresholds_arcsec": [1e9]}, "thresholds"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "thresholds_arcsec": 60}, "thresholds"),
    ({"csm_gimbals_deg": [[1, 2, 3]] * 3, "thresholds_arcsec": [1] * 21}, "at most 20"),
    ([1, 2, 3], "JSON object"),
]


@pytest.mark.parametrize(("doc", "says"), HOSTILE)
def test_hostile_input_gets_one_line_and_status_1(doc, says, tmp_path, capsys):
    p = tmp_path / "in.json"
    p.write_text(json.dumps(doc))
    status = cli.main(["dispersion", str(p), "--cases", "10"])
    out, err = capsys.readouterr()
    line = check_line(err, out)
    assert status == cli.EXIT_INPUT, line
    assert says in line, line


def test_unreadable_input_gets_status_1(tmp_path, capsys):
    p = tmp_path / "in.json"
    p.write_text('{"csm_gimbals_deg": [[1, 2, 3]], "csm_gimbals_deg": [[1, 2, 3]]}')
    assert cli.main(["dispersion", str(p)]) == cli.EXIT_INPUT
    assert "Duplicate key" in check_line(*reversed(capsys.readouterr()))
    assert cli.main(["dispersion", str(tmp_path / "none.json")]) == cli.EXIT_INPUT
    check_line(*reversed(capsys.readouterr()))


@pytest.mark.parametrize(
    "flags",
    [
        ["--cases", "0"],
        ["--cases", "many"],
        ["--seed", "-1"],
        ["--scheduler", "localhost:8786"],
        ["--scheduler", "local:0"],
        ["--scheduler", "local:65"],
        ["--plot", "out.txt"],
        ["--bogus"],
    ],
)
def test_bad_flags_get_status_2(flags, plan_file, capsys):
    assert cli.main(["dispersion", str(plan_file), *flags]) == cli.EXIT_USAGE
    check_line(*reversed(capsys.readouterr()))


def test_scheduler_without_dask_says_how_to_install_it(plan_file, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    status = cli.main(["dispersion", str(plan_file), "--scheduler", "local:2"])
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_USAGE
    assert "pip install 'imu-alignment[cluster]'" in line and "uv sync --extra cluster" in line


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line(plan_file, capsys):
    pytest.importorskip("distributed")
    status = cli.main(
        [
            "dispersion",
            str(plan_file),
            "--scheduler",
            "tcp://127.0.0.1:9",
            "--scheduler-timeout",
            "1",
        ]
    )
    line = check_line(*reversed(capsys.readouterr()))
    assert status == cli.EXIT_UNAVAILABLE  # 69: a service is unavailable
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in line


@pytest.mark.slow
def test_a_progress_bar_on_a_terminal(plan_file):
    lead, follow = pty.openpty()
    proc = subprocess.Popen(
        [EXE, "dispersion", str(plan_file), "--cases", "40000", "--json"],
        stdout=subprocess.PIPE,
        stderr=follow,
    )
    os.close(follow)
    seen = b""
    while True:
        try:
            chunk = os.read(lead, 4096)
        except OSError:  # the other end closed
            break
        if not chunk:
            break
        seen += chunk
    out, _ = proc.communicate(timeout=120)
    os.close(lead)
    assert proc.returncode == 0
    bar = seen.decode()
    assert "40000/40000 cases" in bar and "cases/s  ETA" in bar, bar[-500:]  # tqdm's bar
    assert bar.count("\r") >= 2  # it moved: one update per block (two blocks)
    assert json.loads(out)["cases"] == 40000


@pytest.mark.skipif(os.cpu_count() == 1, reason="worker processes need two cores")
@pytest.mark.slow
def test_ctrl_c_ends_a_local_study_and_its_worker_processes(plan_file):
    import signal

    from test_cli_signals import children, gone, reap

    proc = subprocess.Popen(
        [EXE, "dispersion", str(plan_file), "--cases", "100000000"],  # worker processes
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        end = time.monotonic() + 60
        while len(workers := children(proc.pid)) < 2 and time.monotonic() < end:
            time.sleep(0.05)
        assert len(workers) == 2, "the study started no worker processes"
        time.sleep(0.5)  # the workers are running blocks
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        reap(proc)
    assert proc.returncode == cli.EXIT_INTERRUPTED
    assert out == "" and err == "imu-solve: interrupted\n"
    assert gone(workers)


@pytest.mark.slow  # 10^5 cases, as the page shows them: about 15 s on two busy cores
def test_the_page_shows_what_the_cli_prints(plan_file):
    page = (ROOT / "docs" / "dispersion.md").read_text()
    shown = page.split("```\nDISPERSION", 1)[1].split("```", 1)[0]
    assert cli.run(["dispersion", str(plan_file), "--cases", "100000"]) + "\n" == (
        "DISPERSION" + shown
    )


def test_minus_zero_degrees_are_zero(tmp_path, capsys):
    """-0.0 is 0: an offset of -0.0 deg ran as uniform(0, -0), "high - low < 0", exit 70."""
    p = tmp_path / "in.json"
    doc = {"csm_gimbals_deg": [[20, 10, 30], [110, 10, 30], [20, 10, 120]]}
    doc |= {"lm_platform_offset_deg": -0.0, "flex_sigma_deg": -0.0, "docking_index_deg": -0.0}
    p.write_text(json.dumps(doc))
    assert cli.main(["dispersion", str(p), "--cases", "100", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert all(m["solved"] == 100 for m in out["methods"].values())
