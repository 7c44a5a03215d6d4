"""Every public name of :mod:`solver` has a complete numpydoc docstring, as numpydoc's own
parser (``numpydoc.docscrape``, what the Sphinx extension renders from) reads it.

A function: Parameters (every argument of its signature, each with a type, and none that
it does not take), Returns, Raises, See Also and Examples.  A class: Attributes naming
every field of a dataclass or member of an enum, each with a type, and Examples.  A
parsing problem numpydoc warns about (an unknown section, a malformed one) fails too
(``filterwarnings = error``).
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import inspect
import re
from pathlib import Path

import pytest
from numpydoc.docscrape import ClassDoc, FunctionDoc

import solver

FUNCTIONS = [
    n
    for n in solver.__all__
    if callable(getattr(solver, n)) and not inspect.isclass(getattr(solver, n))
]
CLASSES = [n for n in solver.__all__ if inspect.isclass(getattr(solver, n))]
FUNCTION_SECTIONS = ("Parameters", "Returns", "Raises", "See Also", "Examples")
API = (Path(__file__).resolve().parents[1] / "docs" / "api.rst").read_text()
BEYOND_ALL = re.findall(r"^   (\w+\.\w+)$", API, re.M)
"""The names the API reference lists beyond ``__all__`` (the simulator, rotations, JSON)."""


def resolve(name: str) -> object:
    module, _, attr = name.rpartition(".")
    return getattr(importlib.import_module(f"solver.{module}") if module else solver, attr)


BEYOND_FUNCTIONS = [n for n in BEYOND_ALL if not inspect.isclass(resolve(n))]
BEYOND_CLASSES = [n for n in BEYOND_ALL if inspect.isclass(resolve(n))]


def documented(items: list) -> dict[str, str]:
    """name -> type of each entry of a Parameters or Attributes section ("a, b : T" is two)."""
    out = {}
    for item in items:
        for name in item.name.split(","):
            out[name.strip()] = item.type.strip()
    return out


def test_the_lists_are_the_public_api():
    assert len(FUNCTIONS) == 19 and len(CLASSES) == 13
    assert (
        "simulate.simulate_docked" in BEYOND_FUNCTIONS
        and "problems.DockedProblem" in BEYOND_CLASSES
    )


@pytest.mark.parametrize("name", FUNCTIONS + BEYOND_FUNCTIONS)
def test_every_public_function_has_every_section(name):
    func = resolve(name)
    doc = FunctionDoc(func)
    missing = [s for s in FUNCTION_SECTIONS if not doc[s]]
    assert not missing, f"{name}: no {', '.join(missing)} section"
    params = documented(doc["Parameters"])
    taken = [p for p in inspect.signature(func).parameters if p not in ("self", "cls")]
    assert sorted(params) == sorted(taken), f"{name}: documents {sorted(params)}, takes {taken}"
    untyped = [p for p, t in params.items() if not t]
    assert not untyped, f"{name}: no type for {untyped}"
    for r in doc["Returns"]:
        assert r.type or r.name, f"{name}: a Returns entry with no type"


@pytest.mark.parametrize("name", CLASSES + BEYOND_CLASSES)
def test_every_public_class_has_attributes_and_examples(name):
    cls = resolve(name)
    assert inspect.isclass(cls)
    doc = ClassDoc(cls)
    assert doc["Examples"], f"{name}: no Examples section"
    attributes = documented(doc["Attributes"])
    assert attributes, f"{name}: no Attributes section"
    if dataclasses.is_dataclass(cls):
        expected = {f.name for f in dataclasses.fields(cls)}
    elif issubclass(cls, enum.Enum):
        expected = set(cls.__members__)
    else:
        expected = set()
    assert expected <= set(attributes), f"{name}: no entry for {sorted(expected - set(attributes))}"
    untyped = [a for a, t in attributes.items() if not t]
    assert not untyped, f"{name}: no type for {untyped}"
