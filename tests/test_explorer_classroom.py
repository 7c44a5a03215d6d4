"""The classroom features without a browser (issue 18): page script, presets by slug, links,
readings opened from a file."""

from __future__ import annotations

import json

from explorer import page_script


def _config(source: str) -> dict:
    return json.loads(source.split("const cfg = ", 1)[1].split(";\n", 1)[0])


def test_page_script_hides_developer_settings_unless_dev():
    ids = {"next": "a", "back": "b", "start": "c"}
    hidden, kept = (
        _config(page_script.script(dev=False, buttons=ids)),
        _config(page_script.script(dev=True, buttons=ids)),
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
    from explorer.presets import ALL, CHOICES

    assert [p.slug for p in ALL] == ISSUE_SLUGS
    assert [p.name for p in ALL] == list(CHOICES)


def test_a_link_path_opens_its_preset_and_an_unknown_one_the_default_with_a_note():
    from explorer import links
    from explorer.presets import APOLLO13, BY_SLUG, DEFAULT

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
    from explorer import links
    from explorer.presets import BY_SLUG, DEFAULT

    got = links.classroom_links(8123, BY_SLUG["apollo16"], ["192.0.2.7", "2001:db8::5"])
    assert got[:2] == [
        "http://192.0.2.7:8123/preset/apollo16",
        "http://[2001:db8::5]:8123/preset/apollo16",
    ]
    assert links.classroom_links(8123, DEFAULT, ["192.0.2.7"])[0] == "http://192.0.2.7:8123"
    for address in links.machine_addresses():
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
    from explorer import links
    from explorer.presets import APOLLO13, preset
    from explorer.session import Session

    s = Session(
        server.gui,
        server.scene,
        atomic=server.atomic,
        opening=links.opening("/preset/apollo13"),
        base_url="http://example.test:9",
    )
    try:
        assert s.wait_idle()
        assert s.preset.value == APOLLO13
        assert s.params() == preset(APOLLO13).params()
        assert s.layout.link_text.content.endswith("`http://example.test:9/preset/apollo13`")
        s.handles["mis_x"].value = 0.5  # leaves the preset: no link for one's own scenario
        assert "none" in s.layout.link_text.content
    finally:
        s.close()


def test_an_unknown_link_opens_the_default_and_says_so(server):
    from explorer import links
    from explorer.presets import DEFAULT
    from explorer.session import Session

    s = Session(server.gui, server.scene, atomic=server.atomic, opening=links.opening("/preset/x9"))
    try:
        assert s.wait_idle()
        assert s.preset.value == DEFAULT.name
        assert s.preset_text.content.startswith("*The link's no preset is named 'x9'")
        assert "`/preset/default` on this server" in s.layout.link_text.content
    finally:
        s.close()
