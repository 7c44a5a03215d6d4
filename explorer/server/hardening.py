"""The server's hardening against the browser it serves and the pages the user visits (see
docs/explorer.md, "Security"): which websocket handshakes are refused (a foreign page's, a
rebound host's), and logs bounded however hostile a client's values.  No viser here: the
app installs these through :mod:`explorer.viser_door`.
"""

from __future__ import annotations

import contextlib
import ipaddress
import logging
import socket
from urllib.parse import urlsplit

import websockets.exceptions
from websockets.exceptions import InvalidHandshake
from websockets.http11 import Request


def served_names(host: str) -> frozenset[str]:
    """The host names (lower case) a browser may use to reach an explorer bound to ``host``.

    Besides these, any IP address literal is accepted as a Host: a page cannot
    rebind an address literal to itself, only a name it controls.
    """
    names = {"localhost", host.lower().strip("[]"), socket.gethostname().lower()}
    with contextlib.suppress(OSError):
        names.add(socket.getfqdn().lower())
    return frozenset(names)


def _host_and_port(netloc: str, default_port: int) -> tuple[str, int] | None:
    try:
        parts = urlsplit("//" + netloc)
        name, port = parts.hostname, parts.port
    except ValueError:
        return None
    if not name or parts.username is not None or parts.path:
        return None
    return name, default_port if port is None else port


def handshake_refusal(request: Request, names: frozenset[str]) -> str | None:
    """Why a websocket handshake must be refused, or None to accept it.

    The Host header must name this machine (one of ``names``, or an IP address
    literal, which defeats DNS rebinding), and a browser's Origin must be that
    same host and port: a page the user opened elsewhere (``http://evil.example``,
    a sandboxed ``null``) cannot drive the explorer.  A client that sends no
    Origin is not a browser and could send any Origin it liked, so it is not
    refused for that.
    """
    # Two of either would be a proxy's or an attacker's doing, and which one counts is
    # anyone's guess (``headers.get`` raised on them: an HTTP 500, not a refusal).
    for header in ("Host", "Origin"):
        if len(request.headers.get_all(header)) > 1:
            return f"more than one {header} header"
    host = request.headers.get("Host")
    origin = request.headers.get("Origin")
    if origin is None:
        scheme = "http"
    else:
        try:
            parts = urlsplit(origin)
        except ValueError:
            return "the Origin is not a URL"
        scheme = parts.scheme.lower()
        if scheme not in ("http", "https"):
            return "the Origin is not an http page of this server"
    default = 443 if scheme == "https" else 80
    served = _host_and_port(host or "", default)
    if served is None:
        return "no valid Host header"
    name = served[0]
    try:
        ipaddress.ip_address(name)
    except ValueError:
        if name not in names:
            return "the Host is not a name of this server"
    if origin is not None and _host_and_port(parts.netloc, default) != served:
        return "the Origin is not this server"
    return None


def unparsable_status(exc: Exception) -> int:
    """The HTTP status for a request websockets could not parse: 405 for a method other
    than GET, 431 for a header line over its limit, 400 for anything else."""
    if "unsupported HTTP method" in str(exc):
        return 405
    if isinstance(exc, websockets.exceptions.SecurityError):
        return 431
    return 400


LOG_LINE_CHARS = 200
"""Longest line of the server's log: a client's value (a 10 MB string quoted in a
KeyError's traceback) is cut to this."""


LOG_LINES = 60
"""Most lines of one log record (a traceback keeps its first and last lines)."""


LOGGERS = ("asyncio", "websockets", "websockets.server", "websockets.asyncio.server", "viser")
"""The loggers that viser's server writes through (a filter acts on its own logger's records)."""


def _bounded_line(line: str) -> str:
    if len(line) <= LOG_LINE_CHARS:
        return line
    return f"{line[:LOG_LINE_CHARS]}... ({len(line)} characters)"


HANDSHAKE_FAILED = "opening handshake failed"
"""websockets' record of a request it refused: a HEAD, a POST, garbage, a header too long
(answered with 405, 400 or 431, see :func:`unparsable_status`) or a GET that is no
websocket upgrade (426); its "connection rejected (status)" line says it."""

UNRETRIEVED = "Task exception was never retrieved"
"""asyncio's words for a task that failed with no one waiting on it (viser's, when a
client's connection broke): rewritten, never shown as such."""


def _summary(exc: BaseException) -> str:
    """An exception as one line: its type and first line, and those of its first cause
    (websockets wraps why a request could not be parsed in "did not receive a valid
    HTTP request")."""
    parts = []
    seen: BaseException | None = exc
    for _ in range(2):
        if seen is None:
            break
        first = (str(seen).splitlines() or [""])[0]
        parts.append(f"{type(seen).__name__}: {first}" if first else type(seen).__name__)
        seen = seen.__cause__ or seen.__context__
    return "; ".join(parts)


class BoundedLog(logging.Filter):
    """Rewrites each record of the server's loggers into one bounded line: a record with
    an exception keeps its message's first line and the exception's summary, never the
    traceback, since a client can cause one at will (a HEAD, a 10 MB header, a 10 MB
    message: six of those wrote 73 MB of log quoting them, and 400 tracebacks in one
    run).  No line holds more than :data:`LOG_LINE_CHARS` characters, no record more than
    :data:`LOG_LINES` lines."""

    def filter(self, record: logging.LogRecord) -> bool:
        try:
            text = record.getMessage()
        except Exception:  # a malformed record: keep what can be shown of it
            text = str(record.msg)
        exc = record.exc_info[1] if record.exc_info else None
        if text == HANDSHAKE_FAILED and isinstance(exc, InvalidHandshake):
            return False  # answered with its status, and that logged in one line already
        if text.startswith(UNRETRIEVED):
            text = "a connection's task failed"
        if exc is not None:
            text = f"{(text.splitlines() or [''])[0]}: {_summary(exc)}"
        elif record.exc_text:
            text += ": " + record.exc_text.strip().splitlines()[-1]
        lines = [_bounded_line(line) for line in text.splitlines()]
        if len(lines) > LOG_LINES:
            half = LOG_LINES // 2
            lines = [*lines[:half], f"... ({len(lines) - 2 * half} lines)", *lines[-half:]]
        record.msg, record.args = "\n".join(lines), None
        record.exc_info, record.exc_text, record.stack_info = None, None, None
        return True


_BOUNDED = BoundedLog()


def bound_server_logs() -> None:
    """Put :class:`BoundedLog` on every logger the server writes through (once)."""
    for name in LOGGERS:
        logger = logging.getLogger(name)
        if _BOUNDED not in logger.filters:
            logger.addFilter(_BOUNDED)
