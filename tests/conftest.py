"""Shared test setup: seeded generators and hypothesis profiles."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("thorough", deadline=None, max_examples=1000)
settings.load_profile("default")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261214)


@pytest.fixture
def server():
    """A viser server on a free loopback port (the explorer's in-process tests)."""
    import viser

    srv = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield srv
    srv.stop()


@pytest.fixture
def session(server):
    """One tab's explorer Session on ``server``, idle."""
    from explorer.session import Session

    s = Session(server.gui, server.scene)
    assert s.wait_idle()
    yield s
    s.close()
