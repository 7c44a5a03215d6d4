"""``imu-explorer``: serve the docked-alignment explorer in the browser.

The command line is checked, and the host resolved and a free port found, before the
server's heavy imports (viser, trimesh: seconds on a busy machine), so that a bad
``--host`` or a busy port range fails at once with one line and exit 1.
"""

from __future__ import annotations

import argparse
import logging
import sys
import warnings
from collections.abc import Sequence

from solver.cli_base import HelpFormatter, epilog

from .scenario import links, readings
from .scenario.presets import ALL, BY_SLUG, DEFAULT, Preset
from .server import hosts


def export(directory: str, start: Preset, *, force: bool) -> int:
    """``--export-lesson DIR``: the destination checked before anything is computed (and
    before viser is imported); one line and exit 1 or 2 for one that cannot take the
    lesson, exit 130 on Ctrl-C, and in both cases nothing left behind."""
    from .server.lesson_folder import ExportError, prepare, shown

    try:
        destination = prepare(directory, force)
        try:
            from .server.lesson import START_PAGE, export_lesson

            captions = export_lesson(destination, start)
        except BaseException:
            destination.abort()
            raise
    except ExportError as exc:
        print(f"imu-explorer: error: {exc}", file=sys.stderr)
        return exc.status
    except KeyboardInterrupt:
        print("imu-explorer: interrupted; no lesson was written", file=sys.stderr)
        return 130
    print(
        f"imu-explorer: wrote the lesson of {start.name} ({len(captions)} steps) to "
        f"{shown(directory)}; serve it (python -m http.server -d DIR) and open {START_PAGE}"
    )
    return 0


log = logging.getLogger(__name__)
LOG_FORMAT = "imu-explorer: %(levelname)s: %(name)s: %(message)s"


def _log_to_stderr(verbose: int) -> None:
    """With -v (INFO) or -vv (DEBUG) the ``explorer`` loggers write to stderr; without,
    only what the command prints is shown."""
    if verbose <= 0:
        return
    logger = logging.getLogger("explorer")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG if verbose >= 2 else logging.INFO)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="imu-explorer",
        description="3D browser explorer of Apollo docked IMU alignment (the 1969 eigen vector "
        "method) and the 1972 two-star fine alignment.",
        epilog=epilog(
            "imu-explorer --preset apollo16",
            "imu-explorer --host 0.0.0.0 --present",
            "imu-solve example docked > case.json && imu-explorer case.json",
            before="exit status: 0 stopped (Ctrl-C), 1 cannot serve (a --host that is not this "
            "machine's, no free port) or cannot write the lesson, 2 bad command line (or a "
            "lesson folder that is not empty), 130 an export interrupted (Ctrl-C).",
        ),
        formatter_class=HelpFormatter,
    )
    parser.add_argument(
        "readings",
        nargs="?",
        metavar="FILE.json",
        help="readings to show as measured in every new tab: any `imu-solve docked` input "
        f"(at most {readings.MAX_BYTES // 1024} KiB)",
    )
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to bind (default 127.0.0.1; 0.0.0.0 serves a classroom): any spelling of "
        "an address is resolved first and announced as what is bound",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=hosts.DEFAULT_PORT,
        help=f"port (default {hosts.DEFAULT_PORT}; if busy, the next free one of the "
        f"{hosts.PORT_TRIES} from it; none free: exit 1)",
    )
    parser.add_argument(
        "--preset",
        metavar="SLUG",
        help="open every new tab on this preset (see --list-presets); a link "
        "http://HOST:PORT/preset/SLUG opens one tab on one",
    )
    parser.add_argument(
        "--list-presets", action="store_true", help="print the presets' slugs and exit"
    )
    parser.add_argument(
        "--present",
        action="store_true",
        help="open every tab in the presenter view (for a projector: larger text, a wider "
        "panel; a clicker's PageDown/PageUp step the walk-through)",
    )
    parser.add_argument(
        "--export-lesson",
        metavar="DIR",
        help="write a folder that plays the walk-through of --preset (default: the default) "
        "in a browser with no Python, then exit; serve it with any static web server and "
        "open lesson.html; DIR must be new or an empty folder (see --force)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="with --export-lesson: write into a folder that is not empty, replacing the "
        "lesson's three files there and nothing else",
    )
    parser.add_argument(
        "--dev",
        action="store_true",
        help="keep viser's developer settings (the scene tree) in the page; hidden otherwise",
    )
    parser.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0,
        help="log to stderr what the server binds, refuses and drops (-v), and every tab "
        "that opens (-vv)",
    )
    args = parser.parse_args(argv)
    _log_to_stderr(args.verbose)
    if args.list_presets:
        for p in ALL:
            print(f"{p.slug:<20s}{p.name}")
        return 0
    start = DEFAULT
    if args.preset is not None:
        found = BY_SLUG.get(args.preset.lower())
        if found is None:
            print(f"imu-explorer: error: --preset: {links.unknown(args.preset)}", file=sys.stderr)
            return 2
        start = found
    opened = None
    if args.readings is not None:
        try:
            opened = readings.load_path(args.readings)
        except readings.ReadingsError as exc:
            print(f"imu-explorer: error: {exc.reason}", file=sys.stderr)
            return 2
    if args.force and args.export_lesson is None:
        print("imu-explorer: error: --force goes with --export-lesson DIR", file=sys.stderr)
        return 2
    if args.export_lesson is not None:
        return export(args.export_lesson, start, force=args.force)
    if not 0 <= args.port <= 65535:
        print(f"imu-explorer: error: --port must be 0..65535, got {args.port}", file=sys.stderr)
        return 2
    try:
        hosts.free_port(hosts.resolve(args.host), args.port)
    except hosts.HostError as exc:
        print(f"imu-explorer: error: {exc}", file=sys.stderr)
        return 1
    from .server.app import App  # viser and the meshes: only once there is something to serve

    # A tab that closes while its GUI is being built makes viser warn about every message
    # queued after it left; its session is closed as soon as it is built (see App._connect).
    warnings.filterwarnings("ignore", message="Queued a .* on a closed connection")
    try:
        app = App(
            args.host, args.port, dev=args.dev, preset=start, opened=opened, present=args.present
        )
    except hosts.HostError as exc:  # the port was taken meanwhile, say
        print(f"imu-explorer: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(
            f"imu-explorer: error: cannot serve on {hosts.shown(args.host)}:{args.port}: "
            f"{exc.strerror or exc}",
            file=sys.stderr,
        )
        return 1
    log.info(
        "bound %s port %d (asked for %s port %d)", app.bind.host, app.port, args.host, args.port
    )
    if app.port != args.port and args.port != 0:
        print(f"imu-explorer: port {args.port} was busy; using {app.port}")
    if app.bind.host != args.host:
        print(f"imu-explorer: --host {hosts.shown(args.host)} is {app.bind.host}")
    if app.bind.wildcard:
        print(f"imu-explorer: serving on ALL network interfaces (classroom mode) at {app.url()}")
        print("imu-explorer: students open one of:")
        for url in hosts.classroom_links(app.port, start, hosts.machine_addresses()):
            print(f"  {url}")
    else:
        print(f"imu-explorer: serving at {app.url()}{links.path(start)}")
    sys.stdout.flush()
    try:
        app.server.sleep_forever()
    except KeyboardInterrupt:
        pass
    finally:
        app.stop()
    return 0
