"""Readings opened in the page: any ``imu-solve docked`` input, read and checked by the
reader the command uses (:mod:`solver.jsonio`), once, so that a bad file gets the
command's own one-line message.  No viser.

``imu-explorer FILE.json`` opens a file in every new tab; the panel's "Open readings"
upload opens one in one tab (at most :data:`MAX_BYTES`).  The readings are solved once
(:func:`.measured.measure`), and that solution is the one the tab shows: a file whose own
method refuses its geometry is refused here, with the command's message.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from solver import cli, cli_base
from solver.jsonio import clip, in_json_words, read_docked
from solver.problems import LeastSquaresProblem

from . import measured
from .flown import FlownCase, flown_case
from .params import LSQ_ATTITUDES

MAX_BYTES = 64 * 1024
"""Largest readings file the page takes (64 KiB: six attitudes take under 2 KiB)."""
TOO_LARGE = "the input's numbers are too large to compute with: the result is not finite"


class ReadingsError(ValueError):
    """Readings that cannot be shown; ``str()`` is the one line ``imu-solve docked`` prints
    for them (``imu-solve: error: ...``), :attr:`reason` the same without the prefix."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(cli.one_line(reason))


def _lsq_refusal(name: str, k: int) -> str:
    return (
        f"{name}: the explorer shows least squares over {LSQ_ATTITUDES[0]} to "
        f"{LSQ_ATTITUDES[-1]} attitudes, and these readings have {k}"
    )


def load(name: str, data: bytes) -> FlownCase:
    """The readings in ``data`` (a file called ``name``), read as ``imu-solve docked`` reads
    them; :class:`ReadingsError` with the command's message if it would refuse them, or if
    the explorer cannot show them (more attitudes than its sliders)."""
    name = clip(Path(name).name or "readings", 80)
    try:
        doc: Any = cli_base.decode(name, data, MAX_BYTES)
    except cli_base.CliError as exc:
        raise ReadingsError(str(exc)) from None
    k = _attitudes(doc)
    if k is not None and k > LSQ_ATTITUDES[-1]:  # refused from its shape: nothing read
        raise ReadingsError(_lsq_refusal(name, k))
    try:
        problem = read_docked(doc)
    except OverflowError:
        raise ReadingsError(TOO_LARGE) from None
    except ValueError as exc:
        raise ReadingsError(in_json_words(str(exc))) from None
    k = len(problem.csm_gimbals)
    if isinstance(problem, LeastSquaresProblem) and k not in LSQ_ATTITUDES:
        raise ReadingsError(_lsq_refusal(name, k))
    about = doc.get("about") if isinstance(doc.get("about"), dict) else None
    case = flown_case(problem, about, file=name)
    refusal = measured.measure(case).refusal
    if refusal is not None:
        raise ReadingsError(refusal)
    return case


def busy(name: str) -> str:
    """The message for an upload sent while the tab's last one is still arriving or being
    opened (one at a time per tab: 40 in a burst stalled every other tab)."""
    return (
        f"cannot read {clip(name, 80)}: this tab is still opening the file before it; "
        "open it again once that is done"
    )


def not_as_declared(name: str) -> str:
    """The message for an upload whose parts do not hold the bytes its start declared."""
    return f"cannot read {clip(name, 80)}: its parts do not hold the size it declared"


def _attitudes(doc: Any) -> int | None:
    """How many attitudes a least-squares document lists (None: not one, or no list)."""
    if not isinstance(doc, dict) or doc.get("mode") != "lsq":
        return None
    rows = doc.get("csm_gimbals_deg")
    return len(rows) if isinstance(rows, list) else None


def too_large(name: str, size: int) -> str:
    """The message for an upload over :data:`MAX_BYTES` (refused before it is buffered)."""
    return (
        f"cannot read {clip(name, 80)}: it is larger than the input limit of "
        f"{MAX_BYTES // 1024} KiB ({MAX_BYTES} bytes); it has {size} bytes"
    )


def load_path(path: str | Path) -> FlownCase:
    """The readings of the file at ``path`` (``imu-explorer FILE.json``)."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as exc:
        raise ReadingsError(f"cannot read {clip(str(path), 80)}: {exc.strerror or exc}") from None
    return load(p.name, data)
