"""The explorer over real websocket connections: tabs are independent, hostile values are
refused or clamped without taking the server down, and bursts coalesce."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers.explorer_oracle import expected, parse_readout
from helpers.viser_client import Tab, wait_for

from explorer import viser_door
from explorer.scenario.params import METHODS, SPECS, Params
from explorer.server.app import App
from solver import DEG


@pytest.fixture
def app():
    a = App("127.0.0.1", 0)
    yield a
    a.stop()


def connect(app: App) -> tuple[Tab, object]:
    """A new tab and the session the server built for it."""
    known = set(app.sessions)
    tab = Tab(app.port)
    assert wait_for(lambda: set(app.sessions) - known), "the tab never got a session"
    session = app.sessions[max(set(app.sessions) - known)]
    assert session.wait_idle()
    return tab, session


def uuid(session, key: str) -> str:
    return viser_door.uuid(session.controls.handles[key])


@pytest.mark.slow
def test_each_tab_has_its_own_scenario(app):
    tab1, s1 = connect(app)
    tab2, s2 = connect(app)
    assert s1 is not s2
    before = s2.panel.readout.content
    tab1.set_value(uuid(s1, "iga1"), 50.0)
    tab1.set_value(uuid(s1, "mis_z"), 2.5)
    assert wait_for(lambda: s1.params().value("iga1") == 50.0 and s1.params().mis_z == 2.5)
    assert s1.wait_idle()
    assert s2.params().value("iga1") == 20.0 and s2.params().mis_z == Params().mis_z
    assert s2.panel.readout.content == before
    got = parse_readout(s1.panel.readout.content)
    np.testing.assert_allclose(
        got["eigen"][:3], expected(s1.params()).eigen.torquing / DEG, atol=6e-5
    )
    # One tab's slider cannot address the other's controls.
    tab2.set_value(uuid(s1, "iga1"), 70.0)
    assert not wait_for(lambda: s1.params().value("iga1") == 70.0, timeout=1.0)
    tab1.close()
    tab2.close()
    assert wait_for(lambda: len(app.sessions) == 0)


@pytest.mark.parametrize(
    ("key", "value", "expect", "note"),
    [
        ("iga1", float("nan"), 20.0, "refused `nan`"),
        ("iga1", float("inf"), 20.0, "refused `inf`"),
        ("iga1", 1e9, 360.0, "clamped to 360"),
        ("mga1", -500.0, -89.0, "clamped to -89"),
        ("iga1", "abc", 20.0, None),  # viser cannot cast it; the callback never fires
        ("iga1", None, 20.0, None),
        ("iga1", [1, 2], 20.0, None),
        ("method", "Mode 9", METHODS[0], "refused `'Mode 9'`"),
        ("attitude", "7", 1, "refused `'7'`"),
        ("star1", "99 Nowhere", 0, "refused"),
        ("desired_on", "yes", True, None),  # viser casts to bool
    ],
)
@pytest.mark.slow
def test_hostile_values_are_refused_or_clamped(app, key, value, expect, note):
    tab, s = connect(app)
    tab.set_value(uuid(s, key), value)
    tab.send(
        {"type": "GuiUpdateMessage", "uuid": uuid(s, "docking_index"), "updates": {"value": 1.5}}
    )
    assert wait_for(lambda: s.params().docking_index == 1.5), "the server stopped serving this tab"
    # viser runs each GUI callback on its thread pool, so the second value's callback can
    # finish before the first's: wait for the very event asserted (the note of a refusal, the
    # clamped value), not only for the message sent after it.
    if note:
        assert wait_for(lambda: note in s.panel.readout.content + s.panel.stars.readout.content), (
            s.panel.readout.content + s.panel.stars.readout.content
        )
    assert wait_for(lambda: s.params().value(key) == expect), s.params().value(key)
    assert s.wait_idle()
    assert s.params().value(key) == expect
    for name, spec in SPECS.items():
        v = s.params().value(name)
        assert math.isfinite(v) and spec.lo <= v <= spec.hi
    if note:
        assert note in s.panel.readout.content + s.panel.stars.readout.content
    assert s.last_error is None
    # The server still takes new tabs.
    tab2, s2 = connect(app)
    assert "Torquing angles" in s2.panel.readout.content
    tab.close()
    tab2.close()


@pytest.mark.slow
def test_junk_messages_do_not_take_the_server_down(app):
    tab, s = connect(app)
    tab.send({"type": "GuiUpdateMessage", "uuid": "not-a-uuid", "updates": {"value": 1}})
    tab.send({"type": "GuiUpdateMessage", "uuid": uuid(s, "iga1"), "updates": {"colour": 3}})
    tab.set_value(uuid(s, "iga1"), 25.0)  # this tab still works after those two
    assert wait_for(lambda: s.params().value("iga1") == 25.0)
    # These two make viser drop the offending connection, and only it.
    tab.send({"type": "NoSuchMessage", "x": 1})
    bad = Tab(app.port)
    bad.ws.send(b"\xc1\xc1 not msgpack")
    assert wait_for(lambda: tab.closed and bad.closed)
    tab2, s2 = connect(app)
    tab2.set_value(uuid(s2, "iga1"), 30.0)
    assert wait_for(lambda: s2.params().value("iga1") == 30.0)
    assert s2.wait_idle()
    assert s2.last_error is None
    tab.close()
    tab2.close()


def test_a_websocket_burst_coalesces_and_ends_on_the_last_value(app):
    tab, s = connect(app)
    start = s.state.computations
    values = np.round(np.linspace(21.0, 80.0, 300), 1)
    for v in values:
        tab.set_value(uuid(s, "iga2"), float(v))
    assert wait_for(lambda: s.params().value("iga2") == values[-1])
    assert s.wait_idle()
    assert s.state.computations - start < 150
    got = parse_readout(s.panel.readout.content)
    np.testing.assert_allclose(
        got["eigen"][:3], expected(s.params()).eigen.torquing / DEG, atol=6e-5
    )
    tab.close()
