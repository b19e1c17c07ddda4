"""Agent files: the bundled default, its example copy, validation errors naming the field."""

from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
import yaml

from premo.errors import ModelError
from premo.microagent.agentfile import agent_from_dict, load_agent

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "agents" / "default.yaml"
BUNDLED = REPO / "premo" / "data" / "agents" / "default.yaml"


def _raw() -> dict[str, Any]:
    return dict(yaml.safe_load(BUNDLED.read_text()))


def test_example_copy_loads_identically() -> None:
    bundled = load_agent()
    example = load_agent(EXAMPLE)
    assert replace(example, source=bundled.source) == bundled


def test_default_uses_thesis_constants(thesis_cases: dict) -> None:
    c = {k: float(v) for k, v in thesis_cases["constants"].items() if k != "note"}
    m = load_agent()
    assert m.thickness == pytest.approx(c["thickness_m"])
    assert m.ambient == pytest.approx(c["ambient_K"])
    assert m.material.youngs_modulus == pytest.approx(c["youngs_modulus_polysi_Pa"])
    assert m.material.specific_heat == pytest.approx(c["si_specific_heat_J_per_kgK"])
    assert m.material.air_conductivity == pytest.approx(c["air_conductivity_W_per_mK"])
    assert m.material.conductivity == pytest.approx(c["si_conductivity_W_per_mK"])
    assert m.material.reflectivity == pytest.approx(c["si_reflectivity"])
    assert m.material.absorption == pytest.approx(c["si_absorption_per_m"])
    assert m.material.thermal_expansion == pytest.approx(c["si_thermal_expansion_per_K"])
    assert m.material.density == pytest.approx(c["si_density_kg_per_m3"])
    assert m.tilt_rest == pytest.approx(c["surface_inclination_rad"])
    assert m.initial_angle == pytest.approx(c["initial_bending_angle_rad"])
    assert m.section(m.actuator_left).length == pytest.approx(c["beam_length_m"])
    drive = thesis_cases["reported_behaviour"]["base_drive"]
    assert m.drive.period == pytest.approx(float(drive["period_ms"]) * 1e-3)
    assert m.drive.duty == pytest.approx(float(drive["duty"]))
    assert m.drive.irradiance == pytest.approx(float(drive["irradiance_W_per_mm2"]) * 1e6)


def test_thesis_calibrated_is_the_thesis_asymmetric_design() -> None:
    # the default before issue 19, kept as examples/agents/thesis_calibrated.yaml
    m = load_agent(REPO / "examples" / "agents" / "thesis_calibrated.yaml")
    assert m.section("beams_R").h_scale == pytest.approx(0.9)
    assert m.section("frame_R").gold_fraction > 0
    sym = m.symmetric()
    assert all(s.h_scale == 1.0 and s.gold_fraction == 0.0 for s in sym.sections)
    for group in ("body", "beams", "foot"):
        gaps = {s.air_gap for s in sym.sections if s.group == group and s.side != "center"}
        assert len(gaps) == 1


def test_symmetric_default_mirrors_the_left_side() -> None:
    # the default's actuators differ in beams: --symmetric gives the right side the left's
    sym = load_agent().symmetric()
    left, right = sym.section("beams_L"), sym.section("beams_R")
    assert (left.count, left.width, left.air_gap) == (right.count, right.width, right.air_gap)
    assert sym.mirror_pairs() is not None


