"""The policy module: every message quotes its thresholds from the constants."""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import numpy as np
import pytest

from solver import DEG, docked_torquing_angles, star_torquing_angles
from solver import simulate as sim
from solver.policy import (
    GIMBAL_LOCK_WARN,
    POOR_PHI,
    POOR_THETA,
    deg_text,
    mga_message,
    phi_degenerate_message,
    poor_theta_range,
)
from solver.rotations import random_rotations, rotation_about

SOLVER = Path(__file__).resolve().parents[1] / "solver"
THRESHOLD_TEXT = re.compile(r"\b(30|70|150)(\.0)? deg|\b30-150\b")


def _message_strings(tree: ast.AST) -> list[tuple[int, str]]:
    """String constants that are not docstrings, with their line numbers."""
    docstrings = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            if isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
    for node in ast.walk(tree):  # attribute docstrings: a string statement after an assignment
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant):
            docstrings.add(id(node.value))
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, str)
        and id(node) not in docstrings
    ]


@pytest.mark.parametrize("path", sorted(SOLVER.glob("*.py")), ids=lambda p: p.name)
def test_no_threshold_written_into_a_message(path: Path) -> None:
    found = [
        f"{path.name}:{line}: {text!r}"
        for line, text in _message_strings(ast.parse(path.read_text()))
        if THRESHOLD_TEXT.search(text)
    ]
    assert not found, "thresholds written into messages instead of taken from the constants"


def test_the_scanner_finds_a_written_threshold() -> None:
    tree = ast.parse(
        'def f(x):\n    """30 deg in a docstring is fine."""\n    return f"{x} is below 30 deg"\n'
    )
    assert [t for _, t in _message_strings(tree) if THRESHOLD_TEXT.search(t)] == [
        " is below 30 deg"
    ]


def test_threshold_texts() -> None:
    assert deg_text(POOR_PHI) == "30"
    assert poor_theta_range() == "30-150"
    assert "above 70 deg" in mga_message(math.sin(75 * DEG))
    assert f"{mga_message(math.sin(75 * DEG))}".startswith("a reading: |MGA| = 75.00 deg")
    assert "between 30 and 150 deg" in phi_degenerate_message(1, 1e-4, 1e-4)[0]
    assert GIMBAL_LOCK_WARN == pytest.approx(70 * DEG)


def test_messages_quote_the_thresholds() -> None:
    """A poor geometry's warnings quote the constants (30 deg, 30-150 deg)."""
    rng = np.random.default_rng(5)
    start = random_rotations(rng)
    axes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    att = sim.maneuver(start, axes, np.array([20.0, 60.0]) * DEG)
    r = sim.simulate_docked(att, refsmmat_csm=np.eye(3), refsmmat_lm=np.eye(3))
    sol = docked_torquing_angles(r.csm_gimbals, r.lm_gimbals)
    assert any(f"below {deg_text(POOR_PHI)} deg" in w for w in sol.warnings)
    stars = np.array([[1.0, 0.0, 0.0], rotation_about(np.array([0.0, 0, 1]), 10 * DEG)[:, 0]])
    s = star_torquing_angles(stars, stars, np.eye(3))
    assert any(f"outside {poor_theta_range()} deg" in w for w in s.warnings)
    assert POOR_THETA == pytest.approx(30 * DEG)
