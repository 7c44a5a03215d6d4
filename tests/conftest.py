"""Shared test setup: seeded generators, hypothesis profiles, the browser and the markers.

Markers (registered in pyproject.toml): ``browser`` marks every test that drives a real
Chromium (any test using the ``browser`` fixture gets it), ``slow`` the tests that take
more than about a second (most start a server, a process or a cluster).  The contributors' fast loop is
``uv run pytest -m "not browser and not slow"``.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers.browser import Screenshots, launched, require_chromium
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
    from explorer.tab.session import Session

    s = Session(server.gui, server.scene, atomic=server.atomic)
    assert s.wait_idle()
    yield s
    s.close()


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-screenshots",
        action="store_true",
        help="write the browser tests' screenshots into docs/ (a plain run never touches docs/)",
    )
    parser.addoption(
        "--all-screenshots",
        action="store_true",
        help="take every screenshot of the browser tests (each walk-through step of each "
        "method), not only the docs' front pictures; implied by --update-screenshots",
    )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if "browser" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.browser)


@pytest.fixture
def app():
    """The whole explorer app (``imu-explorer``) on a free loopback port."""
    from explorer.server.app import App

    a = App("127.0.0.1", 0)
    yield a
    a.stop()


@pytest.fixture(scope="session")
def chromium_executable() -> str:
    """The Chromium found (see helpers.browser); skips, or fails with IMU_REQUIRE_BROWSER=1."""
    return require_chromium()


@pytest.fixture
def browser(chromium_executable):
    """A headless Chromium (playwright), closed after the test."""
    yield from launched(chromium_executable)


@pytest.fixture
def screenshots(request) -> Screenshots:
    update = request.config.getoption("--update-screenshots")
    return Screenshots(
        update_docs=update, every=update or request.config.getoption("--all-screenshots")
    )
