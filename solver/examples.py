"""The sample inputs of ``imu-solve``, by name: ``assets/examples/`` of the repository, which
the wheel carries as ``solver/examples/`` so that a pip user has them too.

``imu-solve example NAME`` prints one (``--list`` names them all); its output is the input of
the command of the same first word: ``imu-solve example docked | imu-solve docked -``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

_HERE = Path(__file__).resolve().parent
FOLDERS = (_HERE / "examples", _HERE.parent / "assets" / "examples")
"""Where the files are: in an installed wheel, then in the repository."""


@dataclass(frozen=True)
class Example:
    """One sample input.

    Attributes
    ----------
    name : str
        Its name for ``imu-solve example NAME``; the first word is the command that reads it.
    file : str
        Its file name in ``assets/examples/``.
    command : str
        The ``imu-solve`` command that reads it.
    text : str
        What it is, in a few words.
    """

    name: str
    file: str
    command: str
    text: str


EXAMPLES = (
    Example("docked", "docked_mode1.json", "docked", "three docked attitudes (mode 1)"),
    Example("docked-mode2", "docked_mode2.json", "docked", "two attitudes and the X axis (mode 2)"),
    Example("docked-refsmmat", "docked_refsmmat.json", "docked", "mode 1 with two REFSMMATs given"),
    Example("docked-lsq", "docked_lsq.json", "docked", "five attitudes, least squares"),
    Example("stars", "stars.json", "stars", "two star sightings (1972 fine alignment)"),
    Example("transfer", "transfer.json", "transfer", "the conventional transfer"),
    Example("plan", "plan.json", "plan", "a mode-1 maneuver plan"),
)
BY_NAME = {e.name: e for e in EXAMPLES}


def read(name: str) -> str:
    """The JSON text of the sample input ``name``.

    Parameters
    ----------
    name : str
        One of the names of :data:`EXAMPLES` (``"docked"``, ``"stars"``, ...).

    Returns
    -------
    str
        The file's text, as it is on disk (degrees throughout).

    Raises
    ------
    KeyError
        ``name`` is not a sample's name (the message lists the names).
    FileNotFoundError
        Neither the wheel's folder nor the repository's has the file (a broken install).

    Examples
    --------
    >>> import json
    >>> from solver.examples import read
    >>> json.loads(read("transfer"))
    {'csm_gimbals_deg': [12.0, 8.0, 35.0], 'docking_index_deg': 0.0}
    """
    example = BY_NAME.get(name)
    if example is None:
        raise KeyError(f"no example named {name!r}; the names are {', '.join(BY_NAME)}")
    for folder in FOLDERS:
        path = folder / example.file
        if path.is_file():
            return path.read_text(encoding="utf-8")
    raise FileNotFoundError(f"{example.file} is in none of {', '.join(map(str, FOLDERS))}")


def listing() -> str:
    """The names and what each is, one a line, as ``imu-solve example --list`` prints them."""
    width = max(len(e.name) for e in EXAMPLES)
    return "\n".join(f"{e.name:<{width}s}  {e.text} (imu-solve {e.command})" for e in EXAMPLES)
