"""The trends of thesis section 7.3 (figs 7.9-7.16), as premo's frame model computes them.

Temperatures as in the thesis's SUGAR runs: T_high on the hot arm, T_low = T_high / 4 on the
cold arm (bimorph), every beam at T (chevron). Where premo's optimum differs from the
thesis's, the test pins premo's value and says why.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from refdata import thesis_cases

from premo.actuator import load_netlist
from premo.actuator.forces import forces
from premo.actuator.generators import BimorphSpec, ChevronSpec, bimorph, chevron
from premo.actuator.sweep import sweep

REPORTED = thesis_cases("microagent")["actuator_designs"]["reported"]


def _bimorph_sugar() -> object:
    """SUGAR's netlist (table A.2): the thick arm is l_leg - l_short long."""
    return load_netlist(bimorph(BimorphSpec(l_thick="l_leg - l_short")))


def _peak(values: np.ndarray, curve: np.ndarray) -> float:
    i = int(np.argmax(curve))
    assert 0 < i < len(curve) - 1, "the optimum must be interior"
    return float(values[i])


def test_table_parameters_are_those_of_the_thesis() -> None:
    table = thesis_cases("microagent")["actuator_designs"]
    spec, chev = BimorphSpec(), ChevronSpec()
    for key in ("w_anchor", "l_short", "l_thick", "w_thick", "l_leg", "w_thin", "w_gap"):
        assert float(getattr(spec, key)) == table["bimorph"][f"{key}_um"]
    assert float(chev.l_beam) == table["chevron"]["l_beam_um"]
    assert float(chev.w_gap) == table["chevron"]["w_gap_um"]
    assert chev.angle == f"{table['chevron']['angle_zero_deg']} deg"


def test_bimorph_hot_beam_width_optimum_near_11_um() -> None:
    # the thesis's "hot beam width" of fig 7.9a is w_thick (table 7.3: 11 um)
    values = np.arange(5.0, 21.0, 0.5)
    res = sweep(load_netlist(bimorph()), "w_thick", values, ["uy:tip"])
    best = _peak(values, res.table[0])
    assert abs(best - REPORTED["best_hot_beam_width_um"]) <= 1.5
    assert best == pytest.approx(12.0, abs=0.5)  # premo: 12 um, the curve flat within 0.1 %


def test_bimorph_deflection_falls_with_the_gap() -> None:
    values = np.arange(1.0, 6.01, 0.5)
    curve = sweep(load_netlist(bimorph()), "w_gap", values, ["uy:tip"]).table[0]
    assert REPORTED["smaller_gap_more_deflection"]
    assert np.all(np.diff(curve) < 0)


def test_bimorph_short_beam_length_has_an_optimum() -> None:
    # thesis: 100 um. premo, on SUGAR's netlist (the thick arm l_leg - l_short): 120 um, the
    # value of the thesis's own script (table A.1); the optimum is flat, 100 um within 0.5 %
    values = np.arange(40.0, 221.0, 10.0)
    curve = sweep(_bimorph_sugar(), "l_short", values, ["uy:tip"]).table[0]
    best = _peak(values, curve)
    assert best == pytest.approx(120.0, abs=10.0)
    at_100 = curve[list(values).index(100.0)]
    assert at_100 > 0.99 * curve.max()
    assert REPORTED["best_short_beam_length_um"] == 100


def test_bimorph_thin_beam_width_near_linear_above_the_optimum() -> None:
    # thesis: near linear, more deflection for a thinner hot beam down to the process limit.
    # premo: linear within 3 % from 4 to 8 um, but below ~3 um the hot beam is too slender
    # to push the cold arm (it bends instead), so the curve turns over near 3 um
    values = np.arange(4.0, 8.01, 0.5)
    curve = sweep(load_netlist(bimorph()), "w_thin", values, ["uy:tip"]).table[0]
    fit = np.polyval(np.polyfit(values, curve, 1), values)
    assert np.max(np.abs(curve - fit)) < 0.03 * np.ptp(curve)
    assert np.all(np.diff(curve) < 0)
    thin = np.arange(2.0, 4.01, 0.25)
    low = sweep(load_netlist(bimorph()), "w_thin", thin, ["uy:tip"]).table[0]
    assert 2.5 <= _peak(thin, low) <= 3.75


def test_chevron_deflection_peaks_near_one_degree() -> None:
    # linear theory puts the peak at sin(theta) = w / L: 2.5 / 140 -> 1.02 deg
    values = np.linspace(0.2, 3.0, 57)
    curve = sweep(load_netlist(chevron()), "angle", values, ["uy:apex"]).table[0]
    best = _peak(values, curve)
    assert best == pytest.approx(REPORTED["chevron_best_initial_angle_deg"], abs=0.1)
    assert best == pytest.approx(math.degrees(math.asin(2.5 / 140)), abs=0.05)


def test_chevron_deflection_falls_with_beam_width() -> None:
    values = np.linspace(1.0, 5.0, 9)
    curve = sweep(load_netlist(chevron()), "w_beam", values, ["uy:apex"]).table[0]
    assert np.all(np.diff(curve) < 0)


def test_chevron_force_is_linear_in_temperature() -> None:
    values = np.linspace(100.0, 1000.0, 10)
    res = sweep(load_netlist(chevron()), "T", values, ["blocked_force:apex"])
    assert REPORTED["chevron_force_linear_in_temperature"]
    np.testing.assert_allclose(res.table[0] / values, res.table[0][0] / values[0], rtol=1e-9)


def test_chevron_force_grows_with_the_beam_count() -> None:
    force = [
        forces(load_netlist(chevron(ChevronSpec(beams=n))), "apex", (0, 1)).blocked_force
        for n in (1, 2, 3, 4, 6)
    ]
    assert REPORTED["chevron_force_grows_with_beam_count"]
    assert np.all(np.diff(force) > 0)
    # each pair adds its own thrust 2 E t w alpha T sin(theta): proportional to the count
    np.testing.assert_allclose(np.array(force) / force[0], [1, 2, 3, 4, 6], rtol=0.02)


def test_chevron_force_well_above_the_bimorph_at_equal_deflection() -> None:
    # fig 7.16: at the table 7.3 designs' equal deflection, a single chevron pair pushes
    # several times harder than the bimorph leg
    bi = forces(load_netlist(bimorph()), "tip")
    ch_net = load_netlist(chevron())
    ch = forces(ch_net, "apex", (0, 1))
    rise = 600.0 * bi.free_deflection / ch.free_deflection  # linear in the rise
    ch_equal = forces(ch_net.with_parameters({"T": rise}), "apex", (0, 1))
    assert ch_equal.free_deflection == pytest.approx(bi.free_deflection, rel=1e-9)
    assert REPORTED["chevron_force_much_higher_than_bimorph"]
    assert ch_equal.blocked_force > 2.5 * bi.blocked_force


def test_heating_and_cooling_forces_differ_slightly_in_second_order() -> None:
    # fig 7.11b: the balancing-force method gives slightly different forces
    f = forces(load_netlist(bimorph()), "tip", second_order=True)
    assert f.second_order and not f.warnings
    assert f.heating_force != f.cooling_force
    assert abs(f.heating_force / f.cooling_force - 1) < 0.1
    lin = forces(load_netlist(bimorph()), "tip")
    assert lin.heating_force == lin.cooling_force == lin.blocked_force
