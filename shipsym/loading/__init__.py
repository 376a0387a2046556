"""Scenario and study files → a frozen `Scenario`: force models built from the registry, waves, the forcing,
the solver's settings, edits by YAML path and scenarios made from scenarios."""
