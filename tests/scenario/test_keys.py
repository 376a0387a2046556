"""Declared key tables: every key a reader reads is declared, read as declared, and documented."""
from pathlib import Path

import pytest

from shipsym.errors import ScenarioError
from shipsym.forces.registry import REGISTRY
from shipsym.loading.scenario_file import VESSEL_KEYS, load_scenario
from shipsym.scenario.keys import Key, UndeclaredKey, render_markdown, render_text, table
from shipsym.scenario.schema import Node

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


def _toy() -> Node:
    t = table("toy", length=Key("a length", "length", positive=True),
              count=Key("a count", "integer", required=False, default=3, why_default="three is enough"))
    return Node({"length": "2 m", "count": 4}, "toy", Path("."), schema=t)


@pytest.mark.parametrize("kind", sorted(REGISTRY))
def test_every_model_documents_its_keys(kind):
    t = REGISTRY[kind].KEYS
    assert t.title == kind and t.summary
    assert t.problems() == []


def test_vessel_file_keys_are_documented():
    assert VESSEL_KEYS.problems() == []


def test_scenario_file_keys_are_documented():
    from shipsym.loading.scenario_file import SCENARIO_KEYS

    assert SCENARIO_KEYS.problems() == []
    assert {"environment", "vessel", "forces", "forcing", "initial", "simulation"} <= set(SCENARIO_KEYS)


def test_a_scenario_reader_reads_only_declared_keys():
    """The scenario sections are read through their tables too: a table without `dt` would fail the load."""
    from dataclasses import replace as dc_replace

    from shipsym.loading import scenario_file

    table_without_dt = dc_replace(scenario_file.SIMULATION_KEYS, entries={
        k: v for k, v in scenario_file.SIMULATION_KEYS.items() if k != "dt"})
    node = Node({"t_end": "10 s", "dt": "0.1 s"}, "simulation", Path("."), schema=table_without_dt)
    with pytest.raises(UndeclaredKey, match="'dt'"):
        scenario_file._simulation(node)


def test_a_key_read_without_declaration_is_a_defect():
    n = _toy()
    with pytest.raises(UndeclaredKey, match="'width'"):
        n.quantity("width", "length")


def test_a_key_read_otherwise_than_declared_is_a_defect():
    with pytest.raises(UndeclaredKey, match="positive"):
        _toy().quantity("length", "length")
    with pytest.raises(UndeclaredKey, match="kind"):
        _toy().quantity("length", "time", positive=True)
    with pytest.raises(UndeclaredKey, match="default"):
        _toy().number("count", 5, integer=True)
    n = _toy()
    assert n.quantity("length", "length", positive=True) == 2.0
    assert n.number("count", 3, integer=True) == 4


def test_a_table_without_meaning_or_reason_reports_it():
    t = table("bad", a=Key(""), b=Key("b", default=1.0, required=False))
    assert t.problems() == ["bad.a: no meaning", "bad.b: a default (1.0) without its reason"]


def test_shipped_scenarios_read_only_declared_keys():
    """Loading reads every model's keys through its table: an undeclared read would raise."""
    loaded = 0
    for path in SCENARIOS:
        text = path.read_text()
        if "forces:" not in text:
            continue  # a study file
        load_scenario(path)
        loaded += 1
    assert loaded >= 15


def test_reference_renders_every_key():
    text = render_text(REGISTRY["rudder"].KEYS)
    for key in REGISTRY["rudder"].KEYS:
        assert f"  {key} " in text
    md = render_markdown(REGISTRY["propeller"].KEYS)
    assert "| `wake_fraction` | effective wake fraction w_P0 in straight motion | - | required | [0, 0.99] |" in md


def _vessel_copy(tmp_path, edit):
    vessels = tmp_path / "vessels"
    vessels.mkdir()
    text = (ROOT / "scenarios/vessels/kvlcc2.yaml").read_text()
    (vessels / "kvlcc2.yaml").write_text(edit(text))
    scenario = (ROOT / "scenarios/kvlcc2_turning_35_stbd.yaml").read_text()
    (tmp_path / "s.yaml").write_text(scenario)
    return tmp_path / "s.yaml", edit(text).splitlines()


