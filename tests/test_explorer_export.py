"""``imu-explorer --export-lesson DIR`` never destroys (issue 30): what is there is refused
unless ``--force`` (which replaces the lesson's three files and nothing else, never through
a link), every destination that cannot be written is refused with one line before anything
is computed, and a failure or a Ctrl-C leaves the destination as it was."""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from explorer import cli
from explorer.scenario.presets import DEFAULT
from explorer.server import lesson
from explorer.server.lesson_folder import FILES, ExportError, prepare

EXE = str(Path(sys.executable).parent / "imu-explorer")


def tree(root: Path) -> dict[str, str]:
    """Every entry under ``root`` (links not followed): a file's bytes, a link's target."""
    out: dict[str, str] = {}
    for path in sorted(root.rglob("*")):
        key = str(path.relative_to(root))
        if path.is_symlink():
            out[key] = "-> " + os.readlink(path)
        elif path.is_file():
            out[key] = path.read_bytes().decode(errors="replace")
        else:
            out[key] = f"<dir {oct(path.stat().st_mode & 0o777)}>"
    return out


@pytest.fixture
def nothing_computed(monkeypatch):
    """Makes computing the walk-through fail the test: a refusal must come before it."""

    def record(preset):
        raise AssertionError("the walk-through was computed for a refused destination")

    monkeypatch.setattr(lesson, "record", record)


