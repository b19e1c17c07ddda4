"""The terminal around a running paving: a live progress line and Ctrl-C as a request to stop.

The paving engine draws nothing and installs no signal handler; it reports through the
``progress`` and ``stop`` callbacks of :func:`premo.design.paving.pave`. A
:class:`PavingMonitor` is both: a rich line on stderr (boxes, boxes per second, frontier,
inner and boundary counts) and a SIGINT handler. The first Ctrl-C asks the paving to stop
after the chunks in flight, so that the partial paving (sound) is still reported; a second
one raises KeyboardInterrupt at once, which the engine turns into a partial paving too.
"""

from __future__ import annotations

import signal
import threading
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from premo.design.paving import PavingProgress

__all__ = ["PavingMonitor"]


class PavingMonitor:
    """Progress line and Ctrl-C for one paving: pass ``progress`` and ``stop`` to it.

    Both start at the paving's first ``stop`` poll, when its frontier loop begins (a Ctrl-C
    during the set-up before still aborts the command), and end with the ``with`` block,
    which restores the previous SIGINT handler. The handler is installed from the main
    thread only (Python delivers signals there).

    Parameters
    ----------
    show : bool
        Draw the progress line (off for ``--json``); Ctrl-C is handled either way.
    """

    def __init__(self, show: bool) -> None:
        self.show = show
        self.requested = False
        self._started = False
        self._previous: Any = None
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> PavingMonitor:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None
        if self._bar is not None:
            self._bar.__exit__(None, None, None)
            self._bar = None

    def stop(self) -> bool:
        """Whether Ctrl-C was pressed (the ``stop`` callback)."""
        if not self._started:
            self._start()
        return self.requested

    def progress(self, state: PavingProgress) -> None:
        """Show where the paving stands (the ``progress`` callback)."""
        if self._bar is not None:
            self._bar.update(
                self._task,
                boxes=state.evaluated,
                rate=state.rate,
                frontier=state.frontier,
                inner=state.inner,
                boundary=state.boundary,
            )

    def _interrupt(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def _start(self) -> None:
        self._started = True
        if self.show:
            self._bar, self._task = _progress_line()
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.getsignal(signal.SIGINT) or signal.SIG_DFL
            signal.signal(signal.SIGINT, self._interrupt)


def _progress_line() -> tuple[Any, Any]:
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    bar = Progress(
        SpinnerColumn(),
        TextColumn("paving"),
        TextColumn("{task.fields[boxes]:>10,} boxes"),
        TextColumn("{task.fields[rate]:>12,.0f} boxes/s"),
        TextColumn("frontier {task.fields[frontier]:>9,}"),
        TextColumn("inner {task.fields[inner]:>9,}"),
        TextColumn("boundary {task.fields[boundary]:>9,}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    bar.__enter__()
    task = bar.add_task("pave", total=None, boxes=0, rate=0.0, frontier=1, inner=0, boundary=0)
    return bar, task
