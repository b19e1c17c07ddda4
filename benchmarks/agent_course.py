"""Benchmark of ``premo agent course``: a whole course in closed loop, and the averaged model.

For each bundled course (the NIST figure-8 and the slalom), with the default agent and the
thesis-calibrated one (``examples/agents/thesis_calibrated.yaml``), the
default camera (60 fps, 2 um pose noise, 20 ms latency, 1 ms laser switching delay) and
seed 0, it times the three steps of the command: the averaged model (quasi-static sweeps
over frequency, duty and irradiance), the drive table (the chosen drives recomputed in
periodic steady state) and the closed loop itself. The baseline is the full quasi-static
time series (:meth:`premo.microagent.agent.Agent.simulate`) over the same agent time at the
drive the controller used most: it is far too slow to run in full, so its time is its
measured cost per simulated second (40 laser periods, in the same process) times the
course's agent time; "ratio" is that estimate over the closed loop's total.

The second table is the averaged model against the full time series at the four drives
the default agent's figure-8 run used most: relative errors of the mean velocity and
heading change over the 20 periods after a step from rest and over the 20 after those.

Run: ``python benchmarks/agent_course.py [--readme]`` (about a minute; ``--readme``
rewrites the block ``agent-course`` of docs/guide-agent-control.md).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent
from premo.microagent.averaged import AveragedModel, accuracy
from premo.microagent.control import Camera, DriveTable
from premo.microagent.course import load_course
from premo.microagent.course_run import CourseRun, run_course

ROOT = Path(__file__).resolve().parents[1]
COURSES = ("nist_figure8.yaml", "slalom.yaml")
#: the bundled default agent (None) and the thesis-calibrated one
AGENTS = (None, "examples/agents/thesis_calibrated.yaml")


def timed(fn: Any) -> tuple[float, Any]:
    """(CPU seconds of this process, value) of one call."""
    t0 = time.process_time()
    value = fn()
    return time.process_time() - t0, value


def baseline_rate(agent: Agent, run: CourseRun) -> float:
    """CPU seconds of the full quasi-static time series per simulated second, at the drive
    the run commanded most."""
    i = int(np.bincount(run.commands).argmax())
    table = run.table
    driven = agent.with_drive(table.irradiance[i], table.frequency[i], table.duty[i])
    duration = 40.0 / table.frequency[i]
    cost, _ = timed(lambda: driven.simulate(duration))
    return cost / duration


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", action="store_true", help="rewrite the docs block")
    args = parser.parse_args()
    rows = []
    points: list[tuple[str, str, dict[str, float]]] = []
    for agent_file in AGENTS:
        agent = Agent(load_agent(agent_file and ROOT / agent_file))
        t_model, model = timed(lambda a=agent: AveragedModel.build(a))
        t_table, table = timed(lambda m=model, a=agent: DriveTable.build(m, a))
        print(
            f"{agent.model.name}: averaged model {t_model:.2f} s ({model.frequencies.size} x "
            f"{model.duties.size} x {model.irradiances.size} drives), drive table "
            f"{t_table:.2f} s ({table.size} drives)"
        )
        for name in COURSES:
            course = load_course(ROOT / "examples" / "courses" / name)
            t_loop, run = timed(
                lambda c=course, a=agent, m=model, t=table: run_course(
                    m, c, Camera(), a.model.track, 0, None, t
                )
            )
            total = t_model + t_table + t_loop
            baseline = baseline_rate(agent, run) * run.time
            rows.append((agent.model.name, course.name, run, t_loop, total, baseline))
            if not points and name == COURSES[0]:
                points = accuracy_rows(agent, model, run)
    head = (
        f"{'agent':14} {'course':14} {'done':>5} {'agent time [s]':>15} {'frames':>8} "
        f"{'loop [s]':>9} {'total [s]':>10} {'full series [s]':>16} {'ratio':>8}"
    )
    print(head)
    for aname, cname, run, t_loop, total, baseline in rows:
        print(
            f"{aname:14} {cname:14} {run.completed!s:>5} {run.time:15.1f} "
            f"{run.times.size:8d} {t_loop:9.2f} {total:10.2f} {baseline:16.0f} "
            f"{baseline / total:7.0f}x"
        )
    print(f"\naveraged model vs full quasi-static series ({rows[0][0]}, 20 periods)")
    print(f"{'drive':34} {'source':>13} {'step v':>7} {'step psi':>8} {'settled v':>9} {'psi':>7}")
    for label, source, e in points:
        print(
            f"{label:34} {source:>13} {e['step_velocity']:7.3f} {e['step_heading']:8.3f} "
            f"{e['settled_velocity']:9.3f} {e['settled_heading']:7.3f}"
        )
    if args.readme:
        sys.path.insert(0, str(ROOT / "docs"))
        import readme_blocks

        text = markdown(rows, points)
        readme_blocks.write({"agent-course": text}, ROOT / "docs" / "guide-agent-control.md")


def accuracy_rows(
    agent: Agent, model: AveragedModel, run: CourseRun
) -> list[tuple[str, str, dict[str, float]]]:
    """Errors at the four drives the run commanded most, from the steady state the table
    holds and from the interpolation."""
    counts = np.bincount(run.commands)
    top = np.argsort(-counts)[:4]
    t = run.table
    drives = [(float(t.frequency[i]), float(t.duty[i]), float(t.irradiance[i])) for i in top]
    out = []
    for exact, source in ((True, "steady state"), (False, "interpolated")):
        for p in accuracy(agent, model, drives, periods=20, exact=exact):
            label = f"{p.frequency:.0f} Hz, duty {p.duty:g}, {p.irradiance * 1e-6:.2g} W/mm^2"
            out.append((label, source, p.errors()))
    return out


def markdown(
    rows: list[tuple[str, str, CourseRun, float, float, float]],
    points: list[tuple[str, str, dict[str, float]]],
) -> str:
    """The guide's tables."""
    import readme_blocks as rb

    lines = rb.table(
        [
            *("agent", "course", "completed", "agent time [s]", "camera frames"),
            *("loop [s]", "total [s]", "full series, estimated [s]", "ratio"),
        ],
        ["l", "l", "l", "r", "r", "r", "r", "r", "r"],
        [
            [
                aname,
                cname,
                "yes" if run.completed else "no",
                f"{run.time:.0f}",
                f"{run.times.size}",
                rb.timing(f"{t_loop:.2f}"),
                rb.timing(f"{total:.2f}"),
                rb.timing(f"{baseline:.0f}"),
                rb.timing(f"{baseline / total:.0f}x"),
            ]
            for aname, cname, run, t_loop, total, baseline in rows
        ],
    )
    lines += "\n" + rb.wrap(
        "Total = averaged model + drive table + loop, CPU seconds of one process. The full "
        "series is the quasi-static time series at the drive the run used most, its cost per "
        "simulated second measured over 40 periods."
    )
    keys = ("step_velocity", "step_heading", "settled_velocity", "settled_heading")
    lines += "\n" + rb.table(
        [
            f"drive ({rows[0][0]})",
            "velocities from",
            "step v",
            "step heading",
            "settled v",
            "settled heading",
        ],
        ["l", "l", "r", "r", "r", "r"],
        [[label, source, *(f"{e[k]:.3f}" for k in keys)] for label, source, e in points],
    )
    return lines


if __name__ == "__main__":
    main()
