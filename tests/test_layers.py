"""The import contract of ``solver`` (issue 17), read from the source with ``ast``:

- ``solver`` never imports ``explorer``;
- the simulator imports no method module, not even through another module;
- the two-star method imports no docked module;
- the layers only point down: a module imports only modules of lower layers;
- no private name (``_x``) of one module is used by another, in ``solver`` and ``explorer``.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOLVER = ROOT / "solver"

LAYERS: list[set[str]] = [
    {
        "units",
        "errors",
        "flags",
        "rotations",
        "echo",
        "_workers",
        "tally",
        "examples",
        "progress",
        "cli_signals",
        "least_squares_algebra",
    },
    {"checks", "cdu_trig", "noise", "methods"},
    {"_components", "gimbals", "policy", "_batch", "json_values"},
    {
        "frames",
        "_cases",
        "platform",
        "_results",
        "_dispersion_checks",
        "predicted_error",
        "_sim_parts",
    },
    {"tangents", "eigen_messages", "least_squares_messages", "truth"},
    {"eigen", "stars", "transfer", "least_squares", "accuracy", "simulate"},
    {"planner", "_pipeline", "study_geometry"},
    {"study", "problems", "json_output"},
    {"json_dispersion", "dispersion_result"},
    {"jsonio", "dispersion"},
    {"cli_base", "dispersion_plot", "_scheduler", "cli_display", "dispersion_display"},
    {"cli_options", "cli_cluster", "cli_solve"},
    {"cli_accuracy", "cli_dispersion"},
    {"cli"},
    {"display"},
    {"__init__", "__main__"},
]
"""Bottom first.  Within a layer no module imports another: the methods are side by side."""
RANK = {m: i for i, layer in enumerate(LAYERS) for m in layer}
METHODS = {"eigen", "stars", "transfer", "least_squares", "accuracy", "planner"}
DOCKED = {"eigen", "transfer", "least_squares", "accuracy", "planner", "_pipeline", "study"}


def package_modules(package: Path) -> dict[str, ast.Module]:
    return {p.stem: ast.parse(p.read_text(), str(p)) for p in sorted(package.glob("*.py"))}


def imports(tree: ast.Module, package: str) -> set[str]:
    """Modules of ``package`` that ``tree`` imports (relative or absolute), and other
    top-level packages as ``"<name>"``."""
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if (
                node.level == 1
                or node.module == package
                or (node.module or "").startswith(package + ".")
            ):
                base = (
                    (node.module or "").removeprefix(package).lstrip(".")
                    if node.level == 0
                    else (node.module or "")
                )
                if base:
                    out.add(base.split(".")[0])
                else:  # from . import x, y
                    out.update(a.name for a in node.names)
            elif node.level == 0 and node.module:
                out.add(f"<{node.module.split('.')[0]}>")
        elif isinstance(node, ast.Import):
            for a in node.names:
                top, _, rest = a.name.partition(".")
                out.add(rest.split(".")[0] if top == package and rest else f"<{top}>")
    return out


@cache
def graph() -> dict[str, set[str]]:
    mods = package_modules(SOLVER)
    return {
        m: {i for i in imports(t, "solver") if i in mods or i.startswith("<")}
        for m, t in mods.items()
    }


def reachable(start: str) -> set[str]:
    seen: set[str] = set()
    todo = [start]
    while todo:
        for nxt in graph().get(todo.pop(), set()):
            if nxt not in seen and not nxt.startswith("<"):
                seen.add(nxt)
                todo.append(nxt)
    return seen


def test_every_module_has_a_layer() -> None:
    assert set(graph()) == set(RANK), "add the new module to LAYERS"


def test_solver_never_imports_explorer() -> None:
    assert not [m for m, deps in graph().items() if {"<explorer>", "<viser>"} & deps]


def test_simulator_imports_no_method() -> None:
    assert not reachable("simulate") & (METHODS | {"_pipeline", "_batch", "frames", "tangents"})
    # It shares eq 1 (gimbals.smnb) with the methods, and nothing else of theirs but the
    # input checks; its geometry (truth) is its own, held to the same.
    own = {"checks", "gimbals", "rotations", "units"}
    assert {d for d in graph()["simulate"] if not d.startswith("<")} <= own | {"truth"}
    assert {d for d in graph()["truth"] if not d.startswith("<")} <= own


def test_two_star_method_imports_no_docked_module() -> None:
    assert not reachable("stars") & DOCKED


@pytest.mark.parametrize("module", sorted(RANK))
def test_layers_point_down(module: str) -> None:
    up = {d for d in graph()[module] if not d.startswith("<") and RANK[d] >= RANK[module]}
    assert not up, f"{module} (layer {RANK[module]}) imports {sorted(up)} from its layer or above"


MODULES = {p.stem for p in SOLVER.glob("*.py")} | {p.stem for p in (ROOT / "explorer").glob("*.py")}
"""Module names: a private module (``_batch``) may be imported, its private names not."""


def private_uses(package: Path, name: str) -> list[str]:
    """Every private name of another module used in ``package``."""
    return [
        u
        for mod, tree in package_modules(package).items()
        for u in private_uses_of(tree, f"{name}.{mod}")
    ]


def private_uses_of(tree: ast.Module, where: str = "") -> list[str]:
    """``from .x import _y`` and ``x._y``, where ``x`` is a module of ``solver`` or ``explorer``."""
    found = []
    aliases: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            ours = node.level > 0 or (node.module or "").split(".")[0] in {"solver", "explorer"}
            for a in node.names if ours else ():
                if a.name.startswith("_") and not a.name.startswith("__") and a.name not in MODULES:
                    found.append(f"{where}:{node.lineno}: import {a.name}")
                aliases.add(a.asname or a.name)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] in {"solver", "explorer"}:
                    aliases.add(a.asname or a.name.split(".")[0])
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and node.attr.startswith("_")
            and not node.attr.startswith("__")
            and isinstance(node.value, ast.Name)
            and node.value.id in aliases
        ):
            found.append(f"{where}:{node.lineno}: {node.value.id}.{node.attr}")
    return found


@pytest.mark.parametrize("package", ["solver", "explorer", "benchmarks", "tests", "tests/helpers"])
def test_no_private_name_crosses_modules(package: str) -> None:
    """The benchmarks and the tests too: what they need is public in its module."""
    assert private_uses(ROOT / package, package) == []


def test_the_contract_can_fail() -> None:
    tree = ast.parse("from .eigen import _kernel\nfrom . import accuracy\nx = accuracy._sigma\n")
    assert imports(tree, "solver") == {"eigen", "accuracy"}
    assert len(private_uses_of(tree)) == 2
    assert private_uses_of(ast.parse("from . import _batch\nn = _batch.CHUNK\n")) == []
    assert "<explorer>" in imports(ast.parse("import explorer.model"), "solver")


MAX_CLASS_LINES = 250
"""Issue 15 item 9: no class of ``solver`` or ``explorer`` is longer than this (from its
``class`` line to its last, as ``ast`` counts them): a longer one holds more than one role."""


def long_classes(tree: ast.Module, where: str = "") -> list[str]:
    """Every class in ``tree`` (nested ones too) over :data:`MAX_CLASS_LINES` lines."""
    return [
        f"{where}:{node.lineno}: {node.name} is {length} lines"
        for node in ast.walk(tree)
        if isinstance(node, ast.ClassDef)
        and node.end_lineno is not None
        and (length := node.end_lineno - node.lineno + 1) > MAX_CLASS_LINES
    ]


@pytest.mark.parametrize("package", ["solver", "explorer"])
def test_no_class_over_250_lines(package: str) -> None:
    found = [
        line
        for mod, tree in package_modules(ROOT / package).items()
        for line in long_classes(tree, f"{package}.{mod}")
    ]
    assert found == [], f"split these classes (at most {MAX_CLASS_LINES} lines each): {found}"


def test_the_class_length_check_can_fail() -> None:
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_CLASS_LINES - 1))
    assert long_classes(ast.parse("class Fits:\n" + body)) == []
    assert long_classes(ast.parse("class TooLong:\n" + body + "    y = 0\n")) == [
        f":1: TooLong is {MAX_CLASS_LINES + 1} lines"
    ]


MAX_MODULE_LINES = 450
"""Issue 29 item 5: no module of ``solver`` is longer than this; a longer one holds more than
one job (split it by job, keeping its public names importable where they were)."""


def long_modules(package: Path) -> list[str]:
    """Every module of ``package`` over :data:`MAX_MODULE_LINES` lines, with its length."""
    found = []
    for path in sorted(package.glob("*.py")):
        n = len(path.read_text().splitlines())
        if n > MAX_MODULE_LINES:
            found.append(f"{path.name} is {n} lines")
    return found


def test_no_solver_module_over_450_lines() -> None:
    assert long_modules(SOLVER) == [], f"split these modules by job: {long_modules(SOLVER)}"


def test_the_module_length_check_can_fail(tmp_path: Path) -> None:
    (tmp_path / "fits.py").write_text("x = 0\n" * MAX_MODULE_LINES)
    (tmp_path / "too_long.py").write_text("x = 0\n" * (MAX_MODULE_LINES + 1))
    assert long_modules(tmp_path) == [f"too_long.py is {MAX_MODULE_LINES + 1} lines"]
