"""Error messages name the option or file they are about; ``premo agent`` lists its commands."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest
from cli_errors import one_line_error as _error

from premo.cli import agent as agent_cli
from premo.cli.main import build_parser, main

REPO = Path(__file__).resolve().parents[1]
CSV = str(REPO / "examples" / "agents" / "tip_deflection.csv")
PUMA = str(REPO / "examples" / "puma560.yaml")
PPR = str(REPO / "examples" / "ppr_stage.yaml")


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def test_agent_help_lists_every_subcommand(capsys: pytest.CaptureFixture[str]) -> None:
    agent = _subcommands(build_parser())["agent"]
    names = list(_subcommands(agent))
    assert names == list(agent_cli.SUBCOMMANDS)
    with pytest.raises(SystemExit):
        main(["--help"])
    top = capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["agent", "--help"])
    own = capsys.readouterr().out
    described = own.split("positional arguments")[0]
    for name in names:
        assert name in " ".join(top.split()), name  # the line of `premo --help`
        assert name in described, name  # the description of `premo agent --help`


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["agent", "fit-tau", CSV, "--period", "5 ms"],
            "--period: expected at least the longest on-time in ",
        ),
        (["agent", "fit-tau", CSV, "--period", "0.399"], "(400 ms), got '0.399'"),
        (["agent", "fit-tau", CSV, "--level", "1.5"], "--level: expected a confidence level"),
        (["agent", "simulate", "--frequency", "1e400"], "--frequency: expected a finite value"),
        (["agent", "simulate", "--frequency", "1e400 Hz"], "--frequency: expected a finite"),
        (["agent", "simulate", "--irradiance", "1e999"], "--irradiance: expected a finite"),
        (["agent", "simulate", "--duration", "1e400"], "--duration: expected a finite value"),
        (["agent", "sweep", "--to", "1e400"], "--to: expected a finite value"),
        (
            ["design", "resolution", PUMA, "--accuracy=-1 um"],
            "--accuracy: expected a positive length, got '-1 um'",
        ),
        (
            ["design", "tolerances", PPR, "--target", "0 um", "--parameters", "x"],
            "--target: expected a positive length, got '0 um'",
        ),
    ],
)
def test_messages_name_their_option(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    assert message in _error(capsys, argv)


def test_period_equal_to_the_longest_on_time_is_accepted(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # the laser on for the whole period is the limit, not beyond it
    assert main(["agent", "fit-tau", CSV, "--period", "400 ms", "--json"]) == 0
    capsys.readouterr()


def test_crossover_outside_its_range(capsys: pytest.CaptureFixture[str]) -> None:
    asymmetric = _error(capsys, ["agent", "crossover", "--from", "10", "--to", "20"])
    assert asymmetric.startswith("premo: error: --from/--to: the angular velocity does not")
    assert "symmetric" not in asymmetric and "try a wider one" in asymmetric
    symmetric = _error(
        capsys, ["agent", "crossover", "--symmetric", "--from", "1000", "--to", "2000"]
    )
    assert "--from/--to: " in symmetric and "a mirror-symmetric design never turns" in symmetric


def test_peak_outside_its_range(capsys: pytest.CaptureFixture[str]) -> None:
    message = _error(capsys, ["agent", "peak", "--from", "10", "--to", "20"])
    assert message.startswith("premo: error: --from/--to: the forward velocity has no")
