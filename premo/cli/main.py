"""Entry point of the ``premo`` command.

Each command lives in its own module of :mod:`premo.cli` exposing
``register(subparsers) -> None``; the module adds its parser and sets ``func`` to a
callable ``(args) -> int``. Bad input raises :class:`premo.errors.PremoError`, which is
printed on one line to stderr with exit status 2: no traceback reaches the user.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
from collections.abc import Sequence

from premo import __version__
from premo.errors import PremoError

#: command modules of premo.cli, in the order ``premo --help`` lists them
COMMAND_MODULES: tuple[str, ...] = (
    "model",
    "analyze",
    "agent",
    "design",
    "actuator",
    "report",
    "task",
    "calibrate",
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        # argparse's usage errors also exit 2; keep them to a usage line and one message
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every command registered."""
    parser = _Parser(
        prog="premo",
        description="PREcision and MObility: guaranteed precision analysis and design of "
        "microrobots, and mobility analysis and control of micro-agents.",
    )
    parser.add_argument("--version", action="version", version=f"premo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"premo.cli.{name}")
        module.register(sub)
    return parser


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


@functools.lru_cache(maxsize=1)
def _parser() -> argparse.ArgumentParser:
    # registering every command costs ~20 ms; programs and tests that call main() many
    # times in one process share one parser (parse_args keeps no state between calls)
    return build_parser()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the premo command line; return the exit status."""
    parser = _parser()
    raw = list(sys.argv[1:] if argv is None else argv)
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
