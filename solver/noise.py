"""The reading noise of a study: CDU quantization, or Gaussian with a sigma (``cdu`` or
``gauss:SIGMA_ARCSEC`` on the command line)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .units import ARCSEC, CDU_SIGMA

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Noise:
    """Reading noise: CDU quantization, or Gaussian with ``sigma`` radians."""

    kind: str
    sigma: float

    @staticmethod
    def of(value: Noise | float | str) -> Noise:
        """The Noise of a study's ``Noise``, ``"cdu"`` or a Gaussian sigma in radians (the
        form :class:`solver.DispersionProblem` and the predictions take); unchecked: the
        callers have checked the value.

        Examples
        --------
        >>> from solver.noise import Noise
        >>> from solver import ARCSEC
        >>> Noise.of("cdu") == Noise.parse("cdu"), Noise.of(20 * ARCSEC) == Noise.parse("gauss:20")
        (True, True)
        """
        if isinstance(value, Noise):
            return value
        if isinstance(value, str) and value == "cdu":
            return Noise("cdu", CDU_SIGMA)
        return Noise("gauss", float(value))

    @staticmethod
    def parse(text: str) -> Noise:
        """``"cdu"`` or ``"gauss:SIGMA_ARCSEC"``."""
        if text == "cdu":
            return Noise("cdu", CDU_SIGMA)
        if text.startswith("gauss:"):
            try:
                arcsec = float(text.split(":", 1)[1])
            except ValueError:
                arcsec = math.nan
            if math.isfinite(arcsec) and arcsec > 0:
                return Noise("gauss", arcsec * ARCSEC)
        raise ValueError(
            f"Expected the noise to be 'cdu' or 'gauss:SIGMA_ARCSEC' with SIGMA_ARCSEC > 0, got {text!r}"
        )

    def label(self) -> str:
        if self.kind == "cdu":
            return "CDU quantization (1 count = 39.55 arcsec, sigma = count/sqrt(12))"
        return f"Gaussian, sigma = {self.sigma / ARCSEC:g} arcsec"

    def options(self) -> dict[str, object]:
        if self.kind == "cdu":
            return {"quantize_readings": True}
        return {"noise_sigma": self.sigma}

    def prediction(self) -> float | str:
        """``"cdu"`` or the sigma (radians): the form the predictions and
        :class:`solver.DispersionProblem` take."""
        return "cdu" if self.kind == "cdu" else self.sigma
