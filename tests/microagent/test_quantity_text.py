"""Quantity strings in agent files, fit-tau headers and agent options: pint silently skips
symbol characters ('80 um☃' reads as 80 um) and reads '1e999 um' as inf; premo refuses
both, naming the field or option."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from premo.cli.main import main
from premo.errors import ModelError
from premo.microagent.fit import read_deflection_csv
from premo.units import parse_quantity, stray_character


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("1 µm", "m", 1e-6),
        ("1 μm", "m", 1e-6),
        ("2 m²", "m^2", 2.0),
        ("90 °", "rad", math.pi / 2),
        ("3 Ω", "ohm", 3.0),
        ("0.5", "", 0.5),
    ],
)
def test_unit_letters_and_symbols_are_read(text: str, unit: str, expected: float) -> None:
    assert stray_character(text) is None
    assert parse_quantity(text, unit, "a.yaml", "f") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "unit", "message"),
    [
        ("80 um\u2603", "m", r"unexpected character U\+2603 \(SNOWMAN\)"),
        ("0.3\U0001f600", "", r"unexpected character U\+1F600"),
        ("2.75 um\u202e", "m", r"unexpected character U\+202E"),
        ("5 um\x07", "m", r"unexpected character U\+0007"),
        ("1e999 um", "m", "expected a finite value"),
        ("-1e999 K", "K", "expected a finite value"),
        (float("inf"), "", "expected a finite value"),
        (10**400, "", "expected a finite value"),
        (10**400, "m", "stated explicitly"),
    ],
)
def test_stray_characters_and_overflow_are_refused(value: object, unit: str, message: str) -> None:
    with pytest.raises(ModelError, match=rf"^a\.yaml: f: .*{message}"):
        parse_quantity(value, unit, "a.yaml", "f")


def test_fit_tau_header_unit_with_a_stray_character(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    path.write_text("on_time [ms\u2603],deflection [um]\n1,2\n2,3\n3,4\n", encoding="utf-8")
    with pytest.raises(ModelError, match=r"header\.on_time: expected a unit of time"):
        read_deflection_csv(path)


def test_fit_tau_header_unit_that_is_not_finite(tmp_path: Path) -> None:
    # the header goes through the same quantity parser as agent files: an infinite unit
    # factor is the header's fault, not (as it was) "fewer than 3 distinct on-times"
    path = tmp_path / "d.csv"
    path.write_text("on_time [1e999 ms],deflection [um]\n1,2\n2,3\n3,4\n", encoding="utf-8")
    with pytest.raises(
        ModelError, match=r"header\.on_time: expected a unit of time, got '1e999 ms'$"
    ):
        read_deflection_csv(path)


def test_agent_option_with_a_stray_character(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["agent", "simulate", "--duration", "5 ms\u2603"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("premo: error: --duration: expected")
