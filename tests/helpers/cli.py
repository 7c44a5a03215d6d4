"""Running ``imu-solve`` in-process from the CLI tests."""

from __future__ import annotations

import json
from pathlib import Path

from solver import cli


def run(capsys, *argv: str) -> tuple[int, str, str]:
    """``imu-solve ARGV`` in this process: exit status, stdout, stderr."""
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def write(tmp_path: Path, doc: object, name: str = "in.json") -> str:
    """``doc`` (JSON-encoded unless it is already text) as a file; its path."""
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return str(p)
