"""Mobility analysis of laser-driven thermal micro-agents (thesis chapter 7.4-7.5, app. B).

Independent of :mod:`premo.interval` and :mod:`premo.kinematics`. Modules, one per object:

* :mod:`~premo.microagent.optics`: Beer-Lambert absorption, volumetric heat, Biot check;
* :mod:`~premo.microagent.thermal`: RC network, exact pulsed solution, periodic steady state;
* :mod:`~premo.microagent.chevron`: actuator angle, deflection, stiffness, force;
* :mod:`~premo.microagent.contact`: Coulomb stick-slip with located events;
* :mod:`~premo.microagent.walker`: one side of the agent, dynamic and quasi-static;
* :mod:`~premo.microagent.agentfile`: the YAML agent format and the bundled default;
* :mod:`~premo.microagent.assembly`: the agent's RC network and walkers from its file;
* :mod:`~premo.microagent.agent`: the whole agent: simulate, sweep, peak, crossover, paths;
* :mod:`~premo.microagent.results`: simulations, sweeps and paths, and their JSON form;
* :mod:`~premo.microagent.fit`: first-order time constant from deflection vs on-time.
"""

from premo.microagent.agent import (
    Agent,
    Simulation,
    Sweep,
    TemperatureLimitWarning,
    crossover_frequency,
    peak_frequency,
    sweep,
    trajectories,
)
from premo.microagent.agentfile import AgentModel, Drive, agent_from_dict, load_agent

__all__ = [
    "Agent",
    "AgentModel",
    "Drive",
    "Simulation",
    "Sweep",
    "TemperatureLimitWarning",
    "agent_from_dict",
    "crossover_frequency",
    "load_agent",
    "peak_frequency",
    "sweep",
    "trajectories",
]
