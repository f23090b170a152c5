"""Loading a spec with ``--var`` overrides: a value replaces the declared one (read as YAML), a name the spec does not
declare is refused at its ``vars:``, and a bad value is reported where the variable is declared."""

from __future__ import annotations

import pytest

from tactree.errors import SpecError, TactreeError
from tactree.trees.loader import load_spec, parse_var

SPEC = """\
tactree: 1
vars:
  speed: 0.1
  arm: left
tree:
  skill: move_to
  arm: ${arm}
  xyz: [0.4, 0.1, 0.2]
  speed: ${speed}
"""


def params(spec) -> dict:
    """The tree's params as plain values."""
    return {k: v.value for k, v in spec.tree.params.value.items()}


def test_an_override_replaces_the_declared_value_read_as_yaml(write_spec) -> None:
    path = write_spec(SPEC)
    assert params(load_spec(path))["speed"] == 0.1
    loaded = load_spec(path, overrides={"speed": "0.3", "arm": "right"})
    assert params(loaded)["speed"] == 0.3 and params(loaded)["arm"] == "right"


def test_a_name_the_spec_does_not_declare_is_refused_at_its_vars(write_spec) -> None:
    path = write_spec(SPEC)
    with pytest.raises(SpecError) as caught:
        load_spec(path, overrides={"sped": "0.3"})
    (diag,) = caught.value.diagnostics
    assert diag.format().startswith(f"{path}:3:10: error: vars: --var sped: the spec declares no variable `sped`")
    assert "speed" in diag.format()  # the hint


def test_a_bad_value_is_reported_where_the_variable_is_declared(write_spec) -> None:
    path = write_spec(SPEC)
    with pytest.raises(SpecError, match=r"spec\.yaml:3:10: error: tree\.speed: "):
        load_spec(path, overrides={"speed": "fast"})


def test_a_var_option_needs_its_equals_sign() -> None:
    assert parse_var("k_max=3") == ("k_max", "3")
    assert parse_var("note=a=b") == ("note", "a=b")
    with pytest.raises(TactreeError, match="--var takes NAME=VALUE, not `k_max`"):
        parse_var("k_max")
