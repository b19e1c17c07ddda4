"""The readings of the thesis model (``model:``) and ``material.absorptance``, against closed
forms on small networks; the periodic steady state in closed form against the walker."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from premo.errors import ModelError
from premo.microagent import periodic
from premo.microagent.agent import Agent, sweep
from premo.microagent.agentfile import agent_from_dict, load_agent
from premo.microagent.agentmodel import Readings
from premo.microagent.assembly import build_network
from premo.microagent.rotation import friction_moment, heading, moment_of_inertia

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "agents"
K_SI, K_AIR, H = 130.0, 0.026, 1.5e-6


def _two_sections(**model: str) -> dict:
    """A frame and a beam set, linked, on the default agent's other fields."""
    import yaml

    data = yaml.safe_load((EXAMPLES / "thesis_calibrated.yaml").read_text())
    data["sections"] = [
        {"name": "frame_L", "group": "body", "side": "left", "length": "300 um",
         "width": "80 um", "air_gap": "4 um"},
        {"name": "beams_L", "group": "beams", "side": "left", "length": "200 um",
         "width": "3 um", "count": 8, "air_gap": "2.75 um", "h_scale": 0.9},
    ]  # fmt: skip
    data["links"] = [["frame_L", "beams_L"]]
    data["actuators"].update(left="beams_L", right="beams_L")
    if model:
        data["model"] = model
    return data


def test_conduction_readings_closed_form() -> None:
    half = build_network(agent_from_dict(_two_sections()))
    literal = build_network(agent_from_dict(_two_sections(conduction="eq7.8")))
    # two half-sections in series: (L/2)/(k N W H) each
    r_half = 150e-6 / (K_SI * 80e-6 * H) + 100e-6 / (K_SI * 8 * 3e-6 * H)
    assert -half.conductances[0, 1] == pytest.approx(1 / r_half, rel=1e-12)
    # eq. 7.8: k A_j / dx_j, contact area of the narrower member, centre-to-centre distance
    assert -literal.conductances[0, 1] == pytest.approx(K_SI * H * 8 * 3e-6 / 250e-6, rel=1e-12)


def test_heat_transfer_through_the_gap_cuts_4_5_percent() -> None:
    mult = build_network(agent_from_dict(_two_sections()))
    gap = build_network(agent_from_dict(_two_sections(heat_transfer="gap")))
    link = -mult.conductances[0, 1]
    area = 8 * 200e-6 * 3e-6

    def sub(dz: float) -> float:  # eq. 7.6-7.7 written out
        return K_AIR * (H / 3e-6 * (2 * dz / H + 1) + 1) * area / dz

    assert mult.conductances[1, 1] - link == pytest.approx(0.9 * sub(2.75e-6), rel=1e-12)
    assert gap.conductances[1, 1] - link == pytest.approx(sub(2.75e-6 / 0.9), rel=1e-12)
    # the finding: a 10 % cut of h through dz lowers the conductance by only 4.5 %
    assert sub(2.75e-6 / 0.9) / sub(2.75e-6) == pytest.approx(0.955, abs=0.001)


def test_absorptance_replaces_eq_7_4() -> None:
    data = _two_sections()
    base = build_network(agent_from_dict(data))
    data["material"]["absorptance"] = 0.7
    opaque = build_network(agent_from_dict(data))
    thin = (1 - 0.3) * -math.expm1(-1e5 * H)  # eq. 7.4 share, table 7.5
    np.testing.assert_allclose(base.powers, 0.4e6 * thin * np.array([300e-6 * 80e-6, 4.8e-9]))
    np.testing.assert_allclose(opaque.powers, base.powers * 0.7 / thin, rtol=1e-12)
    data["material"]["absorptance"] = 1.5
    with pytest.raises(ModelError, match=r"material\.absorptance: expected a value in"):
        agent_from_dict(data, "a.yaml")


