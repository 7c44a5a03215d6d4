"""The import contracts of ``solver`` (issue 17) and ``explorer`` (issue 25), read from the
source with ``ast``:

- ``solver`` never imports ``explorer``;
- the simulator imports no method module, not even through another module;
- the two-star method imports no docked module;
- the layers only point down: a module imports only modules of lower layers;
- no private name (``_x``) of one module is used by another, in ``solver`` and ``explorer``;
- the explorer's floors (its folders) point only down, and no import circle runs anywhere
  in ``explorer``; ``text/`` and ``scene/`` take nothing from ``solver`` but types, units and
  pure formatting helpers (every solver call is ``scenario/``'s);
- viser's, websockets' and msgspec's private names appear in ``explorer/viser_door.py``
  alone: not elsewhere in ``explorer``, nor in the tests or the benchmarks;
- no module of ``explorer`` is over 400 lines, no class of ``solver`` or ``explorer`` over 250.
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


EXPLORER = ROOT / "explorer"
MODULES = {p.stem for p in SOLVER.glob("*.py")} | {p.stem for p in EXPLORER.rglob("*.py")}
"""Module names: a private module (``_batch``) may be imported, its private names not."""


def tree_modules(package: Path) -> dict[str, ast.Module]:
    """Every module under ``package``, its subfolders' too, by dotted name (``tab.session``)."""
    return {
        ".".join(p.relative_to(package).with_suffix("").parts): ast.parse(p.read_text(), str(p))
        for p in sorted(package.rglob("*.py"))
    }


def private_uses(package: Path, name: str) -> list[str]:
    """Every private name of another module used in ``package``."""
    return [
        u
        for mod, tree in tree_modules(package).items()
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


@pytest.mark.parametrize("package", ["solver", "explorer", "benchmarks", "tests"])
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
        for mod, tree in tree_modules(ROOT / package).items()
        for line in long_classes(tree, f"{package}.{mod}")
    ]
    assert found == [], f"split these classes (at most {MAX_CLASS_LINES} lines each): {found}"


def test_the_class_length_check_can_fail() -> None:
    body = "".join(f"    x{i} = {i}\n" for i in range(MAX_CLASS_LINES - 1))
    assert long_classes(ast.parse("class Fits:\n" + body)) == []
    assert long_classes(ast.parse("class TooLong:\n" + body + "    y = 0\n")) == [
        f":1: TooLong is {MAX_CLASS_LINES + 1} lines"
    ]


# The explorer: a house of floors ----------------------------------------------------------

FLOORS: list[set[str]] = [
    {"scenario", "viser_door"},
    {"text", "scene"},
    {"tab"},
    {"server"},
    {"cli", "notebook"},
    {"__init__", "__main__"},
]
"""The explorer's floors, ground first: each top-level folder (or module) of ``explorer``
imports only from floors below its own, or from its own folder.  Floor-mates are side by
side: ``scenario/`` (every solver call) beside ``viser_door`` (every private name of viser),
``text/`` (the panel's words) beside ``scene/`` (the 3D scenes)."""
FLOOR = {room: i for i, floor in enumerate(FLOORS) for room in floor}


def explorer_imports(tree: ast.Module, module: str, modules: set[str]) -> set[str]:
    """The modules of ``explorer`` (of ``modules``, dotted from the package: ``tab.session``)
    that ``tree``, the module ``module``, imports, and other top-level packages as
    ``"<name>"``.  ``from .x import y`` is the module ``x.y`` if there is one, else ``x``."""
    package = module.split(".")[:-1]

    def resolved(parts: list[str]) -> str:
        dotted = ".".join(parts)
        return dotted if dotted in modules else f"{dotted}.__init__"

    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = [*base, *(node.module.split(".") if node.module else [])]
            elif (node.module or "").split(".")[0] == "explorer":
                target = (node.module or "").split(".")[1:]
            else:
                out.add(f"<{(node.module or '').split('.')[0]}>")
                continue
            for a in node.names:
                sub = ".".join([*target, a.name])
                out.add(sub if sub in modules or f"{sub}.__init__" in modules else "")
            if not any(".".join([*target, a.name]) in modules for a in node.names):
                out.add(resolved(target))
        elif isinstance(node, ast.Import):
            for a in node.names:
                top, _, rest = a.name.partition(".")
                out.add(resolved(rest.split(".")) if top == "explorer" and rest else f"<{top}>")
    out.discard("")
    return {
        m.removesuffix(".__init__") if m.removesuffix(".__init__") in modules else m for m in out
    }


