"""Figures of a closed-loop course run: the field, gates, planned and driven paths.

Imported lazily by :mod:`premo.cli.agent_course` only. :func:`plot_course` draws the course
with the driven path coloured by the commanded pulse frequency, beside the commanded
frequency over time; :func:`animate_course` writes the run as a matplotlib animation
(``.gif`` through Pillow, ``.mp4`` through ffmpeg).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from premo.microagent.address import Addressing
from premo.microagent.course import Course
from premo.microagent.course_run import CourseRun
from premo.viz.figure import new_figure, save

__all__ = ["animate_course", "plot_address", "plot_course"]

#: frames of an animation
ANIMATION_FRAMES = 60
#: the most path points drawn (a course has hundreds of thousands of camera frames)
POINTS = 4000


def _thin(n: int) -> np.ndarray[Any, np.dtype[np.int_]]:
    """Indices of at most :data:`POINTS` of ``n`` samples, first and last included."""
    return np.unique(np.linspace(0, n - 1, min(n, POINTS)).astype(int))


def _draw_course(ax: Any, course: Course) -> None:
    """Field outline, gates with their numbers, start pose; axes in mm."""
    w, h = course.width * 1e3, course.height * 1e3
    ax.plot([0, w, w, 0, 0], [0, 0, h, h, 0], color="0.3", lw=1.0)
    for gate in course.gates:
        (ax_, ay), (bx, by) = gate.left, gate.right
        ax.plot([ax_ * 1e3, bx * 1e3], [ay * 1e3, by * 1e3], color="tab:blue", lw=3)
        ax.plot([ax_ * 1e3, bx * 1e3], [ay * 1e3, by * 1e3], "o", color="tab:blue", ms=4)
        cx, cy = gate.centre
        ax.annotate(
            gate.name,
            (cx * 1e3, cy * 1e3),
            xytext=(6, 6),
            textcoords="offset points",
            color="tab:blue",
            fontsize=9,
        )
    x, y, psi = course.start
    scale = 0.05 * max(w, h)
    ax.annotate(
        "start",
        xy=(x * 1e3 + scale * np.cos(psi), y * 1e3 + scale * np.sin(psi)),
        xytext=(x * 1e3, y * 1e3),
        arrowprops={"arrowstyle": "->", "color": "k"},
        fontsize=8,
    )
    margin = 0.03 * max(w, h)
    ax.set_xlim(-margin, w + margin)
    ax.set_ylim(-margin, h + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")


def _status(run: CourseRun) -> str:
    if run.completed:
        return f"completed in {run.time:.4g} s"
    return f"not completed: {run.reason}"


def plot_course(run: CourseRun, path: str | None = None, name: str = "") -> Figure:
    """The course with the planned and driven paths, and the commanded frequency."""
    fig = new_figure(11.0, 5.2)
    ax, axf = fig.subplots(1, 2, width_ratios=[1.2, 1.0])
    _draw_course(ax, run.course)
    title = f"{name}: {run.course.name}" if name else run.course.name
    ax.set_title(f"{title}\n{_status(run)}", fontsize=10)
    if run.plan is None:
        axf.set_axis_off()
        axf.text(0.5, 0.5, _status(run), ha="center", va="center", wrap=True, fontsize=9)
        return save(fig, path)
    plan = run.plan.poses[_thin(run.plan.poses.shape[0])]
    ax.plot(plan[:, 0] * 1e3, plan[:, 1] * 1e3, "k--", lw=0.7, label="plan")
    keep = _thin(run.poses.shape[0])
    xy = run.poses[keep, :2] * 1e3
    freq = run.frequencies[keep]
    segments = np.stack([xy[:-1], xy[1:]], axis=1)
    lines = LineCollection(list(segments), cmap="viridis", linewidths=1.6)
    lines.set_array(freq[:-1])
    ax.add_collection(lines)
    fig.colorbar(lines, ax=ax, label="commanded pulse frequency [Hz]", shrink=0.8)
    ax.legend(loc="lower right", fontsize=8)
    # the command switches between neighbouring drives from frame to frame; the mean over
    # a second of frames is what steers
    every = run.frequencies
    width = max(1, round(run.camera.fps))
    mean = np.convolve(every, np.ones(width) / width, mode="same")[keep]
    axf.plot(run.times[keep], freq, lw=0.3, color="tab:green", alpha=0.25, label="per frame")
    axf.plot(run.times[keep], mean, lw=1.0, color="tab:green", label="mean over 1 s")
    axf.legend(loc="lower right", fontsize=8)
    for gate, t in run.gates:
        axf.axvline(t, color="tab:blue", lw=0.8, ls=":")
        axf.annotate(
            f"gate {gate}",
            (t, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=8,
            rotation=90,
            va="top",
            ha="right",
        )
    axf.set_xlim(0.0, float(run.times[-1]) or 1.0)
    axf.set_xlabel("time [s]")
    axf.set_ylabel("pulse frequency [Hz]")
    axf.set_title("laser drive commanded per camera frame", fontsize=10)
    return save(fig, path)


def animate_course(run: CourseRun, path: str, name: str = "") -> None:
    """Write the run as an animation: the agent's path growing over the course.

    ``path`` ends in ``.gif`` (written with Pillow) or ``.mp4`` (matplotlib's ffmpeg
    writer, which the command line checks for beforehand). The course is drawn once; each
    frame redraws only the path, the agent and the caption on that background.
    """
    from matplotlib.animation import FFMpegWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    # no layout engine: constrained layout would run again for every frame
    fig = Figure(figsize=(5.0, 4.6), dpi=72)
    canvas = FigureCanvasAgg(fig)
    ax = fig.subplots()
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.11, top=0.92)
    _draw_course(ax, run.course)
    if run.plan is not None:
        plan = run.plan.poses[_thin(run.plan.poses.shape[0])]
        ax.plot(plan[:, 0] * 1e3, plan[:, 1] * 1e3, "k--", lw=0.6)
    (trail,) = ax.plot([], [], color="tab:red", lw=1.2, animated=True)
    (agent,) = ax.plot([], [], "o", color="tab:red", ms=6, animated=True)
    label = fig.text(0.5, 0.96, "", ha="center", va="center", fontsize=9, animated=True)
    keep = _thin(run.poses.shape[0])
    xy = run.poses[keep, :2] * 1e3
    marks = np.unique(np.linspace(0, xy.shape[0] - 1, ANIMATION_FRAMES).astype(int))
    prefix = f"{name}: " if name else ""
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)

    def frame(k: int) -> None:
        canvas.restore_region(background)
        trail.set_data(xy[: k + 1, 0], xy[: k + 1, 1])
        agent.set_data([xy[k, 0]], [xy[k, 1]])
        j = int(keep[k])
        label.set_text(f"{prefix}t = {run.times[j]:.0f} s, {run.frequencies[j]:.0f} Hz commanded")
        for artist in (trail, agent):
            ax.draw_artist(artist)
        fig.draw_artist(label)

    if path.lower().endswith(".gif"):
        images = []
        for k in marks:
            frame(int(k))
            # the canvas buffer is reused by the next frame: copy it out
            images.append(Image.fromarray(np.asarray(canvas.buffer_rgba()).copy()))
        rgb = [im.convert("RGB") for im in images]
        rgb[0].save(path, save_all=True, append_images=rgb[1:], duration=66, loop=0)
        return
    # the ffmpeg writer saves whole figures, which leave animated artists out
    for artist in (trail, agent, label):
        artist.set_animated(False)
    writer = FFMpegWriter(fps=15)
    with writer.saving(fig, path, dpi=72):
        for k in marks:
            frame(int(k))
            writer.grab_frame()


def plot_address(result: Addressing, path: str | None = None) -> Figure:
    """Forward velocity versus pulse frequency of each agent under the one beam, each
    agent's best frequency marked, and the plan's dwell times."""
    fig = new_figure(8.0, 5.0)
    ax = fig.subplots()
    for i, name in enumerate(result.names):
        (line,) = ax.plot(result.frequencies, result.forward[i] * 1e6, label=name)
        j = result.best[i]
        tag = "selective" if result.selective[i] else "not selective"
        ax.plot(
            result.frequencies[j],
            result.forward[i, j] * 1e6,
            "o",
            color=line.get_color(),
            label=f"{name}: best {result.frequencies[j]:.4g} Hz ({tag})",
        )
    for f, t in result.steps:
        ax.axvline(f, color="0.5", lw=0.8, ls=":")
        ax.annotate(
            f"{t:.3g} s",
            (f, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=8,
            rotation=90,
            va="top",
            ha="right",
        )
    ax.set_xscale("log")
    ax.set_xlabel("pulse frequency [Hz]")
    ax.set_ylabel("forward velocity [um/s]")
    ax.set_ylim(bottom=0.0)
    total = sum(t for _, t in result.steps)
    ax.set_title(
        f"one beam, {len(result.names)} agents: plan of {total:.4g} s (dotted: dwell "
        f"frequencies); others at most {result.fraction:g} of the addressed speed",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="center right")
    return save(fig, path)
