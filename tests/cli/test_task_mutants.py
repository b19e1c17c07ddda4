"""Mutated task files never crash ``premo task``: exit 2, one line naming the file, no
traceback; a mutant that deletes an optional key still passes.

The mutants come from :mod:`file_mutants` with a schema written from ``docs/task-format.md``;
each example task is first pointed at its model by an absolute path (the mutants live in a
temporary folder) and cut to few samples.
"""

from __future__ import annotations

import random
import tempfile
from pathlib import Path

import yaml
from file_mutants import Schema, dump, mutants
from test_mutants import SEED, check

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TASKS = sorted((EXAMPLES / "tasks").glob("*.yaml"))
PER_TASK = 30

TASK = Schema(
    kind="task",
    strings=(
        "name",
        "description",
        "model",
        "units.length",
        "units.angle",
        "tool.link",
        "parts.*.link",
        "tool.capture.type",
        "parts.*.capture.type",
        "steps[*].name",
        "steps[*].operation",
        "steps[*].part",
        "steps[*].into",
        "monte_carlo.distribution",
        "sensing.camera.correction[*]",
    ),
    optional=(
        "description",
        "sensing",
        "sensing.camera",
        "sensing.calibration",
        "sensing.camera.correction",
        "sensing.camera.angular_resolution",
        "monte_carlo",
        "monte_carlo.*",
        "tool.link",
        "*.position_tol",
        "*.rotation",
        "*.rotation_tol",
        "parts.*.link",
        "parts.*.position_tol",
        "parts.*.rotation",
        "parts.*.rotation_tol",
        "parts.*.grasp",
        "parts.*.grasp.*",
        "tool.capture.lateral",
        "tool.capture.axial",
        "tool.capture.angular",
        "tool.capture.radius",
        "parts.*.capture.clearance",
        "parts.*.capture.chamfer",
        "parts.*.capture.tilt",
        "parts.*.capture.twist",
    ),
    frozen=(),
    # every number of a task is a position, an angle or a tolerance (>= 0, which the
    # generator breaks by itself); none must be nonzero
    positive=lambda p: False,
    nonzero=lambda p: False,
)


def _source(path: Path) -> bytes:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    data["model"] = str((path.parent / data["model"]).resolve())
    data["monte_carlo"] = {"samples": 5, "seed": 0}
    data["steps"] = [s for s in data["steps"] if s["operation"] != "move"]
    return dump(data)


def test_task_file_mutants() -> None:
    rng = random.Random(SEED)
    tmp = Path(tempfile.mkdtemp(prefix="premo-task-mutants-"))
    target = tmp / "task.yaml"
    failures, total = [], 0
    for f in TASKS:
        stream = mutants(TASK, _source(f), rng)
        for _ in range(PER_TASK):
            m = next(stream)
            total += 1
            problem = check(m, target, ["task", "check", str(target), "--json"])
            if problem is not None:
                failures.append(f"{f.name}: {m.what}: {problem}")
    target.unlink(missing_ok=True)
    tmp.rmdir()
    assert total >= 60
    assert not failures, f"{len(failures)} of {total} (seed {SEED}):\n" + "\n".join(failures[:25])
