"""The breakpoints of the JSBSim tables: malformed lists are refused, naming the entry."""

import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_breakpoints, load_table
from ptetc_fdm.errors import ConfigError

AEROSONDE = coefficient_file("aerosonde")


def test_aerosonde_breakpoints():
    bp = load_breakpoints(AEROSONDE)
    assert bp.alpha_rad[0] == -1.5708 and bp.alpha_rad[-1] == 1.5708 and 0.47 in bp.alpha_rad
    assert bp.J[0] == 0.0 and bp.J[-1] == 1.2
    assert load_breakpoints(coefficient_file()) is None          # Table 1: no tables


@pytest.mark.parametrize("old,new,field,reason", [
    ("0.375, 0.4, 0.425,", "0.375, 0.35, 0.425,", "tables.J.value[16]", "increase strictly"),
    ("0.375, 0.4, 0.425,", "0.375, .nan, 0.425,", "tables.J.value[16]", "finite"),
    ("0.375, 0.4, 0.425,", "0.375, x, 0.425,", "tables.J.value", "list of numbers"),
    ("value: [0, 0.025,", "value: [0.01, 0.025,", "tables.J.value[0]", "must be 0"),
    ("1.4, 1.5, 1.5708]", "1.4]", "tables.alpha_rad.value", "span"),
])
def test_malformed_breakpoints_refused(tmp_path, old, new, field, reason):
    text = AEROSONDE.read_text()
    assert old in text
    path = tmp_path / "coefficients.yaml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert any(e.field == field and reason in e.reason for e in info.value.errors), str(info.value)


def test_wrong_length_refused(tmp_path):
    text = AEROSONDE.read_text()
    start = text.index("  J:\n    value: [")
    end = text.index("]", start)
    path = tmp_path / "coefficients.yaml"
    path.write_text(text[:start] + "  J:\n    value: [0, 1" + text[end:])
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert any(e.field == "tables.J.value" and "breakpoints, got 2" in e.reason for e in info.value.errors)


def test_stall_without_tables_refused(tmp_path):
    text = AEROSONDE.read_text()
    path = tmp_path / "coefficients.yaml"
    path.write_text(text[:text.index("tables:")])
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert info.value.field == "tables"
