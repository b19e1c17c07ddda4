"""README figures of the micro-agents: the thesis-calibrated agent's behaviour, the thin-film
speed bound and the walker reduction."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from figures_common import _quiet, rb

#: the thesis-calibrated agent (the bundled default until issue 19): these blocks describe it
CALIBRATED = Path(__file__).resolve().parents[1] / "examples" / "agents" / "thesis_calibrated.yaml"


def agent_behaviour(full: bool = False) -> str:
    """Thesis section 7.5.5: what the thesis-calibrated agent does at the thesis drive."""
    from premo.microagent.agent import Agent, crossover_frequency, peak_frequency, sweep
    from premo.microagent.agentfile import load_agent

    agent = Agent(load_agent(CALIBRATED))
    peak = _quiet(lambda: peak_frequency(agent))
    cross = _quiet(lambda: crossover_frequency(agent))
    v_peak, _ = _quiet(lambda: agent.with_drive(frequency=peak).steady_velocity())
    v_base, _ = _quiet(lambda: agent.steady_velocity())
    duties = np.linspace(0.1, 0.9, 17)
    by_duty = _quiet(lambda: sweep(agent, "duty", duties)).forward_velocity
    best = duties[int(np.argmax(by_duty))]
    rows = [
        ["forward velocity vs frequency", f"band-pass, peak **{peak:.0f} Hz**", "peak ≈ 1100 Hz"],
        ["angular velocity crossover (Brent root)", f"**{cross:.0f} Hz**", "1202 Hz"],
        ["velocity vs duty", f"peaks at {100 * best:.0f} %, falls both sides", "same"],
        ["velocity vs irradiance", "rises; warns above `max_temperature`", "same"],
        ["symmetric design", "angular velocity exactly 0", "0"],
        ["backward motion", "never (both sides ≥ 0 at all frequencies)", "never"],
        [
            "peak forward speed",
            f"**{v_peak * 1e6:.1f} µm/s** ({v_base * 1e6:.1f} µm/s at "
            f"{agent.model.drive.frequency:.0f} Hz)",
            '"of the order of mm/s"',
        ],
    ]
    tolerance = [
        "1000-1250 Hz",
        "1100-1300 Hz",
        "peak in 40-60 %",
        "monotone, warning",
        "`== 0.0`",
        "all ≥ 0",
        "5-50 µm/s",
    ]
    head = ["behaviour", "premo (thesis-calibrated agent)", "thesis", "test tolerance"]
    body = [[*r, t] for r, t in zip(rows, tolerance, strict=True)]
    return rb.table(head, "llll", body)


def _agent_film() -> dict[str, float]:
    """The thin-film figures of eq. 7.4, table 7.5 constants of the thesis-calibrated agent."""
    from premo.microagent.agentfile import load_agent

    model = load_agent(CALIBRATED)
    mat, h = model.material, model.thickness
    kept = (1.0 - mat.reflectivity) * -math.expm1(-mat.absorption * h)
    rate = model.drive.irradiance * kept / (h * mat.density * mat.specific_heat)
    beam = model.section(model.actuator_left).length
    slope = beam * mat.thermal_expansion / math.sin(model.initial_angle)
    return {
        "kept": kept,
        "rate": rate,
        "slope": slope,
        "bound": model.drive.duty * rate * slope,
        "opaque": 1.0 / -math.expm1(-mat.absorption * h),
        "irradiance": model.drive.irradiance,
    }


def _agent_state() -> dict[str, float]:
    """The thesis-calibrated agent at its peak: speed, time constants, beam swing, lost share."""
    from premo.microagent.agent import Agent, peak_frequency
    from premo.microagent.agentfile import load_agent

    agent = Agent(load_agent(CALIBRATED))
    peak = _quiet(lambda: peak_frequency(agent))
    at = agent.with_drive(frequency=peak)
    v, _ = _quiet(at.steady_velocity)
    period, duty = 1.0 / peak, at.model.drive.duty
    start = at.network.periodic_starts(period, duty)[0]
    end = at.network.propagate(start, duty * period, 1.0)
    beams = list(at.beam_indices)
    swing = float(np.max(end[beams] - start[beams]))
    sim = _quiet(lambda: at.simulate(6 * period, start="periodic"))
    last = sim.times >= sim.times[-1] - period
    deflection = float(np.max(np.ptp(sim.deflections[last], axis=0)))
    fast = _quiet(lambda: agent.with_drive(irradiance=10 * agent.model.drive.irradiance))
    v_high, _ = _quiet(fast.steady_velocity)
    gaps = [sec.air_gap for sec in at.model.sections]
    tau = at.network.time_constants
    return {
        "peak": peak,
        "v": v,
        "tau_lo": float(np.min(tau)),
        "tau_hi": float(np.max(tau)),
        "gap_lo": min(gaps),
        "gap_hi": max(gaps),
        "swing": swing,
        "lost": 1.0 - (v / peak) / deflection,
        "v_high": v_high,
        "base": agent.model.drive.frequency,
    }


def agent_reduction(full: bool = False) -> str:
    """When the quasi-static walker agrees with the dynamic one (thesis-calibrated agent, 1 kHz)."""
    from dataclasses import replace

    from premo.microagent.agent import Agent
    from premo.microagent.agentfile import load_agent

    model = load_agent(CALIBRATED)
    agent = Agent(model).with_drive(frequency=1000.0)
    period = agent.walkers[0].mechanical_period()

    def mismatch(a: Any) -> float:
        qs = _quiet(lambda: a.side_velocities("quasi-static", cycles=2))[0]
        dyn = _quiet(lambda: a.side_velocities("dynamic", cycles=2))[0]
        return float(qs / dyn - 1.0)

    excess = model.dimple.static_friction - model.dimple.dynamic_friction
    sticky = replace(
        model,
        dimple=replace(model.dimple, static_friction=model.dimple.dynamic_friction + 0.05),
        foot=replace(model.foot, static_friction=model.foot.dynamic_friction + 0.05),
    )
    close, far = mismatch(agent), mismatch(Agent(sticky).with_drive(frequency=1000.0))
    return rb.wrap(
        f"  The reduction holds when the slip oscillation (`2π sqrt(m/k)` ≈ {period * 1e6:.0f} "
        "µs here) is much shorter than a laser phase, and when `μs − μd` is small next to the "
        f"step. At 1 kHz with `μs − μd = {excess:.2f}` (the default) the two models agree to "
        f"about {100 * abs(close):.0f} %. With `μs − μd = 0.05` each dynamic slip overshoots "
        f"and sticks again, and the reduction comes out about {100 * far:.0f} % too "
        f"{'fast' if far > 0 else 'slow'}. Both cases are pinned in the tests.",
        92,
        "  ",
    )


#: random geometries of the search (gold-free variants of the thesis-calibrated agent)
SEARCH_SIZE = 150


def _agent_search() -> dict[str, float]:
    """The fastest of :data:`SEARCH_SIZE` random gold-free geometries (seeded), over the
    ranges of the speed-bound property test, and the fastest with its peak in 1.1-1.2 kHz."""
    from dataclasses import replace

    from premo.microagent.agent import Agent, sweep
    from premo.microagent.agentfile import load_agent

    rng = np.random.default_rng(0)
    base = load_agent(CALIBRATED).symmetric()
    freqs = np.geomspace(200.0, 5000.0, 25)
    best, best_f, held = 0.0, 0.0, 0.0
    for _ in range(SEARCH_SIZE):
        gap, count = rng.uniform(0.3, 15.0), int(rng.integers(1, 41))
        width, frame, h_right = (
            rng.uniform(1.5e-6, 10e-6),
            rng.uniform(20e-6, 300e-6),
            rng.uniform(0.5, 1.0),
        )
        adhesion, mu = rng.uniform(0.0, 5e-6), rng.uniform(0.1, 0.6)
        sections = []
        for sec in base.sections:
            kw: dict[str, Any] = {"air_gap": sec.air_gap * gap}
            if sec.group == "beams":
                kw.update(count=count, width=width, h_scale=h_right if sec.side == "right" else 1.0)
            elif sec.group == "body":
                kw["width"] = frame
            sections.append(replace(sec, **kw))
        model = replace(
            base,
            sections=tuple(sections),
            dimple=replace(
                base.dimple, static_friction=mu + 0.01, dynamic_friction=mu, adhesion=2 * adhesion
            ),
            foot=replace(
                base.foot, static_friction=mu + 0.01, dynamic_friction=mu, adhesion=adhesion
            ),
        )
        v = _quiet(lambda m=model: sweep(Agent(m), "frequency", freqs)).forward_velocity
        k = int(np.argmax(v))
        if v[k] > best:
            best, best_f = float(v[k]), float(freqs[k])
        if 0 < k < len(freqs) - 1 and 1050.0 <= freqs[k] <= 1250.0:
            held = max(held, float(v[k]))
    return {"best": best, "best_f": best_f, "held": held}


#: the three facts behind the speed bound (the slope is filled in)
_FACTS = (
    "  The speed bound follows from three facts:\n"
    "  1. The network is linear, with `−C⁻¹G` a Metzler matrix that loses heat to the\n"
    "     substrate. In a gold-free agent every section absorbs at the same rate `r`. So\n"
    "     every section's impulse response starts at `r` and never rises, and a beam swings\n"
    "     by at most `r t_on` per pulse. Gold only lowers the input. For the coated default\n"
    "     agent the bound is checked numerically.\n"
    "  2. The chevron deflection is concave in the rise, with a slope of at most\n"
    "     `L α_e / sin θ0` ≈ {slope:.3f} µm/K.\n"
    "  3. A stick-slip step is never longer than the deflection swing.\n"
)


def agent_speed(full: bool = False) -> str:
    """The thin-film speed bound and where the thesis-calibrated agent stands (thesis 7.5.3)."""
    film, state = _agent_film(), _agent_state()
    g = film["irradiance"] * 1e-6
    first = (
        "The thesis's own photo-thermal model is the thin-film one. Eq. 7.4 sets "
        "`Q_L = (G − G_ref)(1 − e^{−αH}) / H`, the power absorbed within the film thickness "
        "`H` and averaged over it. The light that reaches the bottom face leaves the film. The "
        '"95 % within 30 µm" figure of section 7.5.3 describes a thick silicon sample. It only '
        "supports the claim that the temperature is uniform through the thickness. It does "
        "not say that the film absorbs all the non-reflected light. premo follows eq. 7.4 "
        "by default; the opt-in `material.absorptance` (a departure from eq. 7.4, see "
        "`docs/guide-agent-readings.md`) replaces `(1−R)(1−e^{−αH})` for an opaque film or a "
        "reflective substrate. With table 7.5 (`H` = 1.5 µm, `α` = 1e5 /m, `R` = 0.3) "
        f"the film keeps `(1−R)(1−e^{{−αH}})` ≈ {100 * film['kept']:.1f} % of the irradiance. "
        f"Silicon then heats by at most `r` ≈ {film['rate'] * 1e-3:.0f} K/ms at {g:g} W/mm²."
    )
    bound = (
        f"Together these give `v ≤ D r L α_e / sin θ0` ≈ **{film['bound'] * 1e3:.2f} mm/s** at "
        "50 % duty, at any frequency. The bound holds for every beam count, width, air gap, "
        "mass, friction and adhesion, because none of them appears in it. Only table 7.5 "
        "constants do. Reaching the bound would also need zero substrate loss. In the "
        "periodic steady state, a single RC node swings by at most half of `r t_on`. "
        "`tests/microagent/test_speed_bound.py` checks the bound in two ways: on the default "
        "agent, from the thesis's table 7.5 values, and as a hypothesis property over random "
        "gold-free geometries."
    )
    if full:
        found = _agent_search()
        best, best_f = f"{found['best'] * 1e3:.2f}", f"{found['best_f']:.0f}"
        held = f"{found['held'] * 1e3:.2f}"
    else:  # the search takes a minute: checked only when written
        best, best_f, held = rb.timing("-"), rb.timing("-"), rb.timing("-")
    default = (
        f"A random search over {SEARCH_SIZE} gold-free geometries (seeded, over the ranges of "
        f"the property test) reached {best} mm/s at best, at {best_f} Hz. With the peak held "
        f"near 1.1-1.2 kHz, the best was {held} mm/s. "
        f"The thesis-calibrated agent walks at {state['v'] * 1e6:.1f} µm/s. Its short thermal time "
        f"constants ({state['tau_lo'] * 1e3:.2f}-{state['tau_hi'] * 1e3:.2f} ms, from the "
        f"{state['gap_lo'] * 1e6:.3g}-{state['gap_hi'] * 1e6:.3g} µm air gaps) set the "
        f"{state['peak'] * 1e-3:.1f} kHz peak. They also keep the beam swing near "
        f"{state['swing']:.1f} K, and friction and adhesion take about "
        f"{100 * state['lost']:.0f} % of the deflection swing."
    )
    close = (
        'So with eq. 7.4 and table 7.5, no geometry reaches the thesis\'s "mm/s" near 1 kHz. '
        f"The velocity rises with irradiance ({state['v_high'] * 1e3:.2f} mm/s at {10 * g:g} "
        f"W/mm² and {state['base']:.0f} Hz for the thesis-calibrated agent), so mm/s would "
        "need more than 10× the thesis irradiance, or constants other than those of table 7.5. An "
        "absorption model that took all "
        f"non-reflected light as heat would raise `r` by {film['opaque']:.1f}×: that is "
        "`material.absorptance: 0.7`, a departure from eq. 7.4, whose own bound is "
        f"{film['bound'] * film['opaque'] * 1e3:.1f} mm/s (the same test checks it). The thesis "
        'anticipates "forward velocities in the order of mm/sec" (section 7.8) and "speeds in '
        'excess of a few mm/second" (section 2.2). Its figures carry no numbers and its '
        "experiments report no measured speed, so both claims contradict its own model."
    )
    head = rb.wrap("- **Speed.** " + first, 92, "  ")
    facts = _FACTS.format(slope=film["slope"] * 1e6)
    parts = [head, facts, rb.wrap("  " + bound, 92, "  "), rb.wrap("  " + default, 92, "  ")]
    parts.append(rb.wrap("  " + close, 92, "  "))
    return "\n".join(parts)
