"""``imu-solve`` explains itself: a bare call prints its help, every ``--help`` ends with
examples that run as written and the documentation's address, and the sample inputs are a
command away (``imu-solve example NAME``)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from helpers.cli import run

from solver import cli, examples

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = [*cli.COMMANDS, "accuracy", "dispersion", "example"]
DOCS_URL = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["urls"]["Documentation"]


def help_text(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as e:
        cli.main([*argv, "--help"])
    assert e.value.code == 0
    return capsys.readouterr().out


def test_a_bare_imu_solve_prints_its_help(capsys):
    status, out, err = run(capsys)
    assert status == 0 and err == ""
    assert out.startswith("usage: imu-solve")
    for command in COMMANDS:
        assert command in out


@pytest.mark.parametrize("argv", [[], *([c] for c in COMMANDS)], ids=lambda a: " ".join(a) or "-")
def test_every_help_ends_with_an_example_and_the_documentation(capsys, argv):
    text = help_text(capsys, *argv)
    tail = text.split("\nexamples:\n", 1)
    assert len(tail) == 2, "no examples"
    assert "\n  imu-solve " in tail[1]
    assert text.rstrip().endswith(f"documentation: {DOCS_URL}")
    assert "docs/cli.md" not in text  # a file a pip user does not have


def test_the_documentation_address_comes_from_the_metadata():
    assert DOCS_URL.startswith("https://")
    assert cli.epilog().endswith(DOCS_URL)


def test_dispersion_says_file_may_be_stdin(capsys):
    text = " ".join(help_text(capsys, "dispersion").split())
    assert "JSON input file, or - for stdin" in text


def shell_examples() -> list[str]:
    from solver import cli_dispersion  # noqa: F401  (its examples are in its parser)

    found = []
    parser = cli.build_parser()
    subparsers = next(a for a in parser._actions if a.dest == "command")
    for p in [parser, *subparsers.choices.values()]:
        for line in (p.epilog or "").splitlines():
            if line.startswith("  imu-solve "):
                found.append(line.strip())
    return found


def test_the_help_has_examples_of_every_command():
    shown = shell_examples()
    for command in COMMANDS:
        assert any(f"imu-solve {command} " in e for e in shown), command


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(set(shell_examples())))
def test_every_help_example_runs_as_written(tmp_path, command):
    """In a shell, with `imu-solve` the console script of this environment."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    p = subprocess.run(
        ["bash", "-o", "pipefail", "-c", command],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, (command, p.stderr)
    assert p.stderr == "", p.stderr
    if ">" not in command:
        assert p.stdout.strip(), command


@pytest.mark.parametrize("example", examples.EXAMPLES, ids=lambda e: e.name)
def test_each_example_is_the_file_and_its_command_solves_it(capsys, example, monkeypatch):
    status, out, err = run(capsys, "example", example.name)
    assert status == 0 and err == ""
    on_disk = (ROOT / "assets" / "examples" / example.file).read_text()
    assert json.loads(out) == json.loads(on_disk)
    monkeypatch.setattr("sys.stdin", __import__("io").StringIO(out))
    status, solved, err = run(capsys, example.command, "-")
    assert status == 0, err
    assert solved.strip()


def test_every_example_file_has_a_name():
    files = {p.name for p in (ROOT / "assets" / "examples").glob("*.json")}
    assert files == {e.file for e in examples.EXAMPLES}


def test_the_list_names_every_example(capsys):
    status, out, _ = run(capsys, "example", "--list")
    assert status == 0
    assert [line.split()[0] for line in out.splitlines()] == [e.name for e in examples.EXAMPLES]


def test_an_unknown_or_missing_example_name_is_a_usage_error(capsys):
    status, out, err = run(capsys, "example", "dockd")
    assert status == 2 and out == "" and "invalid choice: 'dockd'" in err
    status, out, err = run(capsys, "example")
    assert status == 2 and out == "" and "--list" in err
    with pytest.raises(KeyError, match="the names are docked"):
        examples.read("dockd")


def test_the_explorer_help_ends_with_examples_and_the_documentation(capsys):
    from explorer import cli as explorer_cli

    with pytest.raises(SystemExit) as e:
        explorer_cli.main(["--help"])
    assert e.value.code == 0
    text = capsys.readouterr().out
    assert "\n  imu-explorer --preset apollo16\n" in text
    assert text.rstrip().endswith(DOCS_URL)
