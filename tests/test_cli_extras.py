"""A missing optional extra is named by the line that installs it, the same for each."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from helpers.cli import run

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "assets" / "examples"


@pytest.mark.parametrize(
    ("module", "extra", "argv"),
    [
        ("matplotlib", "plot", ["accuracy", "--cases", "10", "--plot", "{tmp}/a.png"]),
        ("matplotlib", "plot", ["dispersion", "{plan}", "--cases", "10", "--plot", "{tmp}/d.png"]),
        (
            "distributed",
            "cluster",
            ["dispersion", "{plan}", "--cases", "10", "--scheduler", "local:1"],
        ),
    ],
    ids=["accuracy-plot", "dispersion-plot", "dispersion-scheduler"],
)
def test_a_missing_extra_names_the_extra(capsys, monkeypatch, tmp_path, module, extra, argv):
    plan = tmp_path / "plan.json"
    status, out, _ = run(capsys, "plan", str(EXAMPLES / "plan.json"), "--json")
    assert status == 0
    plan.write_text(out)
    monkeypatch.setitem(sys.modules, module, None)  # `import matplotlib` raises ImportError
    argv = [a.format(tmp=tmp_path, plan=plan) for a in argv]
    status, out, err = run(capsys, *argv)
    assert status == 2 and out == ""
    assert f"pip install 'imu-alignment[{extra}]'" in err
    assert f"uv sync --extra {extra}" in err
    assert not list(tmp_path.glob("*.png"))
