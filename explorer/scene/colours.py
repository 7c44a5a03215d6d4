"""The 3D scenes' colours (RGB, 0-255), named in the legend (:data:`explorer.text.legends.LEGEND`)."""

from __future__ import annotations

RV1_CSM, RV1_LM = (110, 50, 220), (190, 170, 250)  # violet, pale violet
RV2_CSM, RV2_LM = (225, 110, 0), (255, 195, 110)  # orange, pale orange
DESIRED = (0, 0, 0)  # black, dashed in the docked scene (the landing legs are solid grey)
EIGEN_RESULT = (0, 150, 160)  # teal
CONVENTIONAL_RESULT = (200, 0, 70)  # pink on screen (crimson, lit)
CATALOG_LINE = (20, 40, 200)  # deep blue
SIGHTED_LINE = (230, 90, 0)  # orange
DIM = (200, 200, 200)  # a walk-through step's objects that are not the point
HIGHLIGHT_RADIUS = 2.2
"""How much thicker the walk-through draws the objects of its step."""
