"""The ``--plot FILE`` option of every command: checked before the work, written after it.

:func:`check_plot_path` runs before a command computes anything (``premo.cli.main`` calls it
for every command that has ``--plot``), so that a typo in a folder name or an extension
matplotlib cannot write does not cost a long computation. :func:`write_plot` turns a failure
that only shows when the figure is written (a full disk, a path that vanished) into a
:class:`premo.errors.PremoError`; commands call it after their report is printed, so the
report is never lost.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from premo.errors import PremoError


def plot_formats() -> list[str]:
    """File extensions (without the dot) matplotlib can write here, sorted."""
    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    formats = set(FigureCanvasBase.get_supported_filetypes())
    # the pgf backend needs a TeX installation to measure its text
    if shutil.which(str(matplotlib.rcParams["pgf.texsystem"])) is None:
        formats.discard("pgf")
    return sorted(formats)


def check_plot_path(path: str, option: str = "--plot") -> None:
    """Refuse a figure path that cannot be written, before any work is done.

    Parameters
    ----------
    path : str
        The file name given to ``option``.
    option : str
        The option's name, for the message.

    Raises
    ------
    PremoError
        Empty name, unknown or missing extension, missing or unwritable folder, or a path
        that is a folder.
    """
    if not path.strip():
        raise PremoError(f"{option}: expected a file name such as figure.png, got {path!r}")
    target = Path(path)
    suffix = target.suffix.lower().lstrip(".")
    formats = plot_formats()
    if suffix not in formats:
        got = f"extension {target.suffix!r}" if suffix else "no extension"
        raise PremoError(
            f"{option} {path!r}: expected a file name ending in one of "
            f".{', .'.join(formats)}; got {got}"
        )
    check_writable(path, option)


def check_writable(path: str, option: str) -> None:
    """Refuse an output path that is a folder, lies in a missing folder or cannot be
    written (one :class:`PremoError` line naming ``option``)."""
    target = Path(path)
    if target.is_dir():
        raise PremoError(f"{option} {path!r}: expected a file name, got a folder")
    folder = target.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise PremoError(f"{option} {path!r}: the folder {str(folder)!r} {what}")
    if not os.access(folder, os.W_OK | os.X_OK) or (
        target.exists() and not os.access(target, os.W_OK)
    ):
        raise PremoError(f"{option} {path!r}: expected a writable file, permission denied")


def write_plot(
    path: str, draw: Callable[..., Any], *data: Any, option: str = "--plot", **kwargs: Any
) -> None:
    """Call ``draw(*data, path=path, **kwargs)``; a figure that cannot be written is a
    PremoError.

    The check before the work cannot foresee everything (the disk may fill up, the folder
    may be removed meanwhile): this keeps those to one line too.
    """
    try:
        draw(*data, path=path, **kwargs)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise PremoError(f"{option} {path!r}: the figure could not be written ({reason})") from None
