"""Built models kept on disk: a model loaded from the cache is the model built, and anything that changes
the build (a number, a file the scenario reads, an unknown record) misses the cache."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import shipsym
from shipsym.core import model_cache

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache in which every model is kept (however quick its build)."""
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(model_cache, "MIN_BUILD_SECONDS", 0.0)
    return tmp_path


def _same_model(a: shipsym.ShipModel, b: shipsym.ShipModel, seed: int = 0) -> None:
    """Same names, units, defaults, outputs, states and controls; same numbers from every function."""
    assert (a.parameters.names, a.parameters.units, a.parameters.defaults) == \
        (b.parameters.names, b.parameters.units, b.parameters.defaults)
    assert a.parameters.ranges == b.parameters.ranges
    assert (a.channels, a.state_names, a.controls, dict(a.states)) == (b.channels, b.state_names, b.controls,
                                                                       dict(b.states))
    from shipsym.solvers.compiled import generate_source

    # the same C code (shared functions stay shared): the compiled loops' cache serves both
    assert generate_source([a.rhs, a.outputs], "m") == generate_source([b.rhs, b.outputs], "m")
    rng = np.random.default_rng(seed)
    p = a.parameter_values() * (1 + 0.01 * rng.normal(size=a.parameters.size))
    s = a.initial_state(a.parameter_values()) + 0.01 * rng.normal(size=a.n_states)
    for name in ("rhs", "outputs"):
        np.testing.assert_array_equal(getattr(a, name)(3.0, s, p).full(), getattr(b, name)(3.0, s, p).full())
    np.testing.assert_array_equal(a.mass_matrix(p).full(), b.mass_matrix(p).full())


@pytest.mark.parametrize("stem", ["kvlcc2_turning_35_stbd", "forced_heading_perfect_rudder", "towed_box"])
def test_a_cached_model_is_the_built_model(cache, stem):
    sc = shipsym.load_scenario(ROOT / "scenarios" / f"{stem}.yaml")
    built = shipsym.ShipModel(sc)
    loaded = shipsym.ShipModel(sc)
    assert not built.from_cache and loaded.from_cache
    _same_model(built, loaded)
    res_built = shipsym.simulate(built, t_end=20.0, progress=False)
    res_loaded = shipsym.simulate(loaded, t_end=20.0, progress=False)
    np.testing.assert_array_equal(res_built.states, res_loaded.states)


def test_a_changed_number_or_table_misses_the_cache(cache, tmp_path):
    sc = shipsym.load_scenario(ROOT / "scenarios" / "kvlcc2_turning_35_stbd.yaml")
    shipsym.ShipModel(sc)
    rudder = sc.force("rudder")
    other = sc.with_force(rudder.replace(max_angle=rudder.inputs.max_angle * 0.5))
    edited = shipsym.ShipModel(other)
    assert not edited.from_cache
    k = edited.parameters.index(rudder.parameter("max_angle"))
    assert edited.parameters.defaults[k] == pytest.approx(0.5 * rudder.inputs.max_angle)
    assert shipsym.ShipModel(other).from_cache  # and that one is kept in turn

    # a file the scenario names enters by its contents
    table = tmp_path / "a.txt"
    table.write_text("1")
    first = model_cache.scenario_digest({"file": table})
    table.write_text("2")
    assert model_cache.scenario_digest({"file": table}) != first


def test_an_unknown_record_makes_the_model_uncacheable():
    class Foreign:  # not a shipsym record, not a dataclass: its state cannot be trusted to be digested
        pass

    assert model_cache.scenario_digest({"x": Foreign()}) is None
    assert model_cache.scenario_digest({"x": 1.0}) != model_cache.scenario_digest({"x": 1.0 + 1e-16 + 2e-16})


def test_a_corrupt_entry_is_rebuilt(cache):
    sc = shipsym.load_scenario(ROOT / "scenarios" / "towed_box.yaml")
    shipsym.ShipModel(sc)
    (entry,) = (cache / "models").glob("*.pkl")
    entry.write_bytes(b"not a pickle")
    again = shipsym.ShipModel(sc)
    assert not again.from_cache
    assert shipsym.ShipModel(sc).from_cache


def test_the_cache_can_be_turned_off(cache, monkeypatch):
    monkeypatch.setenv("SHIPSYM_MODEL_CACHE", "0")
    sc = shipsym.load_scenario(ROOT / "scenarios" / "towed_box.yaml")
    shipsym.ShipModel(sc)
    assert not shipsym.ShipModel(sc).from_cache and not (cache / "models").exists()


def test_the_cache_keeps_a_bounded_number_of_models(cache, monkeypatch):
    monkeypatch.setattr(model_cache, "MAX_ENTRIES", 2)
    sc = shipsym.load_scenario(ROOT / "scenarios" / "towed_box.yaml")
    damping = sc.forces[2]
    for k in range(4):
        shipsym.ShipModel(sc.with_force(damping.replace(B=damping.inputs.B * (1 + k))))
    assert len(list((cache / "models").glob("*.pkl"))) == 2


def test_the_code_digest_is_remembered_by_the_files_stats_and_recomputed_when_they_change(cache):
    """A warm start takes the sources' digest from the cache folder; a memo whose file statistics do not match
    (a file edited, added or removed) is ignored and rewritten, so a stale memo never names old code."""
    import json

    from shipsym.core import model_cache

    model_cache.code_digest.cache_clear()
    first = model_cache.code_digest()
    memo = cache / "code-digest.json"
    stored = json.loads(memo.read_text())
    memo.write_text(json.dumps({"stats": stored["stats"], "sources": "0" * 64}))  # the memo is what it reads
    model_cache.code_digest.cache_clear()
    assert model_cache.code_digest() != first
    memo.write_text(json.dumps({"stats": "another tree", "sources": "0" * 64}))  # stale: recomputed
    model_cache.code_digest.cache_clear()
    assert model_cache.code_digest() == first
    assert json.loads(memo.read_text()) == stored
    model_cache.code_digest.cache_clear()


def test_installed_versions_are_importlib_metadatas():
    from importlib.metadata import version

    from shipsym.cachedir import installed_version

    for name in ("casadi", "numpy", "scipy", "pint", "netCDF4", "xarray", "PyYAML", "shipsym"):
        assert installed_version(name) == version(name), name
    assert installed_version("no-such-distribution-here") == "-"
