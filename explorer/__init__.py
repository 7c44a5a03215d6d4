"""A live 3D explorer of docked IMU alignment (viser), for the browser.

``imu-explorer`` (or ``python -m explorer``) serves it; :mod:`explorer.model`
computes what it shows from a scenario, :mod:`explorer.session` is one tab's
GUI and scene, :mod:`explorer.app` the server; :func:`show` serves it in a Jupyter notebook
(:mod:`explorer.notebook`).
"""

from .notebook import show

__all__ = ["show"]
