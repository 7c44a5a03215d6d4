"""The notebook story: the example notebook runs from top to bottom in a real kernel
(nbclient, ipykernel), the explorer it shows is served and stops, and solutions display as
tables."""

from __future__ import annotations

import html.parser
import io
import json
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import explorer
import solver
from solver.examples import read
from solver.jsonio import read_docked, read_stars

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "docs" / "notebook.ipynb"


class Cells(html.parser.HTMLParser):
    """The text of every table cell and the caption of an HTML fragment."""

    def __init__(self) -> None:
        super().__init__()
        self.cells: list[str] = []
        self.caption = ""
        self._in: str | None = None

    def handle_starttag(self, tag, attrs):
        if tag in ("td", "caption"):
            self._in = tag

    def handle_endtag(self, tag):
        self._in = None

    def handle_data(self, data):
        if self._in == "td":
            self.cells.append(data)
        elif self._in == "caption":
            self.caption += data


def test_a_solution_shows_the_rtcc_table_of_its_own_angles():
    sol = read_docked(json.loads(read("docked"))).solve()
    parsed = Cells()
    parsed.feed(sol._repr_html_())
    assert parsed.caption == "LM IMU TORQUING ANGLES  DOCKED  EIGEN VECTOR METHOD  MODE 1"
    assert parsed.cells[0::2] == ["X OT", "Y IN", "Z MI"]
    shown = [float(c) for c in parsed.cells[1::2]]
    assert np.allclose(shown, np.degrees(sol.torquing), atol=5e-6)


@pytest.mark.parametrize("name", ["docked", "docked-lsq", "stars"])
def test_print_is_the_cli_display(name, capsys, monkeypatch):
    from helpers.cli import run

    command = {"stars": "stars"}.get(name, "docked")
    problem = read_stars if command == "stars" else read_docked
    sol = problem(json.loads(read(name))).solve()
    monkeypatch.setattr("sys.stdin", io.StringIO(read(name)))
    status, out, _ = run(capsys, command, "-")
    assert status == 0
    cli_lines = out.splitlines()
    if name == "docked":  # the one line that needs the readings, not the solution
        cli_lines = [ln for ln in cli_lines if "PREDICTED 1-SIGMA" not in ln]
    assert str(sol).splitlines() == cli_lines


def test_a_batch_prints_its_shape():
    g = np.radians([[[20.0, 10.0, 30.0], [110.0, 10.0, 30.0], [20.0, 10.0, 120.0]]] * 4)
    sol = solver.docked_torquing_angles(g, g)
    assert str(sol).startswith("DockedSolution: a batch of shape (4,)")


def test_show_checks_its_arguments():
    with pytest.raises(ValueError, match="height"):
        explorer.show(height=50)
    with pytest.raises(ValueError, match="preset"):
        explorer.show(preset="apollo99")
    with pytest.raises(TypeError, match="scenario"):
        explorer.show(scenario=42)


@pytest.mark.slow
def test_show_serves_reuses_and_stops():
    view = explorer.show(preset="apollo16")
    try:
        again = explorer.show(height=300)
        assert again.url == view.url.split("/preset")[0]  # the same server, its default page
        assert view.url.endswith("/preset/apollo16") and view.url.startswith("http://127.0.0.1:")
        frame = view._repr_html_()
        assert frame.startswith("<iframe ") and f'src="{view.url}"' in frame
        assert 'height="600"' in frame and 'height="300"' in again._repr_html_()
        with urllib.request.urlopen(view.url, timeout=30) as page:
            assert page.status == 200 and b"<html" in page.read().lower()
    finally:
        view.stop()
    assert not view.running and not again.running
    with pytest.raises(OSError):
        urllib.request.urlopen(view.url, timeout=5)
    view.stop()  # twice: nothing


@pytest.mark.slow
def test_the_example_notebook_runs(monkeypatch, tmp_path):
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")  # jupyter_core's migration warning
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    html_outputs = [o.data["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any("<caption>LM IMU TORQUING ANGLES" in h for h in html_outputs)
    assert any(h.startswith("<iframe ") and "/preset/apollo16" in h for h in html_outputs)
    streams = "".join(o.text for o in outputs if o.output_type == "stream")
    assert "200 True" in streams  # the explorer it showed was served
    assert "EIGEN VECTOR METHOD  MODE 1" in streams  # print(sol)
    last = nb.cells[-1].outputs[-1].data["text/plain"]
    assert last == "False"  # stopped
    assert not (ROOT / "docs" / ".ipynb_checkpoints").exists()


def test_a_dispersion_study_prints_as_imu_solve_dispersion(capsys, tmp_path):
    from helpers.cli import run

    plan = tmp_path / "plan.json"
    status, out, _ = run(capsys, "plan", str(ROOT / "assets" / "examples" / "plan.json"), "--json")
    plan.write_text(out)
    status, shown, _ = run(capsys, "dispersion", str(plan), "--cases", "2000", "--seed", "5")
    assert status == 0
    problem = solver.jsonio.read_dispersion(json.loads(out))
    study = solver.dispersion(problem, cases=2000, seed=5)
    assert str(study) == shown.rstrip("\n")
    assert study._repr_html_().startswith("<pre")