@cache
def explorer_graph() -> dict[str, set[str]]:
    mods = tree_modules(EXPLORER)
    return {m: explorer_imports(tree, m, set(mods)) for m, tree in mods.items()}


def room(module: str) -> str:
    """The floor's room a module is in: its top-level folder, or itself."""
    return module.split(".")[0]


def floor_violations(graph: dict[str, set[str]]) -> list[str]:
    """Every import that does not point to a lower floor (or within its own folder)."""
    out = []
    for m, deps in graph.items():
        for d in deps:
            if d.startswith("<") or room(d) == room(m):
                continue
            if FLOOR[room(d)] >= FLOOR[room(m)]:
                out.append(f"{m} (floor {FLOOR[room(m)]}) imports {d} (floor {FLOOR[room(d)]})")
    return sorted(out)


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import circles of ``graph`` (its strongly connected parts of two or more, or a
    module importing itself), by Tarjan's algorithm."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w.startswith("<") or w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                part.append(w)
                if w == v:
                    break
            if len(part) > 1 or v in graph.get(v, ()):
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_every_explorer_module_is_on_a_floor() -> None:
    assert {room(m) for m in explorer_graph()} <= set(FLOOR), "add the new folder to FLOORS"


def test_explorer_floors_point_down() -> None:
    assert floor_violations(explorer_graph()) == []


def test_no_import_circle_in_explorer() -> None:
    assert circles(explorer_graph()) == []


SOLVER_FOR_WORDS = {
    "ARCSEC",
    "DEG",
    "CDU_COUNT",
    "Dispersion",
    "Method",
    "PlanMode",
    "echo",
    "units",
}
"""What ``text/`` and ``scene/`` may take from ``solver``: the units, types they read, and
the pure formatting helpers (``solver.echo``, ``solver.units``).  Every computation is
``scenario/``'s: the page shows what the scenario computed once."""


def solver_uses(tree: ast.Module) -> set[str]:
    """What a module takes from ``solver``: ``from solver import X`` and ``solver.X`` as X,
    ``from solver.m import ...`` and ``import solver.m`` as the module m."""
    out: set[str] = set()
    aliases: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            top, _, rest = node.module.partition(".")
            if top == "solver":
                out.update([rest.split(".")[0]] if rest else [a.name for a in node.names])
        elif isinstance(node, ast.Import):
            for a in node.names:
                top, _, rest = a.name.partition(".")
                if top == "solver":
                    if rest:
                        out.add(rest.split(".")[0])
                    aliases.add(a.asname or "solver")
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            if node.value.id in aliases:
                out.add(node.attr)
    return out


@pytest.mark.parametrize("floor", ["text", "scene"])
def test_words_and_scenes_take_no_computation_from_solver(floor: str) -> None:
    taken = {
        f"{m}: {name}"
        for m, tree in tree_modules(EXPLORER / floor).items()
        for name in solver_uses(tree) - SOLVER_FOR_WORDS
    }
    assert taken == set(), "compute it in explorer/scenario/, once, and pass the result down"


MAX_MODULE_LINES = {"solver": 450, "explorer": 400}
"""Issues 29 and 25: no module of ``solver`` or of ``explorer`` is longer than this; a longer
one holds more than one job (split it by job, keeping its public names importable where they
were)."""


def long_modules(package: Path, limit: int) -> list[str]:
    """Every module under ``package`` over ``limit`` lines, with its length."""
    return [
        f"{p.relative_to(package)} is {n} lines"
        for p in sorted(package.rglob("*.py"))
        if (n := len(p.read_text().splitlines())) > limit
    ]


@pytest.mark.parametrize("package", sorted(MAX_MODULE_LINES))
def test_no_module_over_its_packages_limit(package: str) -> None:
    limit = MAX_MODULE_LINES[package]
    found = long_modules(ROOT / package, limit)
    assert found == [], f"split these by job (at most {limit} lines): {found}"


# viser's private names: one door -----------------------------------------------------------

LIBRARIES = ("viser", "websockets", "msgspec")
DOOR = "viser_door.py"


@cache
def library_private_names() -> frozenset[str]:
    """Every private name (``_x``) the installed viser, websockets and msgspec use as an
    attribute or define, and their private modules."""
    import importlib.util

    names: set[str] = set()
    for lib in LIBRARIES:
        spec = importlib.util.find_spec(lib)
        if spec is None or not spec.submodule_search_locations:
            continue
        for root in spec.submodule_search_locations:
            for p in Path(root).rglob("*.py"):
                if p.stem.startswith("_") and not p.stem.startswith("__"):
                    names.add(p.stem)
                for node in ast.walk(ast.parse(p.read_text(errors="replace"))):
                    name = getattr(node, "attr", None) or getattr(node, "name", None)
                    if isinstance(node, ast.Attribute | ast.FunctionDef | ast.ClassDef) and (
                        isinstance(name, str) and name.startswith("_") and not name.startswith("__")
                    ):
                        names.add(name)
    return frozenset(names)


