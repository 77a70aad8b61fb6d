"""The scenario reference and JSON Schema are generated from the models and committed fresh."""

import json

from ptetc_fdm.scenario import reference, schema


def test_committed_reference_is_what_the_generator_writes(tmp_path):
    written = reference.write(tmp_path)
    for path in written:
        committed = reference.ROOT / "docs" / path.name
        assert committed.read_text() == path.read_text(), (
            f"docs/{path.name} is stale: run python -m ptetc_fdm.scenario.reference")


def test_reference_covers_every_field_with_a_meaning():
    text = reference.markdown()
    models = [schema.Scenario] + [m for m in vars(schema).values()
                                  if isinstance(m, type) and issubclass(m, schema._Strict)]
    for model in models:
        for name, field in model.model_fields.items():
            if field.exclude:                       # Scenario.source: set by the loader
                continue
            assert field.description, f"{model.__name__}.{name} has no description"
            assert f"| `{name}` |" in text, name
    assert "controller: {}" in text                  # the minimal scenario is shown


def test_json_schema_is_valid_json_schema_of_the_scenario():
    js = reference.json_schema()
    assert js["$schema"].endswith("2020-12/schema")
    assert js["required"] == ["name", "dt_s", "duration_s", "uavs"]
    assert js["additionalProperties"] is False
    assert "source" not in js["properties"]
    json.dumps(js, allow_nan=False)
