"""One ``--config`` parser for every command: leading minus signs, symbolic values and units,
empty positions named, values echoed as typed (issue 8, item 3)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import mpmath
import pytest

import premo
from premo.cli.configs import parse_configs
from premo.cli.main import build_parser, join_negative_values, main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PUMA = str(EXAMPLES / "puma560.yaml")
PPR = str(EXAMPLES / "ppr_stage.yaml")  # mm and deg


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_every_option_with_a_value_accepts_a_leading_minus() -> None:
    parser = build_parser()
    valued: list[str] = []

    def walk(p: Any) -> None:
        for action in p._actions:
            if hasattr(action, "choices") and isinstance(action.choices, dict):
                for sub in action.choices.values():
                    walk(sub)
            elif action.option_strings and action.nargs != 0:
                valued.extend(action.option_strings)

    walk(parser)
    assert "--config" in valued and "--accuracy" in valued
    for option in valued:
        assert join_negative_values(parser, ["x", option, "-1,2"]) == ["x", f"{option}=-1,2"]
    # an option after an option is left alone, and so is a flag
    assert join_negative_values(parser, ["--config", "--json"]) == ["--config", "--json"]
    assert join_negative_values(parser, ["--json", "-3"]) == ["--json", "-3"]


def test_negative_configuration_as_a_separate_argument(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = run(
        capsys, "analyze", PUMA, "--config", "-10,20,30,0,0,0", "--method", "natural", "--json"
    )
    assert rc == 0, err
    assert json.loads(out)["results"][0]["config"] == [-10, 20, 30, 0, 0, 0]


def test_values_are_echoed_as_typed(capsys: pytest.CaptureFixture[str]) -> None:
    # a degree model: the round trip through radians would print 7.300000000000001
    rc, out, err = run(capsys, "analyze", PPR, "--config", "0,0,7.3", "--json")
    assert rc == 0, err
    assert json.loads(out)["results"][0]["config"] == [0, 0, 7.3]
    rc, out, _ = run(capsys, "analyze", PPR, "--config", "1 mm,2 um,pi/4 rad", "--json")
    assert json.loads(out)["results"][0]["config"] == [1, 0.002, 45]


def test_empty_position_is_named(capsys: pytest.CaptureFixture[str]) -> None:
    rc, _, err = run(capsys, "analyze", PPR, "--config", "1,,3")
    assert rc == 2
    assert err.strip().splitlines() == [
        "premo: error: --config '1,,3': position 2 (joint 'y') is empty; expected a value"
    ]


def test_bad_value_names_the_joint(capsys: pytest.CaptureFixture[str]) -> None:
    rc, _, err = run(
        capsys,
        "design",
        "tolerances",
        PPR,
        "--target",
        "30 um",
        "--parameters",
        "dq",
        "--config",
        "200,400,10 mm",
    )
    assert rc == 2
    assert "--config '200,400,10 mm': joint 'theta': an angle" in err


def test_design_commands_accept_what_analyze_accepts(capsys: pytest.CaptureFixture[str]) -> None:
    # pi/4 and "90 deg" read the same in analyze and in design resolution / tolerances
    texts = ["0,-pi/4,90 deg,0,0,0"]
    chain = premo.load_model(PUMA)
    cs = parse_configs(chain, texts)
    exact = [0, -mpmath.pi / 4, mpmath.pi / 2, 0, 0, 0]
    for k, value in enumerate(exact):
        assert mpmath.mpf(float(cs.lo[0, k])) <= value <= mpmath.mpf(float(cs.hi[0, k]))
    rc, out, err = run(
        capsys, "design", "resolution", PUMA, "--accuracy", "100 um", "--config", texts[0], "--json"
    )
    assert rc == 0, err
    res = json.loads(out)["results"][0]
    assert res["config"] == pytest.approx([0, -0.7853981633974483, 1.5707963267948966, 0, 0, 0])
    rc, out, err = run(
        capsys,
        "design",
        "tolerances",
        PPR,
        "--target",
        "30 um",
        "--parameters",
        "dq",
        "--config",
        "200,400,-45 deg",
        "--json",
    )
    assert rc == 0, err


def test_inverse_ranges_round_the_safe_way() -> None:
    # the search box outward, the target inward: 0.1 and 0.2 are no binary numbers
    from fractions import Fraction

    from premo.cli.options import exact_range

    model = premo.load_model(PPR).model
    lo, hi = exact_range("0.1", "0.2", "length", model, "--target", inward=True)
    assert Fraction(lo) >= Fraction(1, 10) and Fraction(hi) <= Fraction(2, 10)
    lo, hi = exact_range("0.1", "0.2", "length", model, "--unknowns", inward=False)
    assert Fraction(lo) <= Fraction(1, 10) and Fraction(hi) >= Fraction(2, 10)
    # angles in the model's unit (deg here), from any unit written
    lo, hi = exact_range("-pi/4 rad", "1 deg", "angle", model, "--unknowns", inward=False)
    assert mpmath.mpf(lo) <= -45 and mpmath.mpf(hi) >= 1


def test_config_box_is_enclosed_outward(capsys: pytest.CaptureFixture[str]) -> None:
    # --config-box ends read exactly in any unit, the box rounded outward
    rc, out, err = run(
        capsys,
        "design",
        "resolution",
        PUMA,
        "--accuracy",
        "100 um",
        "--joints",
        "theta1",
        "--config-box",
        "theta2=-0.1:0.1 rad",
        "--json",
    )
    assert rc == 0, err
    assert json.loads(out)["feasible"] is True
    rc, _, err = run(
        capsys, "design", "resolution", PUMA, "--accuracy", "100 um", "--config-box", "theta2=0:inf"
    )
    assert rc == 2 and "finite" in err
