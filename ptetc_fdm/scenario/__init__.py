"""Scenario files: the schema, time expressions for references and bands, topologies, open-loop inputs."""
