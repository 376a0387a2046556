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
    (entry,) = (cache / "models").glob("*.model")
    entry.write_bytes(b"not an entry")
    with pytest.warns(RuntimeWarning, match="damaged compile-cache entry was discarded and is rebuilt"):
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
    assert len(list((cache / "models").glob("*.model"))) == 2


def test_the_code_digest_is_remembered_by_the_files_stats_and_recomputed_when_they_change(cache):
    """A warm start takes the sources' digest from the cache folder; a memo whose file statistics do not match
    (a file edited, added or removed) is ignored and rewritten, so a stale memo never names old code; an edited
    memo (its seal broken) is discarded with a warning."""
    import json

    from shipsym.cachedir import unseal, write_sealed

    depends = {"kind": "code digest"}
    model_cache.code_digest.cache_clear()
    first = model_cache.code_digest()
    memo = cache / "code-digest.json"
    stored = json.loads(unseal(memo.read_bytes(), depends))
    write_sealed(memo, json.dumps({"stats": stored["stats"], "sources": "0" * 64}).encode(), depends)
    model_cache.code_digest.cache_clear()
    assert model_cache.code_digest() != first  # the memo is what it reads
    write_sealed(memo, json.dumps({"stats": "another tree", "sources": "0" * 64}).encode(), depends)
    model_cache.code_digest.cache_clear()
    assert model_cache.code_digest() == first  # stale: recomputed
    assert json.loads(unseal(memo.read_bytes(), depends)) == stored
    memo.write_text(json.dumps({"stats": stored["stats"], "sources": "0" * 64}))  # edited by hand
    model_cache.code_digest.cache_clear()
    with pytest.warns(RuntimeWarning, match="code-digest.json: it is not a sealed entry"):
        assert model_cache.code_digest() == first
    model_cache.code_digest.cache_clear()


def test_installed_versions_are_importlib_metadatas():
    from importlib.metadata import version

    from shipsym.cachedir import installed_version

    for name in ("casadi", "numpy", "scipy", "pint", "netCDF4", "xarray", "PyYAML", "shipsym"):
        assert installed_version(name) == version(name), name
    assert installed_version("no-such-distribution-here") == "-"


def _rhs_and_outputs(model: shipsym.ShipModel) -> tuple:
    p = model.parameter_values()
    s = model.initial_state(p) + 0.01
    return model.parameters.defaults, model.rhs(3.0, s, p).full(), model.outputs(3.0, s, p).full()


def test_every_bit_flip_of_a_model_entry_is_refused_and_the_model_rebuilt(cache):
    """A bit flipped in the stored rudder area (112.5 -> 56.25 m^2) made `shipsym run` give a tactical diameter
    of 3.955 L instead of 3.111 L, exit 0; other flips crashed CasADi or the process. A seeded sample of 200
    single-bit flips over the whole entry: each a warning and the model of an empty cache, never another."""
    import warnings

    sc = shipsym.load_scenario(ROOT / "scenarios" / "kvlcc2_turning_35_stbd.yaml")
    clean = _rhs_and_outputs(shipsym.ShipModel(sc))
    (entry,) = (cache / "models").glob("*.model")
    original = entry.read_bytes()
    rng = np.random.default_rng(36)
    for offset, bit in zip(rng.integers(0, len(original), 200), rng.integers(0, 8, 200)):
        entry.write_bytes(original[:offset] + bytes([original[offset] ^ (1 << int(bit))]) + original[offset + 1:])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            model = shipsym.ShipModel(sc)
        assert not model.from_cache, offset
        assert [str(w.message) for w in caught if "damaged compile-cache entry" in str(w.message)], offset
        defaults, rhs, outputs = _rhs_and_outputs(model)
        assert defaults == clean[0]
        np.testing.assert_array_equal(rhs, clean[1])
        np.testing.assert_array_equal(outputs, clean[2])
        assert entry.read_bytes() == original  # rebuilt and kept again, the same bytes
    assert shipsym.ShipModel(sc).from_cache


def test_an_edited_rudder_area_in_a_model_entry_is_refused(cache):
    """The issue's case end to end: the stored rudder area edited to half in the entry's plain data; the run
    from the cache is the run from an empty cache, bit for bit, with one warning."""
    sc = shipsym.load_scenario(ROOT / "scenarios" / "kvlcc2_turning_35_stbd.yaml")
    built = shipsym.ShipModel(sc)
    k = built.parameters.index("rudder.area")
    assert built.parameters.defaults[k] == 112.5
    reference = shipsym.simulate(built, t_end=60.0, progress=False)
    (entry,) = (cache / "models").glob("*.model")
    data = entry.read_bytes()
    assert data.count(b",112.5,") == 1
    entry.write_bytes(data.replace(b",112.5,", b",56.25,"))
    with pytest.warns(RuntimeWarning, match=r"damaged compile-cache entry was discarded and is rebuilt \(.*\.model: "
                                            "its content does not match its digest"):
        again = shipsym.ShipModel(sc)
    assert not again.from_cache and again.parameters.defaults[k] == 112.5
    np.testing.assert_array_equal(shipsym.simulate(again, t_end=60.0, progress=False).states, reference.states)


def test_an_entry_holds_no_pickle_and_only_known_records(cache):
    """Nothing in an entry is executed on load: plain JSON (built-in values and the model's record classes by
    an explicit list) and CasADi's serialization; a record of another class is refused."""
    import json

    from shipsym.cachedir import unseal
    from shipsym.core.model import CACHED_RECORDS

    sc = shipsym.load_scenario(ROOT / "scenarios" / "forced_heading_perfect_rudder.yaml")
    model = shipsym.ShipModel(sc)
    (entry,) = (cache / "models").glob("*.model")
    content = unseal(entry.read_bytes(), {"kind": "model", "key": model.digest, "code": model_cache.code_digest()})
    plain, _, functions = content.partition(b"\n")
    assert b"\x80" not in plain[:2] and json.loads(plain)  # not a pickle: JSON
    assert functions.isascii() and functions.isalpha()  # CasADi's string serialization
    encoded = model_cache.encode(model.channels, CACHED_RECORDS)
    assert model_cache.decode(encoded, CACHED_RECORDS) == model.channels
    forged = {"$record": "Popen", "fields": {"args": ["sh", "-c", "echo planted"]}}
    with pytest.raises(ValueError, match="unexpected value"):
        model_cache.decode(forged, {**CACHED_RECORDS})

    class Foreign:
        pass

    with pytest.raises(model_cache.Uncacheable):
        model_cache.encode({"x": Foreign()}, CACHED_RECORDS)
