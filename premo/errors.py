"""Exceptions that premo raises for bad input.

Every error a user can cause is a :class:`PremoError`; the CLI prints its message on one
line and exits with status 2.
"""

from __future__ import annotations


class PremoError(ValueError):
    """Bad input to premo: the message says where and what was expected."""


class ModelError(PremoError):
    """A model or agent file is malformed.

    Parameters
    ----------
    source : str
        The file (or ``"<dict>"`` for an in-memory model).
    field : str
        The field path, e.g. ``"joints[1].axis"``.
    expected : str
        What was expected there, in words.
    """

    def __init__(self, source: str, field: str, expected: str) -> None:
        self.source = source
        self.field = field
        self.expected = expected
        super().__init__(f"{source}: {field}: {expected}")
