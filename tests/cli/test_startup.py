"""Start-up cost (issue 13): ``import premo`` and every ``--help`` of the command line load
none of the heavy libraries, and the command line parses the same when it registers only
the command being run.

No timing is asserted (``benchmarks/startup.py`` measures it): each check runs a fresh
interpreter and reads what it imported from ``sys.modules``. numba alone costs about 0.4 s
to import, scipy.optimize 0.3 s, matplotlib more.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

import pytest

from premo.cli.main import COMMANDS, build_parser, command_of

#: libraries (and premo's interval core, which imports numba) that no help may import
HEAVY = ("numba", "llvmlite", "scipy", "matplotlib", "pint", "plotly", "rich", "yaml")

_PROBE = """
import contextlib, io, json, sys
from premo.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    try:
        main({argv!r})
    except SystemExit:
        pass
print(json.dumps(sorted(sys.modules)))
"""


def _imported(code: str) -> set[str]:
    """The modules a fresh interpreter has imported after running ``code``, whose last line
    of output is the JSON list of them."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(json.loads(out.stdout.splitlines()[-1]))


def _heavy(modules: set[str]) -> list[str]:
    return sorted(m for m in modules if m.split(".")[0] in HEAVY or m.startswith("premo.interval"))


def test_import_premo_loads_no_library() -> None:
    modules = _imported("import json, sys, premo; print(json.dumps(sorted(sys.modules)))")
    # premo's parts load on first use (premo.Chain, premo.load_model): not even numpy
    assert _heavy(modules) == []
    assert "numpy" not in modules
    assert sorted(m for m in modules if m.startswith("premo")) == ["premo"]


@pytest.mark.parametrize("argv", [[], ["--help"], ["--version"]], ids=repr)
def test_the_top_level_loads_no_command(argv: list[str]) -> None:
    modules = _imported(_PROBE.format(argv=argv))
    assert _heavy(modules) == []
    assert "numpy" not in modules
    assert not [m for m in modules if m.startswith("premo.cli.") and m != "premo.cli.main"]


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_command_help_loads_no_heavy_library(command: str) -> None:
    # a command registers its whole tree of subcommands at once, so its help imports
    # what every subcommand's help does
    modules = _imported(_PROBE.format(argv=[command, "--help"]))
    assert _heavy(modules) == []
    others = {f"premo.cli.{c}" for c in COMMANDS} - {f"premo.cli.{command}"}
    assert not others & modules


def _commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def _help_lines(parser: argparse.ArgumentParser) -> dict[str, str | None]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {a.dest: a.help for a in action._choices_actions}


def test_the_listing_is_the_modules_own() -> None:
    full = build_parser()
    # a command module's help line changed: copy it into premo.cli.main.COMMANDS
    assert _help_lines(full) == COMMANDS
    assert list(_commands(full)) == list(COMMANDS)
    assert build_parser(()).format_help() == full.format_help()


def _trees(parser: argparse.ArgumentParser, prefix: str = "") -> dict[str, str]:
    """Every (sub)command of ``parser`` by its words, with its help text."""
    out = {prefix: parser.format_help()}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out.update(_trees(sub, f"{prefix} {name}".strip()))
    return out


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_command_alone_parses_as_among_all(command: str) -> None:
    alone = _commands(build_parser((command,)))[command]
    among = _commands(build_parser())[command]
    assert _trees(alone) == _trees(among)


def test_the_command_is_the_first_word_naming_one() -> None:
    assert command_of(["analyze", "examples/puma560.yaml", "--mc", "10"]) == "analyze"
    assert command_of(["-h", "design", "inverse"]) == "design"
    assert command_of(["report", "design"]) == "report"  # a file named like a command
    assert command_of(["--help"]) is None
    assert command_of([]) is None
    assert command_of(["analyse"]) is None  # argparse names the valid choices
