"""The documentation's examples run and print what they show; the API reference is complete.

Three kinds of example, all compared with their printed output:

- the Examples section of every docstring in ``solver`` (doctest, one test per docstring);
- every ``pycon`` block of the README and of the pages in ``docs/`` (doctest, one session
  per page, run from the repository root so that ``assets/...`` paths work);
- every ``uv run imu-solve ...`` command followed by a bare code block: the CLI prints
  exactly that block.

The site itself is built by ``.ci/run`` (``sphinx-build -W``), not here.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re
import shlex
from pathlib import Path

import pytest
from helpers.cli import run

import solver

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = [ROOT / "README.md", *sorted(DOCS.glob("*.md")), DOCS / "api.rst"]
FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS
PUBLIC = [
    n for n in solver.__all__ if inspect.isclass(getattr(solver, n)) or callable(getattr(solver, n))
]


def page_id(path: Path) -> str:
    return str(path.relative_to(ROOT))


def pycon_blocks(text: str) -> list[tuple[int, str]]:
    """(line, code) of every pycon block: Markdown fences and reST code-block directives."""
    blocks = [
        (text[: m.start()].count("\n") + 2, m.group(1))
        for m in re.finditer(r"^```pycon\n(.*?)^```", text, re.S | re.M)
    ]
    for m in re.finditer(r"^\.\. code-block:: pycon\n\n((?:   .*\n|\n)+)", text, re.M):
        code = "\n".join(line[3:] for line in m.group(1).splitlines())
        blocks.append((text[: m.start()].count("\n") + 3, code.strip("\n") + "\n"))
    return blocks


def run_doctests(tests: list[doctest.DocTest]) -> None:
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    out: list[str] = []
    for t in tests:
        runner.run(t, out=out.append)
    assert runner.failures == 0, "".join(out)


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_pycon_examples_print_what_they_show(page, monkeypatch):
    monkeypatch.chdir(ROOT)
    parser = doctest.DocTestParser()
    globs: dict[str, object] = {}  # one session per page: later blocks use earlier names
    tests = [
        parser.get_doctest(code, globs, f"{page_id(page)} block", page_id(page), line)
        for line, code in pycon_blocks(page.read_text())
    ]
    if page.name == "README.md":
        assert tests, "the README shows a library example"
    run_doctests(tests)


def cli_examples(text: str) -> list[tuple[str, str]]:
    """(command, shown output) of every ``uv run imu-solve ...`` block followed by a bare one."""
    pattern = r"^```sh\n(uv run imu-solve [^\n]*)\n```\n\n```\n(.*?)^```"
    return [(m.group(1), m.group(2)) for m in re.finditer(pattern, text, re.S | re.M)]


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_cli_examples_print_what_they_show(page, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)  # the examples name files relative to the repository
    for command, shown in cli_examples(page.read_text()):
        status, out, err = run(
            capsys, *shlex.split(command)[3:]
        )  # in-process, as tests/test_cli.py
        assert status == 0, (command, err)
        assert out == shown, command


def test_the_pages_show_cli_examples():
    shown = {c for page in PAGES for c, _ in cli_examples(page.read_text())}
    for command in ("docked", "transfer", "plan", "stars"):  # a regex typo must not pass all
        assert any(c.startswith(f"uv run imu-solve {command} ") for c in shown), command


def solver_docstring_tests() -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder()
    tests: list[doctest.DocTest] = []
    for info in pkgutil.iter_modules(solver.__path__):
        if info.name == "__main__":
            continue  # importing it runs the CLI
        module = importlib.import_module(f"solver.{info.name}")
        tests += [t for t in finder.find(module) if t.examples]
    tests += [t for t in finder.find(solver) if t.examples]
    return sorted(tests, key=lambda t: t.name)


DOCSTRING_TESTS = solver_docstring_tests()


@pytest.mark.parametrize("test", DOCSTRING_TESTS, ids=lambda t: t.name)
def test_docstring_examples_print_what_they_show(test, monkeypatch):
    monkeypatch.chdir(ROOT)
    run_doctests([test])


def api_reference_names() -> set[str]:
    text = (DOCS / "api.rst").read_text()
    entries = re.findall(r"^\.\. autosummary::\n(?:   :.*\n)*\n((?:   \w+\n)+)", text, re.M)
    names = {n.strip() for block in entries for n in block.split()}
    return names | set(re.findall(r"^\.\. data:: (\w+)", text, re.M))


def test_every_public_name_is_in_the_api_reference():
    assert api_reference_names() == set(solver.__all__)


@pytest.mark.parametrize("name", PUBLIC)
def test_every_public_function_and_class_has_examples(name):
    doc = inspect.getdoc(getattr(solver, name)) or ""
    assert re.search(r"^Examples\n--------\n", doc, re.M), f"{name}: no Examples section"
    examples = doc.split("Examples\n--------\n", 1)[1]
    assert ">>>" in examples, f"{name}: the Examples section has no example"
    assert any(t.name.endswith(f".{name}") for t in DOCSTRING_TESTS), name


def test_the_constants_have_an_example():
    blocks = "".join(code for _, code in pycon_blocks((DOCS / "api.rst").read_text()))
    for name in solver.__all__:
        if name not in PUBLIC:
            assert f"solver.{name}" in blocks, name


def test_the_classroom_page_lists_every_preset_by_its_slug():
    """The slug table of docs/classroom.md is the presets' own (name and slug each)."""
    from explorer.scenario.presets import ALL

    text = (DOCS / "classroom.md").read_text()
    rows = re.findall(r"^\| `([\w-]+)` \| (.+?) \|$", text, re.M)
    assert dict(rows) == {p.slug: p.name for p in ALL}


