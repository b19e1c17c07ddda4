"""Entry point of the ``premo`` command.

Each command lives in its own module of :mod:`premo.cli` exposing
``register(subparsers) -> None``; the module adds its parser and sets ``func`` to a
callable ``(args) -> int``. Bad input raises :class:`premo.errors.PremoError`, which is
printed on one line to stderr with exit status 2: no traceback reaches the user.

Only the module of the command being run is imported (:func:`command_of`): importing them
all would load numba, scipy and matplotlib, about a second, before ``premo --help`` could
answer. The other commands are registered by name and help line (:data:`COMMANDS`) only.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
from collections.abc import Sequence

from premo import __version__
from premo.errors import PremoError

#: the commands (each in the module premo.cli.<name>), in the order ``premo --help`` lists
#: them, with their help lines: a copy of what each module's ``register`` passes, so that the
#: listing needs none of them imported (tests/cli/test_startup.py checks that they agree)
COMMANDS: dict[str, str] = {
    "model": "model files: validate and list parameters, URDF in and out",
    "analyze": "guaranteed end-effector pose bounds of a model, with Monte Carlo check",
    "agent": "micro-agents (laser, magnetic, vibration): simulate, sweep, crossover, peak, "
    "trajectory, fit-tau, magnetic, robustness, tracking, vibration, course, address",
    "design": "precision design: encoder resolutions, tolerances, inverse pavings",
    "actuator": "thermal micro-actuators: beam netlists, deflection, forces, modes, sweeps",
    "report": "a self-contained HTML report: model, bounds, Monte Carlo, sensitivity, design",
    "task": "micro-assembly task check: guaranteed success, control mode, tolerances, yield",
    "calibrate": "guaranteed calibration: parameter intervals consistent with measured poses",
}
#: command modules of premo.cli, in the order ``premo --help`` lists them
COMMAND_MODULES: tuple[str, ...] = tuple(COMMANDS)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        # argparse's usage errors also exit 2; keep them to a usage line and one message
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser(full: Sequence[str] = COMMAND_MODULES) -> argparse.ArgumentParser:
    """Return the top-level parser with the commands ``full`` registered by their modules
    (by default every command) and the others by name and help line only.

    Parameters
    ----------
    full : sequence of str
        Names of :data:`COMMANDS` whose modules are imported and register their parsers.

    Returns
    -------
    argparse.ArgumentParser
        The ``premo`` parser; parsing a command not in ``full`` gives no ``func``.
    """
    parser = _Parser(
        prog="premo",
        description="PREcision and MObility: guaranteed precision analysis and design of "
        "microrobots, and mobility analysis and control of micro-agents.",
    )
    parser.add_argument("--version", action="version", version=f"premo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, line in COMMANDS.items():
        if name in full:
            importlib.import_module(f"premo.cli.{name}").register(sub)
        else:
            sub.add_parser(name, help=line)
    return parser


def command_of(argv: Sequence[str]) -> str | None:
    """The command ``argv`` runs: its first token that names one (``None``: none does).

    The top-level options (``-h``, ``--version``) take no value, so a token before the
    command is one of them or a mistake that argparse reports the same either way.
    """
    return next((token for token in argv if token in COMMANDS), None)


def _options(parser: argparse.ArgumentParser) -> tuple[set[str], set[str]]:
    """Every option string of the parser and its subparsers, and those that take a value."""
    every: set[str] = set()
    valued: set[str] = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                e, v = _options(sub)
                every |= e
                valued |= v
            continue
        every.update(action.option_strings)
        if action.option_strings and action.nargs != 0:
            valued.update(action.option_strings)
    return every, valued


def join_negative_values(parser: argparse.ArgumentParser, argv: Sequence[str]) -> list[str]:
    """Attach a value that begins with a minus sign to its option (``--config -10,20`` to
    ``--config=-10,20``): argparse would take it for an option and refuse the command."""
    every, valued = _options(parser)
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if (
            token in valued
            and nxt is not None
            and nxt.startswith("-")
            and nxt.split("=", 1)[0] not in every
        ):
            out.append(f"{token}={nxt}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


@functools.cache
def _parser(command: str | None) -> argparse.ArgumentParser:
    # registering a command costs milliseconds; programs and tests that call main() many
    # times in one process share one parser per command (parse_args keeps no state)
    return build_parser(() if command is None else (command,))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the premo command line; return the exit status."""
    raw = list(sys.argv[1:] if argv is None else argv)
    parser = _parser(command_of(raw))
    args = parser.parse_args(join_negative_values(parser, raw))
    func = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 0
    try:
        plot = getattr(args, "plot", None)
        if plot is not None:
            from premo.cli.plotfile import check_plot_path

            check_plot_path(plot)
        return int(func(args) or 0)
    except PremoError as exc:
        print(f"premo: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("premo: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