def library_private_uses(tree: ast.Module, names: frozenset[str], where: str = "") -> list[str]:
    """In ``tree``: imports of a private module or name of viser, websockets or msgspec;
    ``x._y`` where ``_y`` is one of their private ``names`` (``x`` not ``self`` or ``cls``);
    and an assignment to an attribute of one of their modules (a patch)."""
    found = []
    aliases: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            parts = node.module.split(".")
            if parts[0] in LIBRARIES:
                aliases.update(a.asname or a.name for a in node.names)
                private = [p for p in parts[1:] if p.startswith("_")]
                private += [a.name for a in node.names if a.name.startswith("_")]
                if private:
                    found.append(f"{where}:{node.lineno}: from {node.module} import {private}")
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if parts[0] in LIBRARIES:
                    aliases.add(a.asname or parts[0])
                    if any(p.startswith("_") for p in parts[1:]):
                        found.append(f"{where}:{node.lineno}: import {a.name}")
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and node.attr in names
            and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"))
        ):
            found.append(f"{where}:{node.lineno}: .{node.attr}")
        if isinstance(node, ast.Assign | ast.AugAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                base = t
                while isinstance(base, ast.Attribute):
                    base = base.value
                if (
                    isinstance(t, ast.Attribute)
                    and isinstance(base, ast.Name)
                    and base.id in aliases
                ):
                    found.append(f"{where}:{node.lineno}: patches {base.id}...{t.attr}")
    return found


@pytest.mark.parametrize("package", ["explorer", "tests", "benchmarks"])
def test_viser_private_names_go_through_one_door(package: str) -> None:
    names = library_private_names()
    assert len(names) > 50, "viser's source was not found"
    found = [
        u
        for p in sorted((ROOT / package).rglob("*.py"))
        if p.relative_to(ROOT) != Path("explorer", DOOR)
        for u in library_private_uses(ast.parse(p.read_text()), names, str(p.relative_to(ROOT)))
    ]
    assert found == [], f"use explorer/{DOOR} (or viser's public API): {found}"


def test_the_explorer_contract_can_fail() -> None:
    # Floors: a scene importing the tab, a scenario importing the text, text beside scene.
    graph = {
        "scene.stack": {"tab.state", "<viser>"},
        "scenario.docked": {"text.words"},
        "text.docked": {"scene.poses"},
        "tab.state": {"scenario.view"},
    }
    assert len(floor_violations(graph)) == 3
    # A circle of three, across floors or inside one.
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"tab.x": {"tab.y"}, "tab.y": {"tab.x"}}) == [["tab.x", "tab.y"]]
    # Relative imports resolve inside the folder and across it.
    tree = ast.parse(
        "from .state import S\nfrom ..scenario.view import V\nfrom . import panel\n"
        "from ..scenario import presets\nimport explorer.cli\n"
    )
    known = {"tab.state", "scenario.view", "tab.panel", "scenario.presets", "cli"}
    assert explorer_imports(tree, "tab.session", known) == known
    # text/ and scene/: a solver function is refused, units and types are not.
    taken = solver_uses(
        ast.parse(
            "import solver\nfrom solver import DEG\nfrom solver.transfer import f\n"
            "x = solver.transfer_lm_gimbals(1) + solver.ARCSEC\n"
        )
    )
    assert taken - SOLVER_FOR_WORDS == {"transfer", "transfer_lm_gimbals"}
    # viser's private names, and a patch of its modules.
    names = frozenset({"_impl", "_websock_server"})
    code = (
        "import viser\nfrom viser import _messages\nimport websockets.asyncio.server\n"
        "u = handle._impl.uuid\nw = self._websock_server\nv = server._websock_server\n"
        "websockets.asyncio.server.serve = None\nviser.infra.WebsockServer = object\n"
    )
    assert len(library_private_uses(ast.parse(code), names)) == 5
    assert library_private_uses(ast.parse("self._impl = 1\nx = pool._procs\n"), names) == []


def test_the_module_length_check_can_fail(tmp_path: Path) -> None:
    (tmp_path / "fits.py").write_text("x = 0\n" * 400)
    assert long_modules(tmp_path, 400) == []
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "long.py").write_text("x = 0\n" * 401)
    assert long_modules(tmp_path, 400) == ["sub/long.py is 401 lines"]
