"""A live 3D explorer of docked IMU alignment (viser), for the browser.

``imu-explorer`` (or ``python -m explorer``) serves it.  The package is a house of floors,
each importing only from the floors below it (``docs/building.md`` draws them):
:mod:`explorer.scenario` computes what is shown from a scenario (every solver call),
:mod:`explorer.text` and :mod:`explorer.scene` turn that into the panel's texts and the 3D
scenes, :mod:`explorer.tab` is one browser tab, :mod:`explorer.server` the server, and
:mod:`explorer.cli` the command line; :mod:`explorer.viser_door` is the one door to viser's
internals; :func:`show` serves it in a Jupyter notebook
(:mod:`explorer.notebook`).
"""

from .notebook import show

__all__ = ["show"]
