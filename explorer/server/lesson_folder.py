"""Where ``imu-explorer --export-lesson DIR`` writes, so that an export never destroys.

The destination is checked before anything is computed (:func:`prepare`): it must be a
new name, or an empty folder, or (with ``--force``) a folder whose lesson files are
replaced and nothing else touched.  The lesson is written into a temporary folder beside
it (inside it, for a folder that is there), then renamed into place
(:meth:`Destination.install`): a failure, a full disk or a
Ctrl-C leaves the destination as it was.  A rename replaces a symbolic link rather than
following it, so a link inside the folder never sends a write elsewhere.  No viser here.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from solver import echo

PAGE = "index.html"
"""viser's client page, one self-contained file."""
RECORDING = "lesson.viser"
"""The scene recording of the walk-through."""
START_PAGE = "lesson.html"
"""The page to open: viser's page playing the recording."""
FILES = (PAGE, RECORDING, START_PAGE)
"""What an export writes."""
SHOWN_CHARS = 200
"""Longest echo of a destination's name."""


class ExportError(Exception):
    """A destination that cannot take the lesson: ``str()`` is one line, :attr:`status`
    the exit status (2 a destination refused as given, 1 one that cannot be written)."""

    def __init__(self, reason: str, status: int = 1) -> None:
        self.status = status
        super().__init__(reason)


def shown(name: str | os.PathLike[str]) -> str:
    """A path as one line of a terminal may show it: escapes for what is not printable (a
    folder named ``a\\x1b[31mb`` must not colour the terminal), cut to a readable length."""
    return echo.clip(os.fspath(name), SHOWN_CHARS)


def _cannot(path: str | os.PathLike[str], exc: OSError) -> ExportError:
    return ExportError(f"cannot write the lesson to {shown(path)}: {exc.strerror or exc}")


@dataclass(frozen=True)
class Destination:
    """A checked destination and the temporary folder beside it the lesson is written to."""

    path: Path
    existed: bool
    """Whether ``path`` was a folder already (empty, or given with ``--force``)."""
    staging: Path

    def write(self, name: str, data: bytes) -> None:
        """Write one lesson file into the temporary folder (:class:`ExportError` if not)."""
        try:
            (self.staging / name).write_bytes(data)
        except OSError as exc:
            raise _cannot(self.path, exc) from None

    def install(self) -> None:
        """Rename the lesson into place: the whole folder to a new name; into a folder that
        is there, each lesson file over its namesake (a link there is replaced, not
        followed), the folder's other files left as they were."""
        try:
            if not self.existed:
                os.rename(self.staging, self.path)
                return
            for name in FILES:  # into the folder that is there: its mode and owner kept
                os.replace(self.staging / name, self.path / name)
            os.rmdir(self.staging)
        except OSError as exc:
            self.abort()
            raise _cannot(self.path, exc) from None

    def abort(self) -> None:
        """Remove the temporary folder (the destination is left as it was)."""
        shutil.rmtree(self.staging, ignore_errors=True)


def prepare(directory: str | os.PathLike[str], force: bool = False) -> Destination:
    """Check ``directory`` as the export's destination and make its temporary folder.

    Refused with exit 2: an empty name, a symbolic link, something that is not a folder,
    a folder that is not empty (unless ``force``), a lesson file's name taken by a folder.
    Refused with exit 1: what cannot be written (a read-only folder, a name too long, a
    path through a file such as ``/dev/full/x``, a parent that does not exist).
    """
    name = os.fspath(directory)
    if name == "":
        raise ExportError("--export-lesson: the folder's name is empty", 2)
    path = Path(name)
    try:
        st: os.stat_result | None = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:  # a name too long, a path through a file
        raise _cannot(name, exc) from None
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            raise ExportError(
                f"{shown(name)} is a symbolic link: name the folder it points to instead", 2
            )
        if not stat.S_ISDIR(st.st_mode):
            raise ExportError(f"{shown(name)} exists and is not a folder", 2)
        try:
            contents = set(os.listdir(path))
        except OSError as exc:
            raise _cannot(name, exc) from None
        if contents and not force:
            raise ExportError(
                f"{shown(name)} exists and is not empty: give a new or an empty folder, or "
                f"--force to replace the lesson's files ({', '.join(FILES)}) in it",
                2,
            )
        for file in sorted(contents & set(FILES)):
            if stat.S_ISDIR(os.lstat(path / file).st_mode):
                raise ExportError(f"{shown(path / file)} is a folder, not a lesson file", 2)
        _writable(path, name)
    else:
        with contextlib.suppress(OSError):  # a missing parent: mkdtemp says so below
            _writable(path.parent, name)
    try:
        # Beside a new name, so that one rename puts it in place; inside a folder that is
        # there, which is all that needs to be writable.
        staging = Path(tempfile.mkdtemp(prefix=".lesson-", dir=path if st else path.parent))
        os.chmod(staging, 0o777 & ~_umask())  # a new folder as mkdir makes it, not 0700
    except OSError as exc:  # the folder it would be in: read-only, full, missing
        raise _cannot(name, exc) from None
    return Destination(path, st is not None, staging)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _writable(folder: Path, name: str) -> None:
    """ExportError unless ``folder`` can be written: a folder without its owner's write
    permission is read-only here even for root, who could write it anyway."""
    st = os.stat(folder)
    if not st.st_mode & stat.S_IWUSR or not os.access(folder, os.W_OK | os.X_OK):
        raise ExportError(f"cannot write the lesson to {shown(name)}: {shown(folder)} is read-only")


@contextlib.contextmanager
def cleaned(destination: Destination) -> Iterator[Destination]:
    """While open, any failure (a Ctrl-C included) removes the temporary folder."""
    try:
        yield destination
    except BaseException:
        destination.abort()
        raise