def _line_of(lines, start):
    return next(k + 1 for k, line in enumerate(lines) if line.startswith(start))


@pytest.mark.parametrize("old, new, message", [
    ("  lpp: 320 m", "  lpx: 320 m", "unknown particular; did you mean 'lpp'?"),
    ("  mmg_hull:", "  mmg_hul:", "unknown force model; did you mean 'mmg_hull'?"),
    ("    Y_vvv: -1.607", "    Y_vvvx: -1.607", "unknown key; did you mean 'Y_vvv'?"),
    ("    N_r: -0.049", "    N_r: abc", "expected a number"),
])
def test_errors_in_a_vessel_file_name_file_path_and_line(tmp_path, old, new, message):
    scenario, lines = _vessel_copy(tmp_path, lambda t: t.replace(old, new))
    with pytest.raises(ScenarioError) as err:
        load_scenario(scenario)
    key = new.split(":")[0].strip()
    line = _line_of(lines, new.split(":")[0])
    assert str(err.value).startswith(f"kvlcc2.yaml:{line}: ")
    assert key in str(err.value) and message in str(err.value)


def test_a_missing_coefficient_is_reported_missing_not_as_another_key(tmp_path):
    scenario, _ = _vessel_copy(tmp_path, lambda t: t.replace("    N_r: -0.049\n", ""))
    with pytest.raises(ScenarioError, match=r"N_r: missing required field \(give it here or in KVLCC2's vessel "
                                            r"file, models.mmg_hull\)"):
        load_scenario(scenario)


def test_the_committed_reference_is_the_generated_one():
    """docs/reference/vessel_file.md is `shipsym schema --markdown`: regenerate it when a table changes."""
    from shipsym.loading.reference import reference

    assert (ROOT / "docs/reference/vessel_file.md").read_text().rstrip() == reference(markdown=True).rstrip(), \
        "regenerate: shipsym schema --markdown > docs/reference/vessel_file.md"


def test_schema_command(capsys):
    from shipsym.cli import main

    assert main(["schema", "mmg_hull"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("mmg_hull\n") and "R_0" in out and "froude_range" in out
    assert main(["schema", "rudder_x"]) == 2
    assert "did you mean 'rudder'?" in capsys.readouterr().err


def test_a_key_is_read_as_its_table_declares_it():
    """`Node.read(key)`: the kind, the range and the default written once, in the key table (the force models
    read their keys so); a key whose need depends on others is read with its reader's own arguments."""
    keys = table("t", "", area=Key("an area", "area", positive=True),
                 depth=Key("a depth", "length", required=False, default=2.0, why_default="as drawn"),
                 n=Key("a count", "integer", between=(1, 9)),
                 side=Key("a side", "string", required=False, default="port", choices=("port", "starboard"),
                          why_default="the usual"),
                 other=Key("one of two", "length", condition="with side"))
    node = Node({"area": "120 m^2", "n": 3}, "forces[2]", Path("."), schema=keys)
    assert (node.read("area"), node.read("depth"), node.read("n"), node.read("side")) == (120.0, 2.0, 3, "port")
    assert node.ranges["area"] == {"positive": True} and node.defaults_taken == {"depth": 2.0}
    with pytest.raises(ScenarioError, match=r"forces\[2\].area: expected a positive"):
        Node({"area": "-1 m^2"}, "forces[2]", Path("."), schema=keys).read("area")
    with pytest.raises(ScenarioError, match=r"forces\[2\].n"):
        Node({"n": 2.5}, "forces[2]", Path("."), schema=keys).read("n")
    with pytest.raises(UndeclaredKey, match="depends on other keys"):
        node.read("other")
    with pytest.raises(UndeclaredKey, match="does not declare"):
        node.read("missing")
