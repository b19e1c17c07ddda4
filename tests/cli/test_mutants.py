"""Mutated model and agent files never crash the CLI: exit 2, one line, no traceback.

Each run draws a fixed, seeded set of mutants (:mod:`file_mutants`) of every example file and
runs ``premo model check`` (which validates the whole model file), ``premo agent simulate``
(which validates a laser agent file before simulating 1 us) or ``premo agent magnetic``
(the magnetic agent file, driven 1 mm on a coarse force map) in-process on each one.
An invalid mutant must give exit status 2, exactly one line on stderr that names the file,
no traceback and no numpy RuntimeWarning; a mutant that deletes an optional key must still
pass. Set ``PREMO_MUTANT_SEED`` to draw another set.
"""

from __future__ import annotations

import contextlib
import io
import os
import random
import sys
import tempfile
import warnings
from pathlib import Path

from file_mutants import AGENT, MODEL, Mutant, Path_, Schema, matches, mutants

from premo.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MODEL_FILES = sorted(EXAMPLES.glob("*.yaml"))
# laser agents only: magnetic.yaml is the other format, of `premo agent magnetic`
AGENT_FILES = sorted(p for p in (EXAMPLES / "agents").glob("*.yaml") if p.name != "magnetic.yaml")
MAGNETIC_FILES = [EXAMPLES / "agents" / "magnetic.yaml"]
SEED = int(os.environ.get("PREMO_MUTANT_SEED", "20261216"))
#: mutants per model file, per laser agent file and per magnetic agent file
PER_MODEL = 70
PER_AGENT = 330
PER_MAGNETIC = 240

#: every quantity of the magnetic agent format (the ``premo.microagent.magnetic_file``
#: docstring and README): a size, remanence, mass, friction coefficient or drag, all > 0
MAGNETIC_QUANTITIES = (
    "agent.side",
    "agent.remanence",
    "agent.mass",
    "driver.diameter",
    "driver.height",
    "driver.remanence",
    "arena.thickness",
    "arena.size",
    "contact.static_friction",
    "contact.kinetic_friction",
    "contact.drag",
)


def _magnetic_quantity(path: Path_) -> bool:
    return matches(path, MAGNETIC_QUANTITIES)


#: the magnetic format: names and the arrangement are strings; every key has a default
#: (a missing field takes the built-in set-up's value), so any deletion stays valid
MAGNETIC = Schema(
    kind="magnetic",
    strings=("name", "description", "arrangement"),
    optional=(
        "name",
        "description",
        "arrangement",
        "agent",
        "driver",
        "arena",
        "contact",
        *MAGNETIC_QUANTITIES,
    ),
    frozen=(),
    positive=_magnetic_quantity,
    nonzero=_magnetic_quantity,
)


def run_cli(argv: list[str]) -> tuple[int, str, list[str]]:
    """``premo argv`` in-process: exit status, stderr, RuntimeWarnings raised."""
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rc = main(argv)
            except SystemExit as exc:  # argparse
                rc = int(exc.code or 0)
            except Exception as exc:  # what the user would see as a traceback
                print(f"Traceback (escaped {type(exc).__name__}: {exc})", file=sys.stderr)
                rc = 1
    runtime = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    return rc, err.getvalue(), runtime


def check(mutant: Mutant, path: Path, argv: list[str]) -> str | None:
    """None if the CLI handled ``mutant`` as it must, else what went wrong."""
    path.write_bytes(mutant.data)
    rc, err, runtime = run_cli(argv)
    lines = err.splitlines()
    if "Traceback" in err:
        return f"traceback: {lines[-1][:300] if lines else ''}"
    if runtime:
        return f"RuntimeWarning on stderr: {runtime[0]}"
    if mutant.valid:
        return None if rc == 0 else f"valid file refused (exit {rc}): {err.strip()}"
    if rc != 2:
        return f"exit {rc} instead of 2 (stderr {err.strip()!r})"
    if len(lines) != 1:
        return f"{len(lines)} lines on stderr: {err!r}"
    if str(path) not in lines[0]:
        return f"the message does not name the file: {lines[0]}"
    return None


def draw(schema: Schema, files: list[Path], per_file: int) -> list[tuple[str, Mutant]]:
    rng = random.Random(SEED)
    out = []
    for f in files:
        stream = mutants(schema, f.read_bytes(), rng)
        out += [(f.name, next(stream)) for _ in range(per_file)]
    return out


def outcomes(kind: str) -> tuple[int, tuple[str, ...]]:
    """Run every mutant of one file kind: (count, failures), each failure a line naming
    the file, the mutation and what went wrong."""
    tmp = Path(tempfile.mkdtemp(prefix=f"premo-{kind}-mutants-"))
    if kind == "model":
        drawn = draw(MODEL, MODEL_FILES, PER_MODEL)
        target = tmp / "mutant.yaml"
        argv = ["model", "check", str(target)]
    elif kind == "magnetic":
        drawn = draw(MAGNETIC, MAGNETIC_FILES, PER_MAGNETIC)
        target = tmp / "magnetic.yaml"
        line = tmp / "path.csv"
        line.write_text("x [mm],y [mm]\n0,0\n1,0\n")
        argv = ["agent", "magnetic", str(target), "--path", str(line), "--grid", "5", "--json"]
    else:
        drawn = draw(AGENT, AGENT_FILES, PER_AGENT)
        target = tmp / "agent.yaml"
        argv = ["agent", "simulate", str(target), "--duration", "1 us"]
    failures = []
    for name, m in drawn:
        problem = check(m, target, argv)
        if problem is not None:
            failures.append(f"{name}: {m.what}: {problem}")
    for leftover in tmp.iterdir():
        leftover.unlink()
    tmp.rmdir()
    return len(drawn), tuple(failures)


def report(failures: tuple[str, ...], total: int) -> str:
    shown = "\n".join(failures[:25])
    return f"{len(failures)} of {total} mutants mishandled (seed {SEED}):\n{shown}"


def test_model_file_mutants() -> None:
    total, failures = outcomes("model")
    assert total >= 700
    assert not failures, report(failures, total)


def test_agent_file_mutants() -> None:
    total, failures = outcomes("agent")
    assert total >= 300
    assert not failures, report(failures, total)


def test_magnetic_agent_file_mutants() -> None:
    total, failures = outcomes("magnetic")
    assert total >= 200
    assert not failures, report(failures, total)
