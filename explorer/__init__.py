"""The 3D docked-alignment explorer (viser).  Not built yet: see issue 3."""
