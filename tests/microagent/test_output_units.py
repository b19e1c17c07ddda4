"""Irradiance is printed in W/mm^2, the unit the options read, in every output."""

from __future__ import annotations

import json

import pytest

from premo.cli.main import main

SWEEP = ["agent", "sweep", "--param", "irradiance", "--from", "0.2", "--to", "0.8 W/mm^2"]


def test_irradiance_sweep_table_in_w_per_mm2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*SWEEP, "--num", "2", "--symmetric"]) == 0
    text = capsys.readouterr().out
    assert "W/m^2" not in text
    header = next(line for line in text.splitlines() if "forward [um/s]" in line)
    assert header.split()[:2] == ["irradiance", "[W/mm^2]"]
    rows = [line.split() for line in text.splitlines()[2:4]]
    assert [float(r[0]) for r in rows] == pytest.approx([0.2, 0.8])
    assert text.rstrip().splitlines()[-1].endswith("at irradiance 0.8 W/mm^2")


def test_irradiance_json_in_w_per_mm2(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["agent", "simulate", "--irradiance", "400 mW/mm^2", "--duration", "1 ms", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["irradiance_unit"] == "W/mm^2" and out["irradiance"] == pytest.approx(0.4)
