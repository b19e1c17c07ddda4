"""Shared fixtures of the micro-agent tests: the default agent, computed once."""

from __future__ import annotations

from typing import Any

import pytest
import refdata

from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent


@pytest.fixture(scope="session")
def thesis_cases() -> dict[str, Any]:
    """The ``microagent`` block of the thesis reference values (``tests/data``)."""
    return refdata.thesis_cases("microagent")


@pytest.fixture(scope="session")
def default_agent() -> Agent:
    """The bundled default (asymmetric) agent."""
    return Agent(load_agent())


@pytest.fixture(scope="session")
def symmetric_agent() -> Agent:
    """The bundled default agent in its symmetric variant."""
    return Agent(load_agent().symmetric())