def _mutated(path: tuple[Any, ...], value: Any, delete: bool = False) -> dict[str, Any]:
    data = copy.deepcopy(_raw())
    node = data
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@pytest.mark.parametrize(
    ("path", "value", "delete", "message"),
    [
        (("thickness",), None, True, r"f\.yaml: thickness: missing required field"),
        (
            ("thickness",),
            1.5,
            False,
            r"thickness: expected a quantity with units of \[length\] "
            r"stated explicitly, e.g. '1 m'; got the bare number 1.5",
        ),
        (
            ("laser", "period"),
            "2 kg",
            False,
            r"laser\.period: expected a quantity with units of "
            r"\[time\]",
        ),
        (("laser", "duty"), 1.5, False, r"laser\.duty: expected a value in \[1e-06, 0.999999\]"),
        (
            ("laser", "frequency"),
            "500 Hz",
            False,
            r"laser: expected exactly one of 'frequency' "
            r"and 'period'",
        ),
        (
            ("sections", 2, "air_gap"),
            "-1 um",
            False,
            r"sections\[2\]\.air_gap: expected a "
            r"positive value",
        ),
        (
            ("sections", 0, "group"),
            "wing",
            False,
            r"sections\[0\]\.group: expected one of body, "
            r"beams, foot, got 'wing'",
        ),
        (("sections", 1, "count"), 0, False, r"sections\[1\]\.count: expected a positive integer"),
        (("links", 0), ["frame_L", "nowhere"], False, r"links\[0\]: unknown section 'nowhere'"),
        (
            ("actuators", "left"),
            "frame_L",
            False,
            r"actuators\.left: section 'frame_L' must be "
            r"in group 'beams'",
        ),
        (
            ("contacts", "foot", "dynamic_friction"),
            0.5,
            False,
            r"contacts\.foot\.dynamic_friction: expected a value in \[0.0, 0.31\]",
        ),
        (
            ("material", "reflectivity"),
            "0.3 m",
            False,
            r"material\.reflectivity: expected a "
            r"dimensionless number, e.g. 0.5; got .0.3 m.",
        ),
    ],
)
def test_validation_errors(path: tuple[Any, ...], value: Any, delete: bool, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        agent_from_dict(_mutated(path, value, delete), "f.yaml")


def test_unreadable_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(
        ModelError, match=r"nope\.yaml: \(file\): expected an existing agent file \(not found\)"
    ):
        load_agent(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(
        ModelError, match=r"bad\.yaml: line 2, column 1: expected well-formed YAML \(expected ','"
    ) as info:
        load_agent(bad)
    assert "\n" not in str(info.value)
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    with pytest.raises(ModelError, match=r"binary\.yaml: \(file\): .*UTF-8 text, not binary"):
        load_agent(binary)
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(BUNDLED.read_text().replace("robust-3dof", "th\u00e8se").encode("latin-1"))
    with pytest.raises(ModelError, match=r"latin\.yaml: \(file\): .*is not UTF-8"):
        load_agent(latin)
    top = tmp_path / "list.yaml"
    top.write_text("- 1\n")
    with pytest.raises(ModelError, match=r"\(top level\): expected a mapping"):
        load_agent(top)


@pytest.mark.parametrize(
    ("path", "typo", "message"),
    [
        (
            ("sections", 3),
            "h_scal",
            r"sections\[3\]\.h_scal: unknown key 'h_scal' \(did you mean 'h_scale'\?\)",
        ),
        (
            ("sections", 1),
            "gold",
            r"sections\[1\]\.gold: unknown key 'gold' \(did you mean 'gold_fraction'\?\)",
        ),
        ((), "max_temprature", r"f\.yaml: max_temprature: unknown key .*'max_temperature'"),
        (("material",), "densty", r"material\.densty: .*did you mean 'density'"),
        (("contacts", "foot"), "adhesio", r"contacts\.foot\.adhesio: .*did you mean 'adhesion'"),
        (("contacts",), "tilt_contract", r"contacts\.tilt_contract: .*'tilt_contracted'"),
        (("laser",), "Duty", r"laser\.Duty: unknown key 'Duty' \(did you mean 'duty'\?\)"),
        (("body",), "colour", r"body\.colour: unknown key 'colour' \(known keys: track, "),
    ],
)
def test_misspelled_keys_are_errors(path: tuple[Any, ...], typo: str, message: str) -> None:
    # optional keys above (h_scale, gold_fraction, max_temperature, adhesion, tilt_contracted)
    # were ignored when misspelled, and their defaults used without a word
    data = copy.deepcopy(_raw())
    node = data
    for key in path:
        node = node[key]
    node[typo] = node.pop(typo.lower(), "1")
    with pytest.raises(ModelError, match=message):
        agent_from_dict(data, "f.yaml")


def test_misspelled_air_link_key() -> None:
    data = _raw()
    data["air_links"] = [{"between": ["beams_L", "frame_L"], "gap": "2 um", "facing": "1 um"}]
    with pytest.raises(ModelError, match=r"air_links\[0\]\.facing: .*'facing_length'"):
        agent_from_dict(data, "f.yaml")


def test_duplicate_key_in_an_agent_file(tmp_path: Path) -> None:
    text = BUNDLED.read_text()
    lines = text.splitlines()
    first = lines.index("  duty: 0.5") + 1
    path = tmp_path / "dup.yaml"
    path.write_text(text.replace("  duty: 0.5\n", "  duty: 0.5\n  duty: 0.6\n"))
    with pytest.raises(
        ModelError,
        match=rf"^{path}: line {first + 1}, column 3: expected well-formed YAML "
        rf"\(duplicate key 'laser\.duty', first given at line {first}\)$",
    ):
        load_agent(path)


def test_air_links() -> None:
    from premo.microagent.agent import build_network

    data = _raw()
    base = build_network(agent_from_dict(copy.deepcopy(data), "f.yaml"))
    data["air_links"] = [
        {"between": ["beams_L", "frame_L"], "gap": "2 um", "facing_length": "200 um"}
    ]
    model = agent_from_dict(copy.deepcopy(data), "f.yaml")
    added = build_network(model).conductances - base.conductances
    g = 0.026 * 200e-6 * 1.5e-6 / 2e-6
    i, j = model.index("beams_L"), model.index("frame_L")
    assert added[i, j] == pytest.approx(-g) and added[i, i] == pytest.approx(g)
    assert abs(added).sum() == pytest.approx(4 * g)
    # a one-sided air link breaks the mirror symmetry, a mirrored pair keeps it
    assert model.symmetric().mirror_pairs() is None
    data["air_links"].append(
        {"between": ["beams_R", "frame_R"], "gap": "2 um", "facing_length": "200 um"}
    )
    assert agent_from_dict(data, "f.yaml").symmetric().mirror_pairs() is not None
    data["air_links"] = [{"between": ["beams_L", "wing"], "gap": "2 um", "facing_length": "1 um"}]
    with pytest.raises(
        ModelError,
        match=r"air_links\[0\]\.between: expected two different "
        r"known sections",
    ):
        agent_from_dict(data, "f.yaml")
