"""The strict YAML reader shared by model and agent files (premo.yamlfile)."""

from __future__ import annotations

import string
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.errors import ModelError
from premo.microagent.agentfile import KEYS
from premo.yamlfile import MAX_DEPTH, check_keys, parse_yaml, read_text, read_yaml, unknown_key


def _error(text: str) -> str:
    with pytest.raises(ModelError) as info:
        parse_yaml(text, "f.yaml")
    return str(info.value)


# -- keys -------------------------------------------------------------------------------


def test_unknown_key_suggests_the_closest() -> None:
    sections = KEYS["sections[]"]
    assert unknown_key("h_scal", sections) == "unknown key 'h_scal' (did you mean 'h_scale'?)"
    assert unknown_key("Width", sections) == "unknown key 'Width' (did you mean 'width'?)"
    assert unknown_key("airgap", sections) == "unknown key 'airgap' (did you mean 'air_gap'?)"
    assert unknown_key("gold", sections) == "unknown key 'gold' (did you mean 'gold_fraction'?)"
    assert unknown_key("spac", ("spacing_left", "spacing_right")) == (
        "unknown key 'spac' (did you mean 'spacing_left' or 'spacing_right'?)"
    )
    assert unknown_key("zzz", ("a", "b")) == "unknown key 'zzz' (known keys: a, b)"
    assert unknown_key("x", ()) == "unknown key 'x' (this mapping takes no keys)"


def _typos(key: str) -> set[str]:
    """Every spelling one keystroke away: a character dropped, doubled or replaced."""
    out: set[str] = set()
    for i in range(len(key)):
        out.add(key[:i] + key[i + 1 :])
        out.add(key[:i] + key[i] + key[i:])
        out.update(key[:i] + c + key[i + 1 :] for c in string.ascii_lowercase + "_")
    return out


@pytest.mark.parametrize("where", sorted(KEYS))
def test_every_single_typo_of_an_agent_key_is_traced_back(where: str) -> None:
    group = KEYS[where]
    checked = 0
    for key in (k for k in group if len(k) >= 4):
        for typo in _typos(key) - set(group):
            assert unknown_key(typo, group) == f"unknown key {typo!r} (did you mean {key!r}?)"
            checked += 1
    assert checked > 0


def test_check_keys_names_the_field() -> None:
    check_keys({"a": 1, "b": 2}, ("a", "b", "c"), "f.yaml", "top")
    with pytest.raises(ModelError, match=r"^f\.yaml: top\.bb: unknown key 'bb' \(did you mean"):
        check_keys({"a": 1, "bb": 2}, ("a", "b"), "f.yaml", "top")
    with pytest.raises(ModelError, match=r"^f\.yaml: nmae: unknown key 'nmae'"):
        check_keys({"nmae": 1}, ("name",), "f.yaml", "")
    with pytest.raises(ModelError, match=r"^f\.yaml: \(top level\): string keys \(got key 1\)"):
        check_keys({1: 1}, ("name",), "f.yaml", "")


# -- YAML -------------------------------------------------------------------------------


def test_duplicate_keys_name_their_path_and_lines() -> None:
    text = "laser:\n  duty: 0.5\n  period: 2 ms\n  duty: 0.6\n"
    assert _error(text) == (
        "f.yaml: line 4, column 3: expected well-formed YAML "
        "(duplicate key 'laser.duty', first given at line 2)"
    )
    nested = "sections:\n  - {name: a}\n  - {name: b, gap: 1, gap: 2}\n"
    assert "duplicate key 'sections[1].gap'" in _error(nested)
    assert "duplicate key 'a'" in _error("a: 1\nb: 2\na: 3\n")


def test_merge_keys_may_be_overridden() -> None:
    text = "base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  y: 3\n"
    assert parse_yaml(text, "f.yaml") == {"base": {"x": 1, "y": 2}, "other": {"x": 1, "y": 3}}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: [1, 2\n", r"^f\.yaml: line 2, column 1: expected well-formed YAML \(expected ','"),
        ("a: 1\n\tb: 2\n", r"^f\.yaml: line 2, column 1: expected well-formed YAML \(found"),
        ("a: 1\nb: x\x01y\n", r"^f\.yaml: line 2, column 5: .*character #x0001 is not allowed"),
        ("a: 2001-13-01\n", r"^f\.yaml: line 1, column 4: .*'2001-13-01' is not a valid timestamp"),
        ("a: !!float abc\n", r"^f\.yaml: line 1, column 4: .*'abc' is not a valid float"),
        ("a: !!python/object:os.system x\n", r"^f\.yaml: line 1, column 4: expected well-formed"),
        ("[" * 2000, rf"^f\.yaml: .*nested deeper than {MAX_DEPTH} levels"),
        ("[" * (MAX_DEPTH + 5) + "]" * (MAX_DEPTH + 5), r"^f\.yaml: line 1, column \d+: .*deeper"),
    ],
)
def test_yaml_errors_give_line_and_column(text: str, message: str) -> None:
    assert "\n" not in _error(text)
    with pytest.raises(ModelError, match=message):
        parse_yaml(text, "f.yaml")


@settings(max_examples=300, deadline=None)
@given(
    st.text(alphabet=st.sampled_from(list("ab:-[]{},&*!|>'\"#%@ \n\t\x01\x7f0.5é")), max_size=60)
)
def test_any_text_parses_or_fails_on_one_line(text: str) -> None:
    try:
        parse_yaml(text, "f.yaml")
    except ModelError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("f.yaml: ")


# -- files ------------------------------------------------------------------------------


def test_file_errors(tmp_path: Path) -> None:
    def error(path: Path) -> str:
        with pytest.raises(ModelError) as info:
            read_yaml(path, "agent file")
        return str(info.value)

    assert error(tmp_path / "nope.yaml").endswith(
        "nope.yaml: (file): expected an existing agent file (not found)"
    )
    assert error(tmp_path).endswith(": (file): expected an agent file, not a directory")
    png = tmp_path / "a.yaml"
    png.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00")
    assert error(png).endswith(
        "a.yaml: (file): expected an agent file in UTF-8 text, not binary data "
        "(a NUL byte at offset 8)"
    )
    latin = tmp_path / "b.yaml"
    latin.write_bytes("name: Müller\n".encode("latin-1"))
    assert error(latin).endswith(
        "b.yaml: (file): expected an agent file in UTF-8 text "
        "(the byte 0xfc at offset 7 is not UTF-8)"
    )
    good = tmp_path / "c.yaml"
    good.write_text("name: Müller\n", encoding="utf-8")
    assert read_yaml(good, "agent file") == {"name": "Müller"}
    assert read_text(good, "c", "model file") == "name: Müller\n"


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=80))
def test_any_bytes_read_or_fail_on_one_line(
    tmp_path_factory: pytest.TempPathFactory, data: bytes
) -> None:
    path = tmp_path_factory.mktemp("bytes") / "x.yaml"
    path.write_bytes(data)
    try:
        read_yaml(path, "model file", source="x.yaml")
    except ModelError as exc:
        assert "\n" not in str(exc) and str(exc).startswith("x.yaml: ")
