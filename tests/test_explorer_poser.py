"""The scene's Poser decides and sends as viser's own pose setters do (it skips only their
per-call numpy): the same poses end up on the node, the same messages are queued."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
import viser

from explorer import viser_door
from explorer.viser_door import Poser

# Each value after the first: unchanged, changed below viser's tolerance (rtol 1e-5, atol
# 1e-8 of np.allclose), changed above it, NaN, back.
WXYZ = [
    (1.0, 0.0, 0.0, 0.0),
    (1.0, 0.0, 0.0, 0.0),
    (1.0, 0.0, 0.0, 5e-9),
    (1.0, 0.0, 0.0, 5e-8),
    (math.cos(0.1), 0.0, math.sin(0.1), 0.0),
    (math.cos(0.1), 0.0, math.sin(0.1) * (1 + 2e-6), 0.0),
    (math.cos(0.1), 0.0, math.sin(0.1) * (1 + 2e-5), 0.0),
    (math.nan, 0.0, 0.0, 0.0),
    (1.0, 0.0, 0.0, 0.0),
]
POSITIONS = [(0.0, 0.0, 0.0), (3.0, -2.0, 1.0), (3.0 + 1e-5, -2.0, 1.0), (3.0 + 1e-3, -2, 1.0)]


@pytest.fixture
def server() -> Iterator[viser.ViserServer]:
    s = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield s
    s.stop()


def queued(server: viser.ViserServer, send: Any) -> list[tuple[str, tuple[float, ...]]]:
    """The pose messages ``send()`` queues on the server (kind and value)."""
    with viser_door.scene_messages(server.scene) as messages:
        send()
    return [
        (type(m).__name__, tuple(getattr(m, "wxyz", None) or getattr(m, "position", None)))
        for m in messages
    ]


def test_poser_matches_viser_setters(server: viser.ViserServer) -> None:
    ours = server.scene.add_frame("/ours")
    theirs = server.scene.add_frame("/theirs")
    poser = Poser(ours)
    for q in WXYZ:
        mine = queued(server, lambda q=q: poser.wxyz(q))
        want = queued(server, lambda q=q: setattr(theirs, "wxyz", q))
        assert mine == want, q
        np.testing.assert_array_equal(ours.wxyz, theirs.wxyz)
    for p in POSITIONS:
        mine = queued(server, lambda p=p: poser.position(np.array(p)))
        want = queued(server, lambda p=p: setattr(theirs, "position", p))
        assert mine == want, p
        np.testing.assert_array_equal(ours.position, theirs.position)


def test_poser_sends_what_viser_skips_nothing_more(server: viser.ViserServer) -> None:
    """The sequences above do exercise both outcomes (else the comparison proves little)."""
    node = server.scene.add_frame("/n")
    sent = [len(queued(server, lambda q=q: setattr(node, "wxyz", q))) for q in WXYZ]
    assert 0 in sent and 1 in sent
