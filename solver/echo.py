"""Values echoed back in messages: made safe for one terminal or page line, and cut short.

One home for the rule, used by the JSON readers' and the CLI's one-line errors, the input
checks' ``ValueError`` messages and the explorer's readout notes.  A character that is
not printable (control characters, the invisible ones that reorder a line, lone
surrogates) is shown as its Python escape; the text is cut *before* escaping, so a 50 MB
value costs nothing.
"""

from __future__ import annotations

VALUE_CHARS = 60
"""Longest echo of a value (a key, a number) in an error line; longer ones are cut."""

SHOWN_CHARS = 80
"""Longest text of a refused value a ``ValueError`` message quotes."""


def escaped(ch: str) -> str:
    """One character as a line may show it: itself if printable, else its escape (``\\x1b``)."""
    return ch if ch.isprintable() else ch.encode("unicode_escape", "backslashreplace").decode()


def clipped(text: str, limit: int, ellipsis: str = "...") -> tuple[str, bool]:
    """``text`` escaped and cut to at most ``limit`` characters, the ``ellipsis`` included;
    and whether it was cut.  An escape that would run past the limit is cut too."""
    body = "".join(escaped(ch) for ch in text[: limit + 1])
    if len(text) <= limit and len(body) <= limit:
        return body, False
    return body[: max(limit - len(ellipsis), 0)] + ellipsis, True


def clip(text: str, limit: int = VALUE_CHARS) -> str:
    """``text`` escaped and cut to at most ``limit`` characters, ``...`` included."""
    return clipped(text, limit)[0]


def safe_repr(value: object) -> str:
    """``repr(value)``; ``<type>`` for a ``__repr__`` that raises or an int too long to print."""
    try:
        return repr(value)
    except Exception:  # a hostile __repr__ must not replace the error being reported
        return f"<{type(value).__name__}>"


def shown(value: object, limit: int = SHOWN_CHARS) -> str:
    """``repr(value)`` (:func:`safe_repr`), escaped and cut like :func:`clip`."""
    return clip(safe_repr(value), limit)
