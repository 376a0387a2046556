"""Scenario records: the frozen, SI-valued `Scenario` and its parts, units, the typed YAML node, guarded YAML
reading, edits of parsed mappings, prescribed motions and input signals (what the loader in `loading/` fills)."""
