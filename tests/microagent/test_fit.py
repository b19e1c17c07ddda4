"""fit-tau: first-order time constant with a confidence interval (thesis section 7.4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from premo.errors import ModelError, PremoError
from premo.microagent.fit import first_order_peaks, fit_time_constant, read_deflection_csv
from premo.microagent.thermal import single_node

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "agents" / "tip_deflection.csv"
ON_TIMES = np.array([3, 5, 10, 15, 20, 30, 40, 50, 75, 100, 150, 200, 300, 400]) * 1e-3


def test_peaks_match_the_exact_rc_solution() -> None:
    # peak of a single RC node pulsed with period P equals the closed form of fit.py
    node = single_node(20e-3, 1.0)
    for t_on in (3e-3, 50e-3, 400e-3):
        low = node.periodic_start(1.0, t_on)
        peak = float(node.propagate(low, t_on, 1.0)[0])
        assert first_order_peaks(t_on, 20e-3, 1.0, 1.0) == pytest.approx(peak, rel=1e-10)


def test_exact_data_recovers_tau(thesis_cases: dict) -> None:
    exp = thesis_cases["laser_experiment"]
    tau = float(exp["time_constant_ms"]) * 1e-3
    dmax = float(exp["max_tip_deflection_um"]) * 1e-6
    d = first_order_peaks(ON_TIMES, tau, dmax, float(exp["pulse_period_s"]))
    fit = fit_time_constant(ON_TIMES, d, float(exp["pulse_period_s"]))
    assert fit.tau == pytest.approx(tau, rel=1e-6)
    assert fit.max_deflection == pytest.approx(dmax, rel=1e-6)
    # thesis: steady state after about 100 ms, consistent with tau ~ 20 ms
    assert fit.settling_time == pytest.approx(float(exp["steady_state_ms"]) * 1e-3, rel=0.1)


def test_confidence_interval_coverage() -> None:
    # Monte Carlo containment: the 90 % interval holds the true tau about 90 % of the time
    rng = np.random.default_rng(2026)
    truth = 20e-3
    hits = 0
    trials = 150
    for _ in range(trials):
        d = first_order_peaks(ON_TIMES, truth, 46.7e-6, 1.0) + rng.normal(0, 1e-6, ON_TIMES.size)
        fit = fit_time_constant(ON_TIMES, d, 1.0, level=0.9)
        hits += fit.tau_interval[0] <= truth <= fit.tau_interval[1]
    assert 0.8 <= hits / trials <= 0.97


def test_example_file() -> None:
    t, d = read_deflection_csv(EXAMPLE)
    assert t.size == 14 and t[0] == pytest.approx(3e-3) and d.max() < 50e-6
    fit = fit_time_constant(t, d, 1.0)
    assert fit.tau_interval[0] < 20e-3 < fit.tau_interval[1]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", r"header: expected 'on_time \[ms\],deflection \[um\]'"),
        ("time [ms],deflection [um]\n1,2\n", r"header: expected a column 'on_time \[unit\]'"),
        ("on_time [kg],deflection [um]\n1,2\n", r"header\.on_time: expected a unit of time"),
        ("on_time [ms],deflection [um]\n1,x\n", r"row 2: expected two numbers"),
        ("on_time [ms]\n1\n", r"header: expected two columns"),
    ],
)
def test_csv_errors(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "d.csv"
    path.write_text(text)
    with pytest.raises(ModelError, match=message):
        read_deflection_csv(path)


def test_fit_errors() -> None:
    with pytest.raises(PremoError, match="at least 3 distinct on-times"):
        fit_time_constant([1e-3, 1e-3, 2e-3], [1.0, 1.0, 2.0])
    with pytest.raises(PremoError, match="confidence level"):
        fit_time_constant(ON_TIMES, ON_TIMES, level=1.5)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"\x00\xff\xfe\x01binary", r"\(file\): a UTF-8 text CSV file; byte 0xff at offset 1"),
        (b"on_time [ms],deflection [um]\n1,2\x00\n", r"\(file\): a text CSV file; NUL byte"),
        (b'on_time [ms],deflection [um]\n"' + b"1" * 200_000 + b'",2\n', r"\(file\): a CSV"),
        (b"on_time [ms],deflection [um]\n1,2\nnan,3\n", r"row 3: expected a positive finite"),
        (b"on_time [ms],deflection [um]\n-1,2\n", r"row 2: expected a positive finite"),
        (b"on_time [ms],deflection [um]\n1,1e999\n", r"row 2: expected a positive finite"),
    ],
)
def test_csv_unreadable_or_bad_values(tmp_path: Path, data: bytes, message: str) -> None:
    path = tmp_path / "d.csv"
    path.write_bytes(data)
    with pytest.raises(ModelError, match=message):
        read_deflection_csv(path)
