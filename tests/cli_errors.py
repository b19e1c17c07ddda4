"""The one-line error contract of the command line, shared by the CLI tests."""

from __future__ import annotations

import pytest

from premo.cli.main import main


def one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """Run ``premo argv``; it must exit 2 with exactly one line on stderr, no traceback.

    Returns
    -------
    str
        That line.
    """
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]
