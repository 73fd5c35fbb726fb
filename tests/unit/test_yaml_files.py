"""Input loading: overrides, leaf-name resolution and error messages that name file and field."""

from __future__ import annotations

import pytest
from pydantic import Field

from bogie_cli.config.base import StrictModel, quantity
from bogie_cli.errors import InputError
from bogie_cli.io.yaml_files import apply_overrides, load_yaml, parse_override, validate_model


class _Spring(StrictModel):
    stiffness: float = quantity(1.0e6, units="N/m", gt=0, description="Stiffness")
    damping: float = quantity(1.0e3, units="N s/m", ge=0, description="Damping")


class _Vehicle(StrictModel):
    mass: float = quantity(..., units="kg", gt=0, description="Mass")
    primary: _Spring = _Spring()
    name: str = Field("x")


def test_parse_override_reads_yaml_scalars():
    assert parse_override("a.b=2.5e3") == ("a.b", 2500.0)
    assert parse_override("flag=true") == ("flag", True)
    assert parse_override("name=abc") == ("name", "abc")
    with pytest.raises(InputError):
        parse_override("no_equals_sign")


def test_apply_overrides_deep_copy_and_leaf_names():
    document = {"vehicle": {"primary": {"stiffness": 1.0, "damping": 2.0}, "mass": 3.0}}
    result = apply_overrides(document, {"vehicle.primary.damping": 5.0, "mass": 7.0})
    assert result["vehicle"]["primary"]["damping"] == 5.0
    assert result["vehicle"]["mass"] == 7.0
    assert document["vehicle"]["primary"]["damping"] == 2.0  # the original is untouched


def test_ambiguous_leaf_name_is_an_error():
    document = {"a": {"damping": 1.0}, "b": {"damping": 2.0}}
    with pytest.raises(InputError, match="ambiguous"):
        apply_overrides(document, {"damping": 3.0}, file="s.yaml")


def test_unknown_key_and_negative_mass_name_the_field(tmp_path):
    with pytest.raises(InputError) as info:
        validate_model(_Vehicle, {"mass": 1.0, "primry": {}}, file=tmp_path / "v.yaml")
    assert "primry" in str(info.value) and "v.yaml" in str(info.value)
    with pytest.raises(InputError) as info:
        validate_model(_Vehicle, {"mass": -1.0}, file="v.yaml", prefix="vehicle")
    assert info.value.field == "vehicle.mass"
    assert "greater than 0" in str(info.value)


def test_load_yaml_errors(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_yaml(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [1, 2\n")
    with pytest.raises(InputError, match="not valid YAML"):
        load_yaml(bad)
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    with pytest.raises(InputError, match="empty"):
        load_yaml(empty)
    listing = tmp_path / "list.yaml"
    listing.write_text("- 1\n- 2\n")
    with pytest.raises(InputError, match="mapping"):
        load_yaml(listing)
