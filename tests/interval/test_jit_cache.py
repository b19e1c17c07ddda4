"""Where the compiled kernels are cached (premo.interval.jit.CACHE_DIR, issue 13): the
folder given, else the user's cache folder, else one of the user's own in the temporary
directory; never beside the installed package (which may be read-only).

Each case runs a fresh interpreter: the folder is chosen when premo.interval.jit is first
imported, and numba reads its environment when it is.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import premo

PACKAGE = Path(premo.__file__).resolve().parent

_PROBE = """
import json, sys
from pathlib import Path
{first}
import numba
from premo.interval import jit
if {compile}:
    from premo.interval import rounding
    rounding.step_up_scalar(1.0)
print(json.dumps([jit.CACHE_DIR, str(Path(numba.config.CACHE_DIR).parent)]))
"""


def _cache(
    tmp_path: Path, *, compile: bool = False, numba_first: bool = False, **env: str
) -> tuple[Path, Path]:
    """premo's cache folder and numba's, in an interpreter with the environment ``env``
    (none of the cache variables otherwise, the temporary directory in ``tmp_path``)."""
    environ = {
        k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")
    }
    (tmp_path / "tmp").mkdir(exist_ok=True)
    environ.update({"TMPDIR": str(tmp_path / "tmp"), "HOME": str(tmp_path / "home"), **env})
    code = _PROBE.format(first="import numba" if numba_first else "", compile=compile)
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=environ
    )
    ours, numbas = json.loads(out.stdout.splitlines()[-1])
    return Path(ours), Path(numbas)


def _index_files(folder: Path) -> dict[Path, int]:
    """numba's index files below ``folder``, with their modification times."""
    return {p: p.stat().st_mtime_ns for p in folder.rglob("*.nbi")}


def test_the_user_cache_folder_by_default(tmp_path: Path) -> None:
    ours, numbas = _cache(tmp_path, compile=True)
    assert ours == numbas == tmp_path / "home" / ".cache" / "premo" / "numba"
    assert _index_files(ours)


def test_xdg_cache_home_and_numba_cache_dir_are_honoured(tmp_path: Path) -> None:
    ours, _ = _cache(tmp_path, XDG_CACHE_HOME=str(tmp_path / "xdg"))
    assert ours == tmp_path / "xdg" / "premo" / "numba"
    ours, numbas = _cache(tmp_path, NUMBA_CACHE_DIR=str(tmp_path / "given"))
    assert ours == numbas == tmp_path / "given"


def test_an_unwritable_home_caches_in_the_temporary_directory(tmp_path: Path) -> None:
    before = _index_files(PACKAGE)
    # nothing can be created below a regular file, whoever runs the test (root included)
    ours, numbas = _cache(tmp_path, compile=True, HOME=os.devnull)
    uid = os.getuid() if hasattr(os, "getuid") else 0
    assert ours == numbas == tmp_path / "tmp" / f"premo-numba-{uid}"
    assert _index_files(ours)
    # numba's fallback would have been the package's __pycache__
    assert _index_files(PACKAGE) == before


def test_a_taken_temporary_name_gives_a_fresh_folder(tmp_path: Path) -> None:
    uid = os.getuid() if hasattr(os, "getuid") else 0
    (tmp_path / "tmp").mkdir()
    (tmp_path / "tmp" / f"premo-numba-{uid}").write_text("not a folder")
    ours, _ = _cache(tmp_path, HOME=os.devnull)
    assert ours.parent == tmp_path / "tmp"
    assert ours.name.startswith("premo-numba-") and ours.is_dir()


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() != 0, reason="giving a folder away needs root"
)
def test_a_folder_someone_else_owns_is_not_used(tmp_path: Path) -> None:
    (tmp_path / "tmp").mkdir()
    theirs = tmp_path / "tmp" / f"premo-numba-{os.getuid()}"
    theirs.mkdir()
    os.chown(theirs, 65534, -1)  # cached machine code from there would be run
    ours, _ = _cache(tmp_path, HOME=os.devnull)
    assert ours != theirs and ours.parent == theirs.parent


def test_numba_imported_first_still_caches_with_premo(tmp_path: Path) -> None:
    ours, numbas = _cache(tmp_path, numba_first=True)
    assert ours == numbas == tmp_path / "home" / ".cache" / "premo" / "numba"


def test_numba_caches_below_a_folder_named_by_the_sources(tmp_path: Path) -> None:
    ours, numbas = _cache(tmp_path)
    assert numbas == ours
    from premo.interval import jit

    assert Path(jit.KERNEL_CACHE).name == f"sources-{jit.sources_key()}"


def test_any_edit_of_a_module_names_a_new_kernel_cache(tmp_path: Path) -> None:
    from premo.interval import jit

    (tmp_path / "interval").mkdir()
    caller = tmp_path / "kinematics.py"
    callee = tmp_path / "interval" / "scalar.py"
    caller.write_text("x = 1\n")
    callee.write_text("y = 2\n")
    before = jit.sources_key(tmp_path)
    assert jit.sources_key(tmp_path) == before
    # an inlined callee edited in another file: numba's own check would miss it
    callee.write_text("y = 3\n")
    os.utime(callee, ns=(callee.stat().st_atime_ns, callee.stat().st_mtime_ns + 1_000_000))
    assert jit.sources_key(tmp_path) != before


def test_a_process_started_by_premo_shares_its_kernel_cache(tmp_path: Path) -> None:
    # the folder a first process caches in, as its children inherit it in NUMBA_CACHE_DIR
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "given")
    code = "from premo.interval import jit; print(jit.KERNEL_CACHE)"
    first = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    keyed = first.stdout.strip().splitlines()[-1]
    assert Path(keyed).parent == tmp_path / "given"
    # a child must not nest another keyed folder inside it
    ours, numbas = _cache(tmp_path, NUMBA_CACHE_DIR=keyed)
    assert ours == numbas == tmp_path / "given"
