"""The analysis's public pieces: named pose outputs, the method names (old ones deprecated),
one overestimation with one noise floor, one Monte Carlo assembly, the chain front end."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import premo
from premo.analysis.bounds import bounds
from premo.analysis.chain import AnalysedChain
from premo.analysis.forms import evaluate, natural
from premo.analysis.montecarlo import (
    HULL_NOISE,
    check_bounds,
    monte_carlo,
    overestimation,
)
from premo.analysis.pose import N_ENTRIES, PoseOutputs, config_inputs
from premo.cli.main import main
from premo.errors import PremoError
from premo.interval import Interval, sets
from premo.interval.ctx import iv
from premo.kinematics.chain import Chain

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def puma() -> AnalysedChain:
    return premo.load_model(EXAMPLES / "puma560.yaml")


def _same(a: Interval, b: Interval) -> bool:
    return np.array_equal(a.lo, b.lo, equal_nan=True) and np.array_equal(a.hi, b.hi, True)


def test_pose_outputs_round_trip_their_entries() -> None:
    out = PoseOutputs.from_entries(list(range(N_ENTRIES)))
    assert out.rotation == [[0, 1, 2], [3, 4, 5], [6, 7, 8]]
    assert (out.translation, out.position, out.skew, out.trace) == (
        [9, 10, 11],
        [12, 13, 14],
        [15, 16, 17],
        18,
    )
    assert out.entries() == list(range(N_ENTRIES))
    assert out.map(lambda x: 2 * x).position == [24, 26, 28]
    assert out.measured == [12, 13, 14, 15, 16, 17]
    with pytest.raises(ValueError, match="19 entries"):
        PoseOutputs.from_entries([0] * 18)


def test_named_outputs_are_the_chain_s_pose_and_point(puma: AnalysedChain) -> None:
    box = puma.parameter_box().reshape(1, -1)
    Q = puma.configurations(None)
    outs = evaluate(puma, box, Q, "natural")
    qb, rn = config_inputs(puma, Q)
    rot, t = puma.pose(iv, box, qb[:, None, :])
    p = puma.position(iv, box, qb[:, None, :])
    for got, want in zip(
        [*outs.rotation[1], *outs.translation, *outs.position], [*rot[1], *t, *p], strict=True
    ):
        assert _same(got, want)
    again = natural(puma, box, qb[:, None, :], rn[:, None], (len(Q), 1))
    assert all(_same(a, b) for a, b in zip(again, outs, strict=True))


@pytest.mark.parametrize(("old", "new"), [("rodrigues", "natural"), ("adaptive", "auto")])
def test_old_method_names_warn_and_give_the_same_bits(
    puma: AnalysedChain, old: str, new: str
) -> None:
    with pytest.warns(DeprecationWarning, match=f"method '{old}' is deprecated: it is '{new}'"):
        b_old = bounds(puma, None, method=old)
    b_new = bounds(puma, None, method=new)
    assert b_old.method == new
    for field in ("transform", "position", "orientation_error"):
        assert _same(getattr(b_old, field), getattr(b_new, field))


def test_an_unknown_method_names_the_methods(puma: AnalysedChain) -> None:
    with pytest.raises(PremoError, match="unknown method 'rodriguez'; choose one of auto, natural"):
        bounds(puma, None, method="rodriguez")


def test_the_cli_notes_an_old_method_name(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the note is the CLI's, not a Python warning
        assert (
            main(
                [
                    "analyze",
                    str(EXAMPLES / "puma560.yaml"),
                    "--method",
                    "adaptive",
                    "--json",
                    "--config",
                    "0,0,0,0,0,0",
                ]
            )
            == 0
        )
    captured = capsys.readouterr()
    assert captured.err == "premo: note: --method adaptive is deprecated, use auto\n"
    assert json.loads(captured.out)["results"][0]["method"] == "auto"


def test_one_noise_floor_for_every_overestimation() -> None:
    # a hull width of 1e-11 of the position's magnitude is rounding noise, 1e-6 is not
    lo = np.array([[100.0, 100.0, -1.0]])
    hull = Interval(lo, lo + np.array([[1e-9, 1e-4, 0.5]]))
    bound = Interval(lo - 1.0, lo + 1.0)
    over = overestimation(bound, hull)
    assert np.isnan(over[0, 0]) and over[0, 1] == pytest.approx(2e4) and over[0, 2] == 4.0
    assert HULL_NOISE == 1e-9


def test_the_cli_reports_the_library_s_overestimation(
    puma: AnalysedChain, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(EXAMPLES / "two_link_length_error.yaml")
    assert main(["analyze", path, "--mc", "300", "--json", "--split", "0"]) == 0
    reported = [
        r["monte_carlo"]["overestimation"] for r in json.loads(capsys.readouterr().out)["results"]
    ]
    chain = premo.load_model(path)
    b = chain.bounds(None)
    ratio = check_bounds(chain, b, 300).overestimation(b.position)
    assert reported == [[None if np.isnan(v) else float(v) for v in row] for row in ratio]
    assert any(v is None for row in reported for v in row)  # the planar arm's z


def test_the_streaming_check_samples_what_monte_carlo_samples(puma: AnalysedChain) -> None:
    b = puma.bounds(None, method="natural")
    check = check_bounds(puma, b, 500, chunk=10_000)
    mc = monte_carlo(puma, b.configs, samples=500)
    assert check.samples == mc.samples
    np.testing.assert_array_equal(check.points, mc.positions[:, : check.points.shape[1]])
    np.testing.assert_array_equal(check.hull_lo, mc.hull().lo)
    np.testing.assert_array_equal(
        check.outside, mc.outside(b.position, b.orientation_error, b.transform)
    )
    chunked = check_bounds(puma, b, 500, chunk=100)
    assert chunked.samples == check.samples and np.all(chunked.outside == 0)
    assert np.all(sets.subset(Interval(chunked.hull_lo, chunked.hull_hi), b.position))


def test_kinematics_knows_no_analysis(puma: AnalysedChain) -> None:
    assert isinstance(puma, Chain) and premo.Chain is AnalysedChain
    assert not hasattr(Chain, "bounds") and not hasattr(Chain, "monte_carlo")


def test_evaluate_takes_the_old_name_of_natural_too(puma: AnalysedChain) -> None:
    box = puma.parameter_box().reshape(1, -1)
    Q = puma.configurations(None)
    with pytest.warns(DeprecationWarning, match="'rodrigues' is deprecated"):
        old = evaluate(puma, box, Q, "rodrigues")
    new = evaluate(puma, box, Q, "natural")
    assert all(_same(a, b) for a, b in zip(old, new, strict=True))
    with pytest.raises(PremoError, match="unknown enclosure 'auto'"):
        evaluate(puma, box, Q, "auto")
