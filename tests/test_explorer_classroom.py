"""The classroom features without a browser (issue 18): page script, presets by slug, links,
readings opened from a file."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from explorer.server import page_script
from explorer.text.export import export_document
from solver import DEG


def _config(source: str) -> dict:
    return json.loads(source.split("const cfg = ", 1)[1].split(";\n", 1)[0])


def test_page_script_hides_developer_settings_unless_dev():
    ids = {"next": "a", "back": "b", "start": "c"}
    hidden, kept = (
        _config(page_script.script(dev=False, buttons=ids, viewport="u")),
        _config(page_script.script(dev=True, buttons=ids, viewport="u")),
    )
    assert hidden["dev"] is False and kept["dev"] is True
    assert hidden["buttons"] == ids
    assert {"PageDown", "ArrowRight"} <= set(hidden["nextKeys"])
    assert {"PageUp", "ArrowLeft"} <= set(hidden["backKeys"])


# Presets by slug and links ---------------------------------------------------------------

ISSUE_SLUGS = (
    "default nominal large-misalignment poor-geometry mode2 mode2-tilted cdu-noise "
    "tunnel-flex gimbal-lock apollo13 apollo16"
).split()


def test_every_preset_has_the_slug_the_issue_fixed():
    from explorer.scenario.presets import ALL, CHOICES

    assert [p.slug for p in ALL] == ISSUE_SLUGS
    assert [p.name for p in ALL] == list(CHOICES)


def test_a_link_path_opens_its_preset_and_an_unknown_one_the_default_with_a_note():
    from explorer.scenario import links
    from explorer.scenario.presets import APOLLO13, BY_SLUG, DEFAULT

    assert links.opening("/preset/apollo13").preset.name == APOLLO13
    assert links.opening("/preset/Apollo13/?x=1").preset.name == APOLLO13
    assert links.opening("/").preset is DEFAULT
    assert links.opening("/", BY_SLUG["tunnel-flex"]).preset.slug == "tunnel-flex"
    bad = links.opening("/preset/apollo18")
    assert bad.preset is DEFAULT and bad.note is not None
    assert "apollo18" in bad.note and all(s in bad.note for s in ISSUE_SLUGS)
    assert links.is_link("/preset/x") and not links.is_link("/index.html")
    assert links.link("http://h:1", BY_SLUG["mode2"]) == "http://h:1/preset/mode2"


def test_classroom_links_name_every_address_with_port_and_path():
    from explorer.scenario.presets import BY_SLUG, DEFAULT
    from explorer.server import hosts

    got = hosts.classroom_links(8123, BY_SLUG["apollo16"], ["192.0.2.7", "2001:db8::5"])
    assert got[:2] == [
        "http://192.0.2.7:8123/preset/apollo16",
        "http://[2001:db8::5]:8123/preset/apollo16",
    ]
    assert hosts.classroom_links(8123, DEFAULT, ["192.0.2.7"])[0] == "http://192.0.2.7:8123"
    for address in hosts.machine_addresses():
        assert not address.startswith("127.") and address != "::1"


def test_cli_lists_presets_and_refuses_an_unknown_one(capsys):
    from explorer.cli import main

    assert main(["--list-presets"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ISSUE_SLUGS
    assert main(["--preset", "apollo18"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "apollo18" in err[0] and "apollo16" in err[0]


def test_session_opens_on_the_linked_preset(server):
    from explorer.scenario import links
    from explorer.scenario.presets import APOLLO13, preset
    from explorer.tab.session import Session

    s = Session(
        server.gui,
        server.scene,
        atomic=server.atomic,
        opening=links.opening("/preset/apollo13"),
        base_url="http://example.test:9",
    )
    try:
        assert s.wait_idle()
        assert s.panel.preset.value == APOLLO13
        assert s.params() == preset(APOLLO13).params()
        assert s.panel.link_text.content.endswith("`http://example.test:9/preset/apollo13`")
        s.controls.handles["mis_x"].value = 0.5  # leaves the preset: no link for one's own scenario
        assert "none" in s.panel.link_text.content
    finally:
        s.close()


def test_an_unknown_link_opens_the_default_and_says_so(server):
    from explorer.scenario import links
    from explorer.scenario.presets import DEFAULT
    from explorer.tab.session import Session

    s = Session(server.gui, server.scene, atomic=server.atomic, opening=links.opening("/preset/x9"))
    try:
        assert s.wait_idle()
        assert s.panel.preset.value == DEFAULT.name
        assert s.panel.preset_text.content.startswith("*The link's preset* `'x9'` *is not one")
        assert "`/preset/default` on this server" in s.panel.link_text.content
    finally:
        s.close()


# Readings opened from a file --------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]
READINGS_FILES = sorted(
    [
        *(ROOT / "explorer" / "data" / "flown").glob("*.json"),
        *(ROOT / "assets" / "examples").glob("docked_*.json"),
    ]
)


def imu_solve(capsys, path: Path) -> tuple[dict | None, str]:
    """What ``imu-solve docked FILE --json`` prints: its output object, or its one error line."""
    from solver import cli

    status = cli.main(["docked", str(path), "--json"])
    out, err = capsys.readouterr()
    return (json.loads(out) if status == 0 else None), err.strip()


def _shown_torquing_deg(view) -> np.ndarray:
    sol = view.lsq if view.lsq_selected else view.eigen
    return np.asarray(sol.torquing) / DEG


@pytest.mark.parametrize("path", READINGS_FILES, ids=lambda p: p.name)
@pytest.mark.slow
def test_each_file_opens_as_the_command_reads_it(session, capsys, path):
    want, error = imu_solve(capsys, path)
    before = session.params()
    opened = session.classroom.open_readings(path.name, path.read_bytes())
    assert session.wait_idle()
    if want is None:  # refused: the command's own line, and the tab keeps its scenario
        assert not opened
        assert error and error in session.panel.readings.open_text.content
        assert session.params() == before
        return
    assert opened, session.panel.readings.open_text.content
    view = session.state.view
    assert view.flown is not None and view.truth is None
    t = want["torquing_deg"]
    np.testing.assert_allclose(_shown_torquing_deg(view), [t["x"], t["y"], t["z"]], atol=1e-9)
    text = session.panel.readout.content
    assert "| True |" not in text and "as measured" in text
    assert view.axes_csm is not None and view.axes_lm is not None  # the eigen axes drawn
    doc = json.loads(path.read_text())
    if "docking_index_deg" in doc:  # the conventional transfer beside, from attitude 1
        assert view.conventional is not None and "| Conventional |" in text
    # The walk-through runs on the readings: its last step torques by the command's angles.
    for _ in range(12):
        session.walk(+1)
    assert session.wait_idle()
    assert f"Y = {t['y']:+.4f} deg" in session.panel.walk_text.content


def test_export_readings_round_trips(session, capsys, tmp_path):
    # A simulated scenario, exported, opened, and exported again: the same readings.
    session.request("export")
    assert session.wait_idle()
    first = export_document(session.state.view)
    path = tmp_path / "readings.json"
    path.write_text(json.dumps(first))
    want, _ = imu_solve(capsys, path)
    assert session.classroom.open_readings("readings.json", path.read_bytes())
    assert session.wait_idle()
    t = want["torquing_deg"]
    np.testing.assert_allclose(
        _shown_torquing_deg(session.state.view), [t["x"], t["y"], t["z"]], atol=1e-9
    )
    assert session.state.view.conventional is not None  # the docking index went along
    assert export_document(session.state.view) == first


@pytest.mark.parametrize(
    "data",
    [
        b"\xff\xfe not text",
        b"[" * 100_000,
        b'{"mode": 1, "csm_gimbals_deg": NaN}',
        b" " * (64 * 1024 + 1),
        b'{"mode": "lsq", "csm_gimbals_deg": ' + json.dumps([[1, 2, 3]] * 7).encode() + b"}",
    ],
    ids=["binary", "deep", "nan", "too-large", "seven-attitudes"],
)
def test_a_bad_file_gets_one_line_and_the_tab_keeps_its_scenario(session, data):
    from explorer.scenario import readings

    before, preset = session.params(), session.panel.preset.value
    assert not session.classroom.open_readings("evil\x1b[31m.json", data)
    shown = session.panel.readings.open_text.content
    # A code span (a fence longer than any run of backticks the message quotes).
    assert re.match(r"\*\*Not opened:\*\* (`+) ?imu-solve: error: .* ?\1$", shown), shown
    assert "\x1b" not in shown and "\n" not in shown and len(shown) < 400
    assert session.params() == before and session.panel.preset.value == preset
    with pytest.raises(readings.ReadingsError):
        readings.load("x.json", data)


def test_imu_explorer_refuses_a_bad_file_with_one_line(capsys, tmp_path):
    from explorer.cli import main

    bad = tmp_path / "bad.json"
    bad.write_text('{"mode": 3}')
    assert main([str(bad), "--list-presets"]) == 0  # listing needs no file read
    capsys.readouterr()
    assert main([str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        len(err) == 1 and err[0].startswith("imu-explorer: error: ") and "csm_gimbals_deg" in err[0]
    )


def test_present_scales_the_labels_and_frames_beside_the_wider_panel(server):
    from explorer.scene import framing
    from explorer.tab.session import Session

    s = Session(server.gui, server.scene, atomic=server.atomic, present=True)
    try:
        assert s.wait_idle()
        assert s.camera.presenting and s.stack.labels.scale == framing.PRESENT_SCALE
        assert framing.panel_px(1920, True) > framing.panel_px(1920, False)
        assert framing.panel_px(1280, True) <= 0.5 * 1280 + 40
        # The plot's and the map's own px: 14 and 13 px times 1.65, to whole px.
        s.request("plan")
        assert s.wait_idle(30) and s.state.plan is not None
        fonts = {a["font"] for a in s.panel.plan.plot.axes}
        assert fonts == {"23px sans-serif"}, fonts
        assert s.panel.plan.plot.height == round(280 * 1.65)
        assert "font:21px sans-serif" in s.panel.map_html.content
        s.panel.present_box.value = False
        assert not s.camera.presenting and s.stack.labels.scale == 1.0
        s.request()
        assert s.wait_idle(30)
        assert {a["font"] for a in s.panel.plan.plot.axes} == {"14px sans-serif"}
        assert "font:13px sans-serif" in s.panel.map_html.content
    finally:
        s.close()


def test_the_docked_frame_holds_the_stack_at_every_attitude():
    # The vehicles turn about the docking interface at the origin: the frame's sphere must
    # be centred there and reach their farthest vertex (the SPS bell's rim, at
    # hypot(0.35 + 10.9 - 0.35, 1.25) = 10.97 m; meshes.py: 10.9 m of CSM behind the probe).
    from explorer.scene import framing, meshes

    assert framing.DOCKED.center == (0.0, 0.0, 0.0)
    farthest = max(
        float(np.linalg.norm(part.mesh.vertices, axis=1).max())
        for part in meshes.csm_parts() + meshes.lm_parts()
    )
    assert abs(farthest - np.hypot(10.9, 1.25)) < 0.05
    assert farthest <= framing.DOCKED.radius


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720)])
@pytest.mark.slow
def test_the_presenter_view_frames_the_sphere_beside_its_panel(size, monkeypatch):
    # Points all over the frame's sphere, projected as three.js does (the labels test's
    # camera model), at viser's default 75 deg field of view: inside the window left of the
    # presenter view's panel, less a label's margin, and touching that margin on some side.
    import test_explorer_labels

    from explorer.scene import framing

    w, h = size
    fov = 75 * DEG
    label = (180.0, 40.0)
    eye, target = framing.camera_pose(framing.DOCKED, w, h, fov, label, presenting=True)
    rng = np.random.default_rng(18)
    u = rng.normal(size=(4000, 3))
    points = framing.DOCKED.radius * u / np.linalg.norm(u, axis=1, keepdims=True)
    monkeypatch.setattr(test_explorer_labels, "FOV", fov)
    xy = np.array([test_explorer_labels.project(p, eye, target, w, h) for p in points])
    right = w - framing.panel_px(w, presenting=True)
    assert right <= w - 640  # the presenter view's panel is 640 px and its margin
    gaps = (
        xy[:, 0].min() - label[0] / 2,
        right - label[0] / 2 - xy[:, 0].max(),
        xy[:, 1].min() - label[1],
        h - label[1] - xy[:, 1].max(),
    )
    assert min(gaps) > -1.0, gaps  # nothing cut
    assert min(gaps) < 3.0, gaps  # and framed: as large as fits


def test_presenter_scaling_of_px_lengths_and_plot_axes():
    from explorer.text import presenter

    # 14 px * 1.65 = 23.1 px: whole px, since uPlot reads a font's size as (\d+)px.
    assert presenter.scaled_px("bold 14px sans-serif", 1.65) == "bold 23px sans-serif"
    assert presenter.scaled_px("left:58px;top:22.5px", 2.0) == "left:116px;top:45px"
    assert presenter.scaled_px("14px", 1.0) == "14px"
    (axis,) = presenter.scaled_axes([{"font": "14px x", "size": 36, "stroke": "#222"}], 1.5)
    assert axis == {"font": "21px x", "size": 54.0, "stroke": "#222"}
