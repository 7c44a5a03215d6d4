"""Floor 2: what the 3D scenes draw (the docked stack, the sky, the IMU close-up, their
labels), as functions of the scenario's views and the viser scene handles they update; no
solver calls."""
