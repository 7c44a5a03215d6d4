"""The one door to viser's internals (``explorer/viser_door.py``): it knows which versions it
was written for, and says what to do on any other before anything runs."""

from __future__ import annotations

import pytest
import viser
import websockets

from explorer import viser_door


def test_the_installed_versions_pass() -> None:
    viser_door.check_versions(viser.__version__, websockets.__version__)


@pytest.mark.parametrize(
    ("viser_version", "websockets_version", "says"),
    [
        ("1.2.0", "16.0", "viser >= 1.1.1 and < 1.2.0, found 1.2.0"),
        ("1.1.0", "16.0", "found 1.1.0"),
        ("2.0.0rc1", "16.0", "found 2.0.0rc1"),
        ("1.1.1", "12.0", "websockets >= 13.0, found 12.0"),
    ],
)
def test_another_version_fails_at_import_with_what_to_do(
    viser_version: str, websockets_version: str, says: str
) -> None:
    with pytest.raises(ImportError) as err:
        viser_door.check_versions(viser_version, websockets_version)
    assert says in str(err.value) and "explorer/viser_door.py" in str(err.value)


def test_a_widget_has_an_element_id(server) -> None:
    button = server.gui.add_button("x")
    assert viser_door.uuid(button) and viser_door.uuid(button) != viser_door.uuid(
        server.gui.add_button("y")
    )