def test_model_section_is_checked() -> None:
    with pytest.raises(ModelError, match=r"model\.conduction: expected one of"):
        agent_from_dict(_two_sections(conduction="literal"), "a.yaml")
    data = _two_sections()
    data["model"] = {"rotaton": "eq7.21"}
    with pytest.raises(ModelError, match="did you mean 'rotation'"):
        agent_from_dict(data, "a.yaml")
    assert agent_from_dict(_two_sections()).readings == Readings()


@pytest.mark.parametrize("conduction", ["half-sections", "eq7.8"])
def test_closed_form_steady_state_is_the_walkers(conduction: str) -> None:
    for path in ("thesis_calibrated.yaml", "default.yaml"):
        model = replace(load_agent(EXAMPLES / path), readings=Readings(conduction=conduction))
        agent = Agent(model)
        f = np.geomspace(200.0, 4000.0, 7)
        ref = sweep(agent, "frequency", f).side_velocities
        fast = periodic.side_velocities(
            agent.network, agent.walkers, agent.beam_indices, f, model.drive.duty
        )
        np.testing.assert_allclose(fast, ref, rtol=1e-9, atol=1e-15)


def test_eq_7_21_yaw_against_constant_torque() -> None:
    agent = Agent(load_agent(EXAMPLES / "thesis_calibrated.yaml"))
    model = agent.model
    m_s, m_k = friction_moment(model, agent.walkers)
    inertia = moment_of_inertia(agent.walkers, model.track)
    lever = (model.leg_length + 0.5 * model.shuttle_width) * math.cos(model.tilt_contracted)
    t = np.linspace(0.0, 1e-3, 41)
    below = np.full((t.size, 2), [0.99 * m_s / lever, 0.0])
    assert np.all(heading(model, agent.walkers, t, below) == 0.0)
    above = np.full((t.size, 2), [2.0 * m_s / lever, 0.0])
    # slips at once and accelerates at (tau - M_k) / I: psi = (tau - M_k) t^2 / (2 I)
    np.testing.assert_allclose(
        heading(model, agent.walkers, t, above), (2.0 * m_s - m_k) * t**2 / (2 * inertia),
        rtol=1e-6, atol=1e-12,
    )  # fmt: skip


def test_eq_7_21_default_agent_does_not_turn() -> None:
    # the drive torque stays two orders below the friction moment of the three contacts
    model = replace(
        load_agent(EXAMPLES / "thesis_calibrated.yaml"), readings=Readings(rotation="eq7.21")
    )
    agent = Agent(model).with_drive(frequency=1000.0)
    sim = agent.simulate(3e-3)
    assert np.max(np.abs(sim.torque)) < 0.02 * friction_moment(model, agent.walkers)[0]
    assert np.all(sim.pose[:, 2] == 0.0)
    assert agent.steady_velocity()[1] == 0.0


def test_simulate_reports_periodic_and_time_series_velocities(
    capsys: pytest.CaptureFixture[str],
) -> None:
    import json

    from premo.cli.main import main

    path = str(EXAMPLES / "thesis_calibrated.yaml")
    assert main(["agent", "simulate", path, "--frequency", "1 kHz", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ts, ss = out["time_series_average"], out["periodic_steady_state"]
    # issue 19: 15.7 um/s over 10 ms including the start-up, 14.73 um/s in steady state
    assert ts["forward_velocity"] == pytest.approx(15.7e-6, rel=0.01)
    assert ss["forward_velocity"] == pytest.approx(14.73e-6, rel=0.002)
    assert main(["agent", "simulate", path, "--frequency", "1 kHz", "--duration", "2 ms"]) == 0
    text = capsys.readouterr().out
    assert "time-series average" in text and "periodic steady state" in text
    assert main(["agent", "sweep", path, "--num", "2"]) == 0
    header = capsys.readouterr().out.splitlines()[0]
    assert "frequency swept" in header and "500 Hz" not in header
