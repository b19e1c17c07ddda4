"""Shared fixtures of the micro-agent tests: the default agent, computed once."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent

SHARED = Path(__file__).resolve().parents[2] / ".." / "shared"


@pytest.fixture(scope="session")
def thesis_cases() -> dict[str, Any]:
    """The ``microagent`` block of the shared thesis reference file (skip when absent)."""
    path = SHARED / "reference" / "thesis_cases.yaml"
    if not path.exists():
        pytest.skip("shared/reference/thesis_cases.yaml not available")
    return dict(yaml.safe_load(path.read_text())["microagent"])


@pytest.fixture(scope="session")
def default_agent() -> Agent:
    """The bundled default (asymmetric) agent."""
    return Agent(load_agent())


@pytest.fixture(scope="session")
def symmetric_agent() -> Agent:
    """The bundled default agent in its symmetric variant."""
    return Agent(load_agent().symmetric())
