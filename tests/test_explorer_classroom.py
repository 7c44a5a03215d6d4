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
