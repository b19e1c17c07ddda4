"""Pavings on Dask: each level's frontier split into chunks computed by worker processes.

Imported only when asked (``import premo.design.distributed``); nothing else of premo
imports Dask. A distributed paving is :func:`premo.design.paving.pave` with a Dask
``runner``: the same frontier loop, in which the chunks of a group are submitted together,
gathered, and committed in frontier order, so with the same ``chunk`` the paving is
identical box for box to the single-process run (and equal as a set of boxes for any
``chunk``). The inclusion function, separator and centered form must be picklable (the
:class:`~premo.design.contractors.InverseProblem` methods are).

Worker processes do not inherit the caller's process-wide settings: each task carries them
(:class:`Settings`, captured when the work is submitted), so ``with rounding_mode("tight")``
gives the same bits on a cluster as in one process.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Unpack

import numpy as np
from numpy.typing import ArrayLike

from premo.design.chunks import ChunkClassifier, ChunkResult, InclusionFunction
from premo.design.paving import PaveOptions, Paving, Submit, pave
from premo.errors import PremoError
from premo.interval import Interval
from premo.interval.rounding import Mode as RoundingMode
from premo.interval.rounding import get_rounding, set_rounding

Float = np.ndarray


@dataclass(frozen=True)
class Settings:
    """The caller's process-wide settings that decide the bits a task computes.

    Attributes
    ----------
    rounding : {"fast", "tight"}
        :func:`premo.interval.get_rounding`.
    numpy_errors : dict
        ``np.geterr()``: whether floating-point exceptions warn, raise or pass silently.
    """

    rounding: RoundingMode
    numpy_errors: dict[str, str]

    @classmethod
    def capture(cls) -> Settings:
        """The settings in force in the calling thread."""
        return cls(get_rounding(), {k: str(v) for k, v in np.geterr().items()})

    def run(self, func: Callable[..., Any], *args: Any) -> Any:
        """``func(*args)`` under these settings (on a worker).

        The rounding mode is set and left set, not restored afterwards: tasks of one run
        share it, and on a worker with several threads a restore at the end of one task
        would switch the mode under another task of the same run still computing. numpy's
        error state is thread-local, so it is scoped to the call.
        """
        set_rounding(self.rounding)
        with np.errstate(**self.numpy_errors):  # type: ignore[arg-type]
            return func(*args)


class _Cluster:
    """The Dask client of one call: the one given (left open), or one that joins
    ``scheduler`` or starts a ``LocalCluster`` of ``workers`` processes when first needed,
    closed at the end of the ``with`` block."""

    def __init__(self, client: Any, workers: int | None, scheduler: str | None) -> None:
        self._client = client
        self._workers = workers
        self._scheduler = scheduler
        self._owned: list[Any] = []

    def __enter__(self) -> _Cluster:
        return self

    def __exit__(self, *exc: object) -> None:
        for obj in self._owned:
            obj.close()

    @property
    def client(self) -> Any:
        if self._client is None:
            self._client, self._owned = _connect(self._scheduler, self._workers)
        return self._client

    def gather(self, futures: list[Any]) -> list[Any]:
        """The results of ``futures`` in order; a Ctrl-C cancels those still running."""
        try:
            return list(self.client.gather(futures))
        except KeyboardInterrupt:
            self.client.cancel(futures)
            raise

    def runner(self, step: ChunkClassifier) -> tuple[Submit, int]:
        """A :data:`~premo.design.paving.Runner`: the chunks of each group on the workers,
        four chunks per worker to a group."""
        client = self.client
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        remote_step = client.scatter(step, broadcast=True)
        settings = Settings.capture()

        def submit(jobs: list[tuple[Float, Float]]) -> list[ChunkResult]:
            return self.gather(
                [client.submit(_run, settings, remote_step, lo, hi, pure=False) for lo, hi in jobs]
            )

        return submit, 4 * n_workers


def _connect(scheduler: str | None, workers: int | None) -> tuple[Any, list[Any]]:
    """A distributed Client (joining ``scheduler`` or on a new LocalCluster) and what to close."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:  # pragma: no cover - the extra is installed in CI
        raise PremoError(
            "distributed pavings need the optional 'distributed' package "
            "(pip install 'premo[distributed]')"
        ) from exc
    if scheduler is not None:
        client = Client(scheduler)
        return client, [client]
    cluster = LocalCluster(
        n_workers=workers or 2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    client = Client(cluster)
    return client, [client, cluster]


def pave_distributed(
    f: InclusionFunction,
    search_box: Interval | ArrayLike,
    target: Interval | ArrayLike,
    eps: float | ArrayLike,
    *,
    client: Any = None,
    workers: int | None = None,
    scheduler: str | None = None,
    **options: Unpack[PaveOptions],
) -> Paving:
    """:func:`~premo.design.paving.pave` with the chunks of each level run on Dask workers.

    Parameters are those of :func:`~premo.design.paving.pave`, plus:

    client : distributed.Client, optional
        Use this client (left open).
    workers : int, optional
        Start a ``LocalCluster`` of this many single-threaded worker processes (default
        2) for this call, closed at the end.
    scheduler : str, optional
        Address of a running scheduler to join instead (``tcp://host:8786``).

    Returns
    -------
    Paving
        Equal to the single-process result; a Ctrl-C cancels the chunks in flight and keeps
        the partial paving (``interrupted``). The arguments are checked before a cluster
        is started.
    """
    with _Cluster(client, workers, scheduler) as cluster:
        return pave(f, search_box, target, eps, runner=cluster.runner, **options)


def _run(settings: Settings, step: ChunkClassifier, lo: Float, hi: Float) -> ChunkResult:
    result: ChunkResult = settings.run(step, lo, hi)
    return result


def map_distributed(
    func: Any,
    items: list[Any],
    *,
    client: Any = None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> list[Any]:
    """``[func(item) for item in items]`` on Dask workers, in order (a configuration
    sweep spread over a cluster). ``func`` and the items must be picklable; the caller's
    :class:`Settings` go with every item."""
    task = functools.partial(Settings.capture().run, func)
    with _Cluster(client, workers, scheduler) as cluster:
        return cluster.gather(cluster.client.map(task, items, pure=False))
