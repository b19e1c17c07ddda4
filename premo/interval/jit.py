"""Compilation of premo's kernels with numba: one decorator, one set of floating-point rules.

Every compiled kernel of premo is declared with :func:`kernel` (or :func:`ufunc`), which

- compiles in ``nopython`` mode, lazily (on the first call with a given argument type, so a
  run compiles only the kernels it uses), with ``cache=True``;
- never enables ``fastmath``: reassociation, contraction into fused multiply-add, or
  flush-to-zero would break the error analysis of :mod:`premo.interval.rounding`. LLVM
  contracts ``a * b + c`` into an FMA only under the ``contract`` fast-math flag, which is
  never set; ``tests/interval/test_no_fma.py`` inspects the generated assembly of every
  registered kernel and fails on any fused multiply-add instruction;
- uses numpy's error model (division by zero gives ``inf`` or NaN, as in numpy, instead of
  raising), which the endpoint formulas rely on;
- is recorded in :data:`KERNELS` so that the assembly test finds it.

Intel's SVML (used by numba for vectorised math when ``icc_rt`` is installed) is disabled:
its error bounds are not those that ``tests/interval/test_libm_accuracy.py`` measures.

Cache
-----
Compiled machine code is cached in :data:`CACHE_DIR`: ``$NUMBA_CACHE_DIR`` when set, else
``$XDG_CACHE_HOME/premo/numba`` (``~/.cache/premo/numba`` without ``XDG_CACHE_HOME``). The
first run on a machine compiles what it uses; later runs load it from there. Where that
folder cannot be written (an unwritable home), ``premo-numba-<uid>`` in the temporary
directory is used. Deleting the folder is always safe.

numba checks a cached kernel against its own source file only, not against the files of
the kernels it calls or inlines: after an edit of :mod:`premo.interval.scalar`, say, a kernel
of another module would load stale machine code (looser, or unsound). So the code is kept in
a subfolder of :data:`CACHE_DIR` named by a digest of every premo module's path, size and
modification time (:data:`KERNEL_CACHE`): any change to premo's sources, an upgrade included,
starts a fresh one. Older subfolders can be deleted.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

__all__ = ["CACHE_DIR", "KERNELS", "KERNEL_CACHE", "kernel", "ufunc"]


def _writable(path: Path) -> bool:
    """Whether ``path`` is (made) a folder this process can write in (numba's own test)."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def _cache_dir(key: str) -> str:
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given:
        # a process started by premo inherits the keyed subfolder itself
        return str(Path(given).parent) if Path(given).name == key else given
    try:
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    except RuntimeError:  # no HOME and no password entry
        base = ""
    preferred = Path(base) / "premo" / "numba"
    if base and _writable(preferred):
        return str(preferred)
    # an unwritable home (a service account, a read-only container): numba would write
    # beside the installed package instead, or refuse to cache at all; a folder of this
    # user's in the temporary directory keeps the cache for the machine's uptime
    uid = os.getuid() if hasattr(os, "getuid") else 0
    fallback = Path(tempfile.gettempdir()) / f"premo-numba-{uid}"
    try:
        fallback.mkdir(mode=0o700, exist_ok=True)
        # cached machine code is loaded and run: never from a folder someone else owns
        if fallback.stat().st_uid == uid and _writable(fallback):
            return str(fallback)
    except OSError:
        pass
    return tempfile.mkdtemp(prefix="premo-numba-")


def sources_key(root: Path | None = None) -> str:
    """A digest of the path, size and modification time of every module below ``root``
    (premo's package folder by default)."""
    root = Path(__file__).resolve().parents[1] if root is None else root
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        st = path.stat()
        digest.update(f"{path.relative_to(root)}:{st.st_size}:{st.st_mtime_ns};".encode())
    return digest.hexdigest()[:16]


_KEY = f"sources-{sources_key()}"
#: the folder of premo's kernel caches (see the module docstring)
CACHE_DIR = _cache_dir(_KEY)
#: where numba keeps the compiled kernels of premo's current sources: a subfolder of
#: :data:`CACHE_DIR` named by their digest
KERNEL_CACHE = str(Path(CACHE_DIR) / _KEY)
# numba reads both at import, so they are set before it is first imported
# (numba re-reads its configuration from the environment now and then: the keyed folder
# must be there too, and so also reaches the worker processes premo starts)
os.environ["NUMBA_CACHE_DIR"] = KERNEL_CACHE
os.environ.setdefault("NUMBA_DISABLE_INTEL_SVML", "1")

import numba  # noqa: E402  (after its environment)

# read by numba when a kernel is declared (so before any is): also where numba was imported
# before premo, and read no NUMBA_CACHE_DIR (it would cache beside the sources)
numba.config.CACHE_DIR = KERNEL_CACHE  # type: ignore[attr-defined]

F = TypeVar("F", bound=Callable[..., Any])

#: every compiled kernel of premo, by ``module.qualname`` (the assembly test walks them)
KERNELS: dict[str, Any] = {}

_OPTIONS: dict[str, Any] = {
    "cache": True,
    "fastmath": False,
    "error_model": "numpy",
    "nogil": True,
}


def kernel(fn: F | None = None, *, parallel: bool = False, inline: bool = False) -> Any:
    """Compile ``fn`` with premo's numba options (see the module docstring).

    Parameters
    ----------
    fn : callable
        A function numba can compile in nopython mode.
    parallel : bool
        Compile ``numba.prange`` loops to run on all cores (for kernels over whole
        frontiers or batches, not for small elementwise steps).
    inline : bool
        Inline the function into the kernels that call it at numba's level (numba's
        ``inline="always"``), for a loop body too large for LLVM's inliner: a call left in
        a loop stops its vectorisation.

    Returns
    -------
    numba dispatcher
        Callable from Python and from other kernels.
    """

    def wrap(f: F) -> Any:
        dispatcher = numba.njit(
            parallel=parallel, inline="always" if inline else "never", **_OPTIONS
        )(f)
        KERNELS[f"{f.__module__}.{f.__qualname__}"] = dispatcher
        return dispatcher

    return wrap if fn is None else wrap(fn)


def ufunc(fn: F) -> Any:
    """Compile a scalar ``fn`` into a lazily typed numpy ufunc (``numba.vectorize``).

    The ufunc broadcasts like numpy; each argument type is compiled on first use.
    """
    dufunc = numba.vectorize(cache=True, fastmath=False)(fn)
    KERNELS[f"{fn.__module__}.{fn.__qualname__}"] = dufunc
    return dufunc
