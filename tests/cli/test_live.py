"""The command line's side of a paving: Ctrl-C as a request to stop, and the progress line
(premo.cli.live), on the two-link case of the paving tests."""

from __future__ import annotations

import signal

import numpy as np
import pytest
from two_link_arm import planar_two_link

from premo.cli.live import PavingMonitor
from premo.design import Paving, pave
from premo.interval import Interval

PROBLEM = planar_two_link(Interval(0.9995, 1.0005), Interval(0.9995, 1.0005))
X0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
TARGET = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
EPS = np.pi / 1800


def _pave_with_ctrl_c(at: int, times: int) -> tuple[Paving, int]:
    """Pave under a monitor; ``times`` Ctrl-C arrive while chunk number ``at`` is computed."""
    calls = [0]

    def f(boxes: Interval) -> Interval:
        calls[0] += 1
        if calls[0] == at:
            for _ in range(times):
                signal.raise_signal(signal.SIGINT)  # what a Ctrl-C delivers
        return PROBLEM.inclusion(boxes)

    with PavingMonitor(show=False) as monitor:
        paving = pave(f, X0, TARGET, EPS, progress=monitor.progress, stop=monitor.stop)
    return paving, calls[0]


def test_ctrl_c_stops_the_paving_between_chunks() -> None:
    p, calls = _pave_with_ctrl_c(at=9, times=1)
    # the chunk being computed was finished and kept, then the run stopped
    assert p.interrupted and p.levels == 8 and calls == 9
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    complete = pave(PROBLEM.inclusion, X0, TARGET, EPS)
    _, covered = p.contains_points(complete.inner.mid)
    assert covered.all()  # the partial paving still covers every solution


def test_a_second_ctrl_c_interrupts_at_once() -> None:
    once, _ = _pave_with_ctrl_c(at=9, times=1)
    twice, calls = _pave_with_ctrl_c(at=9, times=2)
    # KeyboardInterrupt inside the chunk: the chunk is lost, the paving before it kept
    assert twice.interrupted and calls == 9
    # the level left unprocessed is the one the first run finished after the Ctrl-C
    lost = once.evaluated - twice.evaluated
    assert lost > 0 and twice.unprocessed == lost
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_before_the_paving_starts_aborts() -> None:
    # the handler waits for the paving's first poll: set-up work is stopped as before
    with pytest.raises(KeyboardInterrupt), PavingMonitor(show=False):
        signal.raise_signal(signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_progress_line_shows_the_last_counts() -> None:
    with PavingMonitor(show=True) as monitor:
        p = pave(
            PROBLEM.inclusion, X0, TARGET, EPS * 8, progress=monitor.progress, stop=monitor.stop
        )
        fields = monitor._bar.tasks[0].fields
    assert (fields["boxes"], fields["inner"], fields["boundary"]) == (
        p.evaluated,
        p.n_inner,
        p.n_boundary,
    )
    assert fields["frontier"] == 0 and fields["rate"] > 0
    assert monitor._bar is None  # the line is gone with the block