def destinations(tmp_path: Path) -> dict[str, tuple[str, int]]:
    """Each bad destination (made under ``tmp_path``) and its exit status."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "index.html").write_text("<h1>my site</h1>\n")
    (tmp_path / "file").write_text("a file\n")
    (tmp_path / "loop").symlink_to("loop")
    (tmp_path / "empty").mkdir()
    (tmp_path / "link-to-empty").symlink_to("empty")
    ro = tmp_path / "ro"
    ro.mkdir()
    held = tmp_path / "held"
    held.mkdir()
    (held / "index.html").mkdir()
    return {
        "not empty": (str(site), 2),
        "a file": (str(tmp_path / "file"), 2),
        "a symlink loop": (str(tmp_path / "loop"), 2),
        "a symlink to a folder": (str(tmp_path / "link-to-empty"), 2),
        "empty name": ("", 2),
        "a lesson file's name is a folder (--force)": (str(held), 2),
        "/dev/full/x": ("/dev/full/x", 1),
        "a read-only folder": (str(ro), 1),
        "in a read-only folder": (str(ro / "lesson"), 1),
        "a name too long": (str(tmp_path / ("n" * 300)), 1),
        "a missing parent": (str(tmp_path / "missing" / "lesson"), 1),
        "through a file": (str(tmp_path / "file" / "lesson"), 1),
    }


IDS = [
    "not empty",
    "a file",
    "a symlink loop",
    "a symlink to a folder",
    "empty name",
    "a lesson file's name is a folder (--force)",
    "/dev/full/x",
    "a read-only folder",
    "in a read-only folder",
    "a name too long",
    "a missing parent",
    "through a file",
]


@pytest.mark.parametrize("case", IDS)
def test_every_bad_destination_is_refused_in_one_line_before_computing(
    tmp_path, capsys, nothing_computed, case
):
    target, status = destinations(tmp_path)[case]
    (tmp_path / "ro").chmod(0o555)  # read-only (for root too: the owner's bit is checked)
    before = tree(tmp_path)
    try:
        force = ["--force"] if "--force" in case else []
        got = cli.main(["--export-lesson", target, *force])
    finally:
        (tmp_path / "ro").chmod(0o755)
    out, err = capsys.readouterr()
    assert got == status, err
    assert out == ""
    assert err.startswith("imu-explorer: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    (tmp_path / "ro").chmod(0o555)
    try:
        assert tree(tmp_path) == before  # nothing written, no temporary folder left
    finally:
        (tmp_path / "ro").chmod(0o755)


def test_force_goes_with_an_export(capsys):
    assert cli.main(["--force"]) == 2
    assert "--force goes with --export-lesson" in capsys.readouterr().err


def test_a_walk_through_that_never_finishes_is_an_error_not_an_assert(tmp_path, monkeypatch):
    class Stuck:
        def __init__(self, *args, **kwargs) -> None:
            self.closed = False

        def wait_idle(self, timeout: float = 10.0) -> bool:
            return False

        def close(self, wait: float = 0.0) -> None:
            self.closed = True

    monkeypatch.setattr(lesson, "Session", Stuck)
    monkeypatch.setattr(lesson, "IDLE_SECONDS", 0.01)
    with pytest.raises(ExportError, match="took over"):
        lesson.export_lesson(tmp_path / "out", DEFAULT)
    assert list(tmp_path.iterdir()) == []  # the temporary folder went with it


def _no_bigger_files() -> None:
    # Writes past 100 kB fail with EFBIG (SIGXFSZ ignored), as on a full disk.
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (100_000, 100_000))


def test_a_full_disk_leaves_nothing_half_written(tmp_path):
    """viser's page (818 kB) is written before the walk-through is computed: a disk that
    cannot hold it is found at once, and nothing is left."""
    (tmp_path / "keep").write_text("kept\n")
    before = tree(tmp_path)
    run = subprocess.run(
        [EXE, "--export-lesson", str(tmp_path / "lesson")],
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=_no_bigger_files,
    )
    assert run.returncode == 1, run.stderr
    assert run.stdout == ""
    assert run.stderr.startswith("imu-explorer: error: cannot write the lesson to ")
    assert run.stderr.count("\n") == 1, run.stderr
    assert tree(tmp_path) == before


@pytest.mark.slow  # one export: about 10 s
def test_force_replaces_the_lesson_files_and_follows_no_link(tmp_path):
    outside = tmp_path / "outside.html"
    outside.write_text("<h1>not the lesson's</h1>\n")
    name = "site\x1b[31m"  # a raw escape in the name must not reach the terminal
    site = tmp_path / name
    site.mkdir()
    (site / "index.html").symlink_to(outside)  # a link to another file
    (site / "lesson.viser").symlink_to(tmp_path / "created")  # a dangling link
    (site / "mine.txt").write_text("mine\n")
    run = subprocess.run(
        [EXE, "--export-lesson", str(site), "--force"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""
    # One line: no viser banner (its URLs, a random port), the escape shown as text.
    assert run.stdout.count("\n") == 1 and "viser" not in run.stdout, run.stdout
    assert "\x1b" not in run.stdout and "site\\x1b[31m" in run.stdout
    assert outside.read_text() == "<h1>not the lesson's</h1>\n"
    assert not (tmp_path / "created").exists()
    assert (site / "mine.txt").read_text() == "mine\n"
    for file in FILES:
        assert (site / file).is_file() and not (site / file).is_symlink(), file
    assert (site / "index.html").stat().st_size > 100_000
    assert b"playbackPath=lesson.viser" in (site / "lesson.html").read_bytes()
    assert sorted(p.name for p in site.iterdir()) == sorted([*FILES, "mine.txt"])
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["outside.html", name])


@pytest.mark.slow  # waits for the export to start computing
def test_ctrl_c_exits_130_and_leaves_nothing(tmp_path):
    proc = subprocess.Popen(
        [EXE, "--export-lesson", str(tmp_path / "lesson")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # The temporary folder holds viser's page once the walk-through is being computed.
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list(tmp_path.glob(".lesson-*/index.html")):
        time.sleep(0.05)
    assert list(tmp_path.glob(".lesson-*/index.html")), "the export never started"
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert out == ""
    assert err == "imu-explorer: interrupted; no lesson was written\n"
    assert list(tmp_path.iterdir()) == []


def test_a_new_folder_is_made_beside_and_an_existing_one_kept(tmp_path):
    new = prepare(tmp_path / "new")
    assert new.staging.parent == tmp_path and not new.existed
    new.abort()
    (tmp_path / "there").mkdir(mode=0o750)
    there = prepare(tmp_path / "there")
    assert there.staging.parent == tmp_path / "there" and there.existed
    for file in FILES:
        there.write(file, file.encode())
    there.install()
    assert tree(tmp_path / "there") == {f: f for f in FILES}
    assert (tmp_path / "there").stat().st_mode & 0o777 == 0o750
    assert [p.name for p in tmp_path.iterdir()] == ["there"]
