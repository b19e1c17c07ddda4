"""The one pint registry of premo and the reader of quantity text that pint evaluates.

pint is imported and its registry built on first use (together about a second), so that
commands whose files hold no quantity strings never pay for it.
"""

from __future__ import annotations

import unicodedata
from functools import cache
from typing import Any

__all__ = ["QuantityError", "quantity", "registry", "stray_character"]

#: symbols that belong in a unit (pint reads them); pint's tokenizer silently drops any
#: other symbol, so '80 um☃' would read as 80 um
_UNIT_SYMBOLS = frozenset("°²³·")


class QuantityError(ValueError):
    """A quantity string that cannot be read as the wanted kind; the message says what was
    expected (the caller adds file and field)."""


@cache
def registry() -> Any:
    """Return premo's one pint unit registry (built once, lazily)."""
    import pint

    return pint.UnitRegistry()


def stray_character(text: str) -> str | None:
    """The first character of ``text`` that cannot be part of a quantity (a control,
    format or symbol character such as an emoji), described, or None."""
    for ch in text:
        if ch.isascii():
            if ch.isprintable():
                continue
        elif unicodedata.category(ch)[0] in "LN" or ch in _UNIT_SYMBOLS:
            continue
        return f"U+{ord(ch):04X} ({unicodedata.name(ch, 'unnamed')})"
    return None


def quantity(text: str) -> Any:
    """``text`` read by pint, refusing characters pint would silently skip.

    Raises
    ------
    ValueError
        A stray character; pint's own exceptions for text it cannot read.
    """
    stray = stray_character(text)
    if stray is not None:
        raise ValueError(f"unexpected character {stray}")
    return registry().Quantity(text)
