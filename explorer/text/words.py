"""How the page writes a number, an angle, a matrix or a client's value: the text floor's
shared formatting (pure functions, no solver calls).

The numbers are formatted here and nowhere else, so that the browser test and the headless
tests can parse exactly what a student sees.
"""

from __future__ import annotations

import html
import re

import numpy as np
import numpy.typing as npt

from solver import DEG, echo

from ..scenario.params import Noise

FloatArray = npt.NDArray[np.float64]


def deg(x: float) -> str:
    return f"{round(float(x) / DEG, 4) + 0.0:+.4f}"


ECHO_CHARS = 40
"""How much of a client's value the readout echoes back."""


def clip(value: object, limit: int = ECHO_CHARS) -> str:
    """A client's value as the readout may echo it: at most ``limit`` characters, as a code span.

    A string is quoted, its non-printable characters escaped, and cut to a prefix with an
    ellipsis and its length: a 10 MB string sent to a dropdown makes a one-line note, not a
    10 MB readout.  Anything else is shown by its ``repr``, cut the same way
    (:mod:`solver.echo` holds the rule).
    """
    if not isinstance(value, str):
        return code(echo.clipped(echo.safe_repr(value), limit + 1, "…")[0])
    body, cut = echo.clipped(value, limit + 1, "…")
    return code(f"'{body}'") + (f" ({len(value)} characters)" if cut else "")


def code(text: str) -> str:
    """``text`` as a markdown code span, so that a client's value is shown, never rendered
    (``![x](http://evil.example/t.png)`` would otherwise make the browser fetch an image).

    The fence is one backtick longer than the longest run of them inside (CommonMark),
    with a space either side so that a value that starts or ends with one still closes.
    """
    longest = max((len(run) for run in re.findall(r"`+", text)), default=0)
    fence = "`" * (longest + 1)
    return f"{fence} {text} {fence}" if longest else f"{fence}{text}{fence}"


def cell(text: str) -> str:
    """``text`` as a code span in a markdown table's cell: its pipes escaped, which GFM
    reads as the cell's own, inside a code span too."""
    return code(" ".join(text.splitlines())).replace("|", "\\|")


def escape(text: str) -> str:
    return html.escape(text, quote=False)


def noise_label(noise: Noise, sigma_arcsec: float) -> str:
    if noise is Noise.GAUSSIAN:
        return f"Gaussian reading noise, sigma {sigma_arcsec:g} arcsec"
    return f"CDU-quantized readings (sigma {sigma_arcsec:.1f} arcsec each)"


def fixed5(x: object) -> str:
    # Rounded first, then + 0.0: a tiny negative entry prints +0.00000, not -0.00000.
    return f"{round(float(x), 5) + 0.0:+.5f}"  # type: ignore[arg-type]


def matrix_text(m: FloatArray) -> str:
    return "\n".join("  ".join(fixed5(v) for v in row) for row in m)


def vector_text(v: FloatArray) -> str:
    return "(" + ", ".join(fixed5(x) for x in v) + ")"


def gimbals_text(g: FloatArray) -> str:
    iga, mga, oga = (float(x) / DEG for x in g)
    return f"IGA {iga:.3f}, MGA {mga:.3f}, OGA {oga:.3f} deg"


def n20_cells(g: FloatArray) -> tuple[str, str, str]:
    """Gimbal angles (IGA, MGA, OGA) radians as a DSKY Noun 20 shows them: OGA, IGA, MGA,
    each 0-360 deg to 0.01 (the transcripts' precision)."""
    iga, mga, oga = (float(v) / DEG for v in g)
    return tuple(f"{round(v % 360, 2) % 360:06.2f}" for v in (oga, iga, mga))  # type: ignore[return-value]


def n20(g: FloatArray) -> str:
    """Gimbal angles (IGA, MGA, OGA) radians as a DSKY Noun 20 shows them: OGA, IGA, MGA."""
    return ", ".join(n20_cells(g))


N20_PLACES = ("R1 (OGA)", "R2 (IGA)", "R3 (MGA)")


def wrap_deg(d: FloatArray) -> list[float]:
    """Angle differences (radians) as degrees in [-180, 180), rounded to 0.01 (+0.0 for -0)."""
    return [round(float((v / DEG + 180.0) % 360.0 - 180.0), 2) + 0.0 for v in d]


def angles_line(torquing: np.ndarray) -> str:
    """The torquing angles in the order they are torqued, to the readout's 0.0001 deg."""
    x, y, z = (round(float(v) / DEG, 4) + 0.0 for v in torquing)
    return f"Y = {y:+.4f} deg, Z = {z:+.4f} deg, X = {x:+.4f} deg"


def arcsec_or_refused(x: float | None) -> str:
    return "(refused)" if x is None else f"{x:.1f} arcsec"