BEYOND_ALL = re.findall(r"^   (\w+\.\w+)$", (DOCS / "api.rst").read_text(), re.M)
"""The names beyond ``__all__`` the API reference lists (the simulator, rotations, JSON)."""


def test_the_reference_lists_names_beyond_all():
    assert "simulate.simulate_docked" in BEYOND_ALL and "jsonio.read_docked" in BEYOND_ALL


@pytest.mark.parametrize("name", BEYOND_ALL)
def test_every_name_beyond_all_in_the_reference_has_examples(name):
    module, attr = name.split(".")
    doc = inspect.getdoc(getattr(importlib.import_module(f"solver.{module}"), attr)) or ""
    assert re.search(r"^Examples\n--------\n", doc, re.M), f"{name}: no Examples section"
    assert any(t.name == f"solver.{name}" for t in DOCSTRING_TESTS), name


def dotted_names(text: str) -> list[tuple[str, bool]]:
    """(name, is_import_path) of every ``solver.x.y`` the text names."""
    found = []
    for m in re.finditer(r"(\bfrom |\bimport |:mod:`)?\b(solver(?:\.[A-Za-z_]\w*)+)", text):
        found.append((m.group(2).rstrip("."), m.group(1) is not None))
    return found


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_every_solver_name_the_pages_use_resolves(page):
    """``solver.dispersion.to_json`` as an attribute was documented and raised AttributeError
    (``solver.dispersion`` is the function): a name written as ``solver.a.b`` must be reachable
    so, and one after ``from``/``import`` must import."""
    for name, is_path in dotted_names(page.read_text()):
        if is_path:
            importlib.import_module(name)
            continue
        obj: object = solver
        for part in name.split(".")[1:]:
            assert hasattr(obj, part), f"{page_id(page)}: {name} does not resolve"
            obj = getattr(obj, part)


def test_the_dispersion_function_and_module_each_have_a_way_in():
    import sys

    module = sys.modules["solver.dispersion"]
    assert callable(solver.dispersion) and solver.dispersion is module.dispersion
    assert solver.Dispersion.to_json.__doc__ and hasattr(module, "to_json")
