"""``premo design resolution`` prints a table that reads in an 80-column terminal."""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path
from typing import Any

import pytest

from premo.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PUMA = str(EXAMPLES / "puma560.yaml")
ARGS = ["design", "resolution", PUMA, "--accuracy", "100 um", "--joints", "theta1,theta2,theta3"]


def _run(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return out.getvalue()


@pytest.fixture(scope="module")
def outputs() -> tuple[str, dict[str, Any]]:
    """The human table at 80 columns and the JSON of the thesis's first configuration."""
    argv = [*ARGS, "--config", "0,-0.7853981633974483,1.5707963267948966,0,0,0"]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("COLUMNS", "80")
        text = _run(argv)
    return text, json.loads(_run([*argv, "--json"]))


def test_fits_80_columns_without_cut_cells(outputs: tuple[str, dict[str, Any]]) -> None:
    text, _ = outputs
    assert "…" not in text
    assert max(len(line) for line in text.splitlines()) <= 80


def test_shows_tolerance_unit_counts_and_bits(outputs: tuple[str, dict[str, Any]]) -> None:
    text, data = outputs
    (row,) = data["results"]
    assert "[urad]" in text and "counts" in text and "bits" in text
    for joint in ("theta1", "theta2", "theta3"):
        counts, bits = row["counts_per_revolution"][joint], row["bits"][joint]
        assert bits == (counts - 1).bit_length()  # ceil(log2(counts))
        line = next(ln for ln in text.splitlines() if re.search(rf"\b{joint}\b", ln))
        cells = line.split()
        # tolerance in urad (the JSON is in rad), counts per revolution, bits
        tol_urad = float(cells[cells.index(joint) + 1])
        assert tol_urad == pytest.approx(row["tolerance"][joint] * 1e6, rel=1e-3)
        assert str(counts) in cells and str(bits) in cells


def test_unconstrained_joints_read_any_without_a_unit_of_their_own() -> None:
    # the wrist joints do not move the wrist centre: no encoder, and no column of units
    argv = ["design", "resolution", PUMA, "--accuracy", "100 um"]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("COLUMNS", "80")
        text = _run([*argv, "--config", "0,-0.7853981633974483,1.5707963267948966,0,0,0"])
    # the table; the notes below it are prose lines that a terminal wraps
    table = [ln for ln in text.splitlines() if not ln.startswith(("unconstrained", "infeasible"))]
    assert "…" not in text and max(len(line) for line in table) <= 80
    assert "[urad]" in text and " rad " not in "\n".join(table)
    for joint in ("theta4", "theta5", "theta6"):
        line = next(ln for ln in text.splitlines() if re.search(rf"\b{joint}\b", ln))
        assert line.split()[1:3] == ["any", "any"]
