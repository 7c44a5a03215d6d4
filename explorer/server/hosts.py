"""What ``--host`` and ``--port`` bind (every spelling resolved before viser sees it), and
the addresses a classroom opens.

viser hands the host to asyncio, which accepts spellings a reader may not recognize:
``0``, ``0x0`` and ``0.0.0.00`` are all ``0.0.0.0`` (every interface), and an
IPv4-mapped ``::ffff:127.0.0.1`` cannot be bound at all by asyncio's IPv6-only socket.
And viser moves on to the next port when a bind fails, a thousand times, and then waits
forever.  So the address is resolved here, once, to what will be bound and announced,
and a free port is found by binding the way asyncio does.
"""

from __future__ import annotations

import contextlib
import errno
import ipaddress
import socket
from dataclasses import dataclass

from solver.echo import clip

from ..scenario import links
from ..scenario.presets import Preset

DEFAULT_PORT = 8080
PORT_TRIES = 1000
"""Ports viser tries from the one asked for (``port`` to ``port + 999``), as we do."""


class HostError(ValueError):
    """A ``--host`` or ``--port`` that cannot be served; the message is one line."""


@dataclass(frozen=True)
class BindAddress:
    """A resolved ``--host``.

    Attributes
    ----------
    host : str
        What viser binds: the canonical address (``0.0.0.0`` for ``0``, ``127.0.0.1`` for
        ``::ffff:127.0.0.1``), or the host name as given.
    addresses : tuple of (family, sockaddr)
        Every address that is bound, as asyncio binds them.
    wildcard : bool
        One of them is the unspecified address: every network interface.
    """

    host: str
    addresses: tuple[tuple[socket.AddressFamily, tuple[object, ...]], ...]
    wildcard: bool

    def url(self, port: int) -> str:
        """The address to open: the machine's name for every interface, IPv6 in brackets."""
        if self.wildcard:
            return f"http://{socket.gethostname()}:{port}"
        name = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{name}:{port}"


def shown(text: str) -> str:
    """A ``--host`` as an error line may quote it: control characters escaped, cut."""
    return clip(text, 80)


def _canonical(address: str) -> str:
    """An address literal in its usual form; IPv4-mapped IPv6 as the IPv4 it maps."""
    ip = ipaddress.ip_address(address.split("%", 1)[0])
    if isinstance(ip, ipaddress.IPv6Address) and ip.ipv4_mapped is not None:
        return str(ip.ipv4_mapped)
    return address if "%" in address else str(ip)


def resolve(host: str) -> BindAddress:
    """``host`` as it will be bound; :class:`HostError` if it cannot name this machine.

    An address literal, however spelled, becomes its canonical form; a name is resolved
    by the system (``localhost``, this machine's name) and kept as given.
    """
    if not host or any(ord(ch) < 0x20 or 0x7F <= ord(ch) < 0xA0 for ch in host):
        raise HostError(
            f"--host: expected an IP address or a name of this machine, got '{shown(host)}'"
        )
    flags = socket.AI_PASSIVE
    try:
        found = socket.getaddrinfo(
            host, None, type=socket.SOCK_STREAM, flags=flags | socket.AI_NUMERICHOST
        )
        numeric = True
    except (socket.gaierror, UnicodeError, ValueError):
        numeric = False
        try:
            found = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM, flags=flags)
        except (socket.gaierror, UnicodeError, ValueError, OSError) as exc:
            raise HostError(
                f"--host: cannot resolve '{shown(host)}' to an address of this machine: "
                f"{getattr(exc, 'strerror', None) or exc}"
            ) from None
    if numeric:
        canonical = _canonical(str(found[0][4][0]))
        # The canonical literal again through getaddrinfo: its family and sockaddr.
        found = socket.getaddrinfo(
            canonical, None, type=socket.SOCK_STREAM, flags=flags | socket.AI_NUMERICHOST
        )
        host = canonical
    addresses = tuple(dict.fromkeys((family, sockaddr) for family, _, _, _, sockaddr in found))
    wildcard = any(
        ipaddress.ip_address(str(sockaddr[0]).split("%", 1)[0]).is_unspecified
        for _, sockaddr in addresses
    )
    return BindAddress(host=host, addresses=addresses, wildcard=wildcard)


def _bindable(bind: BindAddress, port: int) -> OSError | None:
    """None if every address binds ``port`` as asyncio's server would bind it, else why not."""
    with contextlib.ExitStack() as stack:
        for family, sockaddr in bind.addresses:
            sock = stack.enter_context(socket.socket(family, socket.SOCK_STREAM))
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            if family == socket.AF_INET6:
                sock.setsockopt(socket.IPPROTO_IPV6, socket.IPV6_V6ONLY, 1)
            try:
                sock.bind((sockaddr[0], port, *sockaddr[2:]))
            except OSError as exc:
                return exc
    return None


def free_port(bind: BindAddress, port: int, tries: int | None = None) -> int:
    """The first port from ``port`` on (``tries`` of them) that every address binds.

    ``port`` 0 lets the system choose (viser reports the one it got).  Raises
    :class:`HostError` if none does, with the reason of the first failure.
    """
    tries = PORT_TRIES if tries is None else tries
    last = min(65535, port + tries - 1) if port else 0
    first_error: OSError | None = None
    for candidate in range(port, last + 1):
        error = _bindable(bind, candidate)
        if error is None:
            return candidate
        first_error = first_error or error
        if error.errno != errno.EADDRINUSE:  # another port will not help
            break
    reason = first_error.strerror if first_error and first_error.strerror else str(first_error)
    ports = f"{port}" if last <= port else f"{port}-{last}"
    raise HostError(f"cannot serve on {shown(bind.host)}:{ports}: {reason}")


def base_url(host_header: str | None) -> str | None:
    """``http://`` and the Host the browser used (the handshake has checked it), if any."""
    if not host_header or any(ch in host_header for ch in "/\\ `<>\"'"):
        return None
    return f"http://{host_header}"


def machine_addresses() -> list[str]:
    """This machine's network addresses that other machines may reach (no loopback),
    IPv4 first; found without sending anything (a UDP socket's connect sends no packet)."""
    found: list[str] = []
    with contextlib.suppress(OSError, UnicodeError):
        for info in socket.getaddrinfo(socket.gethostname(), None, type=socket.SOCK_STREAM):
            found.append(str(info[4][0]))
    for family, probe in ((socket.AF_INET, "10.254.254.254"), (socket.AF_INET6, "fd00::1")):
        with contextlib.suppress(OSError), socket.socket(family, socket.SOCK_DGRAM) as s:
            s.connect((probe, 9))
            found.append(str(s.getsockname()[0]))
    out: list[str] = []
    for text in found:
        ip = ipaddress.ip_address(text.split("%", 1)[0])
        if ip.is_loopback or ip.is_link_local or ip.is_unspecified or text in out:
            continue
        out.append(text)
    return sorted(out, key=lambda a: (":" in a, a))


def classroom_links(port: int, preset: Preset | None, addresses: list[str]) -> list[str]:
    """The addresses students open: each of ``addresses`` and this machine's name, with
    ``:port``, and the preset's path if one was given."""
    hosts = [*(f"[{a}]" if ":" in a else a for a in addresses), socket.gethostname()]
    tail = "" if preset is None else links.path(preset)
    return [f"http://{h}:{port}{tail}" for h in dict.fromkeys(hosts)]
