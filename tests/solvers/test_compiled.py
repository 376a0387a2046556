"""Generated C against CasADi's interpreter, and the fallback without a C compiler."""
from pathlib import Path

import numpy as np
import pytest

from shipsym import cachedir
from shipsym.solvers import compiled
from shipsym.solvers.compiled import (LoopBuild, compile_functions, reset_compiler_warning,
                                      wait_for_background_builds)
from shipsym.solvers.rk4 import RK4
from shipsym.solvers.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]


def test_compiled_and_interpreted_runs_agree(towed_box):
    a = simulate(towed_box, compiled=True, t_end=20.0, progress=False)
    b = simulate(towed_box, compiled=False, t_end=20.0, progress=False)
    np.testing.assert_allclose(a.states, b.states, rtol=0, atol=1e-11)
    np.testing.assert_allclose(a.outputs, b.outputs, rtol=1e-10, atol=1e-6)


def test_without_compiler_warns_and_interprets(towed_box, monkeypatch, tmp_path):
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    reset_compiler_warning()
    with pytest.warns(RuntimeWarning, match="no C compiler") as record:
        fns = compile_functions([towed_box.rhs], "rhs_test")
        compile_functions([towed_box.rhs], "rhs_test")
    assert len(record) == 1  # once, not at every compilation
    assert fns["rhs"].class_name() == "SXFunction"
    p = towed_box.parameter_values()
    s = towed_box.initial_state(p)
    np.testing.assert_array_equal(fns["rhs"](0.0, s, p).full(), towed_box.rhs(0.0, s, p).full())


def test_compiled_library_is_cached_by_source_hash(towed_box, monkeypatch, tmp_path):
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    f1 = compile_functions([towed_box.rhs], "rhs_cache")["rhs"]
    libs = list(tmp_path.glob("rhs_cache_*.so"))
    f2 = compile_functions([towed_box.rhs], "rhs_cache")["rhs"]
    assert len(libs) == 1 and list(tmp_path.glob("rhs_cache_*.so")) == libs
    assert f1.class_name() == f2.class_name() == "External"
    p = towed_box.parameter_values()
    s = towed_box.initial_state(p)
    np.testing.assert_allclose(f1(0.0, s, p).full(), towed_box.rhs(0.0, s, p).full(), rtol=1e-14, atol=1e-14)


def test_parameter_sweep_reuses_one_compiled_function(towed_box):
    """Changing a parameter (tow speed) changes results without rebuilding the loop."""
    p = towed_box.parameter_values()
    a = simulate(towed_box, p=p, t_end=5.0, progress=False)
    n_cached = RK4.cached_loops(towed_box)
    assert n_cached >= 1
    p2 = towed_box.parameter_values({"forcing.x.rate": 2.0})
    b = simulate(towed_box, p=p2, t_end=5.0, progress=False)
    assert RK4.cached_loops(towed_box) == n_cached
    np.testing.assert_allclose(b.states[-1, 0], 10.0, rtol=1e-12)
    assert a.states[-1, 0] != b.states[-1, 0]


def test_a_cold_cache_on_one_core_starts_with_a_quick_build_and_switches_to_the_optimised_one(towed_box, monkeypatch,
                                                                                              tmp_path):
    """Large sources, one core: a -O0 build runs at once while the -O2 build compiles in the background; the loop
    uses the optimised library as soon as it is in the cache, and the next build loads it from there."""
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled, "QUICK_FIRST_BYTES", 1000)  # the towed box's rhs counts as large here
    monkeypatch.setattr(compiled.os, "cpu_count", lambda: 1)
    messages = []
    build = LoopBuild([towed_box.rhs], "rhs_cold", announce=messages.append)
    assert build.code == "C -O0 (optimised build in the background)"
    assert len(messages) == 1 and "in the background" in messages[0] and str(tmp_path) in messages[0]
    p = towed_box.parameter_values()
    s = towed_box.initial_state(p)
    quick = build.get("rhs")(0.0, s, p).full()
    wait_for_background_builds()
    optimised = build.get("rhs")(0.0, s, p).full()
    assert build.code == "C -O2"
    np.testing.assert_allclose(optimised, quick, rtol=1e-13, atol=1e-13)
    assert not list(tmp_path.glob("*.building")) and not list(tmp_path.glob(".rhs_cold*"))  # no leftovers
    again = LoopBuild([towed_box.rhs], "rhs_cold")
    assert again.code == "C -O2 (cached)" and again.get("rhs").class_name() == "External"
    inter = LoopBuild([towed_box.rhs], "rhs_cold2", quick="interpreted")
    assert inter.code == "interpreted (optimised build in the background)"
    assert inter.get("rhs").class_name() == "SXFunction"
    wait_for_background_builds()


def test_a_cold_cache_on_two_cores_starts_interpreted_beside_both_builds(towed_box, monkeypatch, tmp_path):
    """Large sources, two cores: the run starts in the interpreter while the quick and the optimised builds compile
    in the background, takes the quick library when it lands, then the optimised one; the same numbers, bit for
    bit, from all three. The builds are process groups of their own in the command's session (the kernel's
    autogroups would schedule a new session as the command's peer, niced or not)."""
    import os

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled, "QUICK_FIRST_BYTES", 1000)
    monkeypatch.setattr(compiled.os, "cpu_count", lambda: 2)
    messages = []
    build = LoopBuild([towed_box.rhs], "rhs_beside", announce=messages.append)
    assert build.code == "interpreted (quick and optimised builds in the background)"
    assert len(messages) == 1 and "until a quick -O0 build is ready" in messages[0]
    procs = compiled.background_builds()
    assert len(procs) == 2 and all(os.getpgid(pr.pid) == pr.pid and os.getsid(pr.pid) == os.getsid(0) for pr in procs)
    p = towed_box.parameter_values()
    s = towed_box.initial_state(p)
    assert build.get("rhs").class_name() == "SXFunction"
    interpreted = build.get("rhs")(0.0, s, p).full()
    procs[1].wait(timeout=120)  # the quick build (started second) has landed
    assert build.get("rhs").class_name() == "External" and build.code.startswith("C -O")
    np.testing.assert_array_equal(build.get("rhs")(0.0, s, p).full(), interpreted)
    wait_for_background_builds()
    assert build.get("rhs").class_name() == "External" and build.code == "C -O2"
    np.testing.assert_array_equal(build.get("rhs")(0.0, s, p).full(), interpreted)


def test_a_cold_cache_never_waits_longer_than_the_interpreter(towed_box, monkeypatch, tmp_path):
    """A small source is built at once when its work in the interpreter would take longer than the build, and
    runs interpreted (the optimised build in the background) when it would not."""
    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    long_work = LoopBuild([towed_box.rhs], "rhs_long", interpreted=lambda: 3600.0)
    assert long_work.code == "C -O2" and long_work.get("rhs").class_name() == "External"
    messages = []
    short_work = LoopBuild([towed_box.rhs], "rhs_short", interpreted=lambda: 1e-3, announce=messages.append)
    assert short_work.code == "interpreted (optimised build in the background)"
    assert len(messages) == 1 and "CasADi's interpreter meanwhile" in messages[0]
    wait_for_background_builds()
    assert short_work.get("rhs").class_name() == "External"


@pytest.mark.parametrize("compiled_loop", [False, True])
def test_runs_in_chunks_and_parts_give_the_same_numbers(towed_box, monkeypatch, compiled_loop):
    """Chunks of 7 output steps in parts of 2 (the tail, and all of an interpreted run, go part by part; the last
    part runs past the end and is cut): the same numbers, bit for bit, as one chunk of the whole run."""
    from shipsym.solvers import rk4

    whole = simulate(towed_box, compiled=compiled_loop, t_end=20.0, progress=False)
    monkeypatch.setattr(rk4, "MAX_CHUNK", 7)
    monkeypatch.setattr(rk4, "CHUNK_PARTS", 4)
    split = simulate(towed_box, compiled=compiled_loop, t_end=20.0, progress=False)
    if compiled_loop:  # a cold cache ran it interpreted: once built, the chunks and parts are compiled
        wait_for_background_builds()
        split = simulate(towed_box, compiled=True, t_end=20.0, progress=False)
        assert split.code.startswith("C -O2")
    assert split.states.shape == whole.states.shape
    np.testing.assert_array_equal(split.states, whole.states)
    np.testing.assert_array_equal(split.outputs, whole.outputs)


def test_a_warm_start_loads_the_recorded_loop_without_generating_it(monkeypatch, tmp_path):
    """The second model of the same scenario finds its loops' libraries by the model's structure digest: no loop
    is built or generated (code generation would raise here), and the run is the first run, bit for bit. A
    damaged library is not taken from the record: the loop is generated again and the library rebuilt."""
    import shipsym

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    scenario = shipsym.load_scenario(ROOT / "scenarios/towed_box.yaml")
    simulate(shipsym.ShipModel(scenario), t_end=20.0, progress=False)  # a cold cache: -O0, -O2 in the background
    wait_for_background_builds()
    first = simulate(shipsym.ShipModel(scenario), t_end=20.0, progress=False)
    assert first.code == "C -O2 (cached)" and list(tmp_path.glob("loop_*.json"))

    def no_generation(*args, **kwargs):
        raise AssertionError("the loop was generated again")

    with monkeypatch.context() as m:
        m.setattr(compiled, "generate_source", no_generation)
        second = simulate(shipsym.ShipModel(scenario), t_end=20.0, progress=False)
    assert second.code == "C -O2 (cached)"
    np.testing.assert_array_equal(second.states, first.states)
    np.testing.assert_array_equal(second.outputs, first.outputs)
    for lib in tmp_path.glob("chunk_*.so"):  # damaged: its hash no longer matches its record (a new file renamed
        damaged = lib.with_suffix(".damaged")  # over it: the loaded library's pages stay as they were)
        data = bytearray(lib.read_bytes())
        data[-1] ^= 0xFF
        damaged.write_bytes(bytes(data))
        damaged.replace(lib)
    with pytest.warns(RuntimeWarning, match="damaged compile-cache entry"):
        third = simulate(shipsym.ShipModel(scenario), t_end=20.0, progress=False)
    np.testing.assert_array_equal(third.states, first.states)


def test_another_structure_does_not_take_a_recorded_loop(monkeypatch, tmp_path):
    import shipsym

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    a = shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios/towed_box.yaml"))
    b = shipsym.ShipModel(shipsym.load_scenario(ROOT / "scenarios/floating_box.yaml"))
    assert a.digest != b.digest
    simulate(a, t_end=20.0, progress=False)
    calls = []
    original = compiled.generate_source
    monkeypatch.setattr(compiled, "generate_source", lambda *x, **k: calls.append(1) or original(*x, **k))
    simulate(b, t_end=20.0, progress=False)
    assert calls  # b's loops were generated (and compiled), not taken from a's record


def test_the_compile_cache_drops_its_least_recently_used_libraries_beyond_its_budget(monkeypatch, tmp_path):
    """Five 400-byte libraries against a 1000-byte budget: the three oldest go (down to 80 % of it), with their
    hash records and the loop records that name them; the others and their records stay."""
    import json
    import os

    from shipsym.cachedir import write_sealed

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setenv("SHIPSYM_CACHE_MAX_GB", "1e-6")  # 1000 bytes
    libs = []
    for k in range(5):
        lib = tmp_path / f"chunk_{k}.so"
        lib.write_bytes(b"x" * 400)
        lib.with_suffix(".sha256").write_text("digest 400\n")
        os.utime(lib, (1e9 + k, 1e9 + k))  # chunk_0 the least recently used
        write_sealed(tmp_path / f"loop_{k}.json", json.dumps({"library": lib.name, "functions": ["chunk"]}).encode(),
                     {"kind": "loop record", "key": str(k)})
        libs.append(lib)
    assert compiled.prune_libraries() == libs[:3]
    assert [lib.exists() for lib in libs] == [False, False, False, True, True]
    assert [lib.with_suffix(".sha256").exists() for lib in libs] == [False, False, False, True, True]
    assert sorted(p.name for p in tmp_path.glob("loop_*.json")) == ["loop_3.json", "loop_4.json"]
    assert compiled.prune_libraries() == []  # within the budget now


def test_loading_a_library_marks_it_used(towed_box, monkeypatch, tmp_path):
    import os

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    compile_functions([towed_box.rhs], "rhs_used")
    (lib,) = tmp_path.glob("rhs_used_*.so")
    os.utime(lib, (1e9, 1e9))
    compile_functions([towed_box.rhs], "rhs_used")  # from the cache
    assert lib.stat().st_mtime > 1e9 + 1


@pytest.mark.parametrize("text", ["lots", "0", "-1", "inf", "nan"])
def test_a_bad_cache_budget_is_refused_by_name(monkeypatch, text):
    from shipsym.errors import SolverError

    monkeypatch.setenv("SHIPSYM_CACHE_MAX_GB", text)
    with pytest.raises(SolverError, match="SHIPSYM_CACHE_MAX_GB: expected a positive number of GB"):
        cachedir.cache_budget()


@pytest.mark.parametrize("name", ["oblique_towing", "forced_heading_perfect_rudder", "kvlcc2_zigzag_10_stbd",
                                  "forced_heading_waves_free"])
def test_the_interpreter_and_the_compiled_loop_give_the_same_numbers_bit_for_bit(name):
    """What a cold run relies on when it switches from the interpreter to a build that lands: forcing, sails,
    radiation states, the zig-zag's switching, the waves' Froude-Krylov pressure — the same numbers either way."""
    import shipsym

    model = shipsym.ShipModel(shipsym.load_scenario(ROOT / f"scenarios/{name}.yaml"))
    t_end = model.simulation.t_start + 20.0
    interpreted = simulate(model, compiled=False, t_end=t_end, progress=False)
    simulate(model, t_end=t_end, progress=False)
    wait_for_background_builds()
    built = simulate(model, t_end=t_end, progress=False)
    assert built.code.startswith("C -O2")
    np.testing.assert_array_equal(built.states, interpreted.states)
    np.testing.assert_array_equal(built.outputs, interpreted.outputs)


@pytest.mark.parametrize("cores", [1, 2])
def test_an_adaptive_run_on_a_cold_cache_starts_interpreted_given_a_second_core(monkeypatch, tmp_path, cores):
    """DOPRI5's length is not known beforehand: with two cores a cold cache runs it in the interpreter while the
    build compiles (the run takes it when it lands); with one it waits for the build. The same numbers."""
    import shipsym

    monkeypatch.setenv("SHIPSYM_CACHE", str(tmp_path))
    monkeypatch.setattr(compiled.os, "cpu_count", lambda: cores)
    scenario = shipsym.load_scenario(ROOT / "scenarios/kvlcc2_turning_35_stbd.yaml")
    first = simulate(shipsym.ShipModel(scenario), t_end=100.0, progress=False)
    assert first.code.startswith("interpreted" if cores == 2 else "C -O")
    wait_for_background_builds()
    again = simulate(shipsym.ShipModel(scenario), t_end=100.0, progress=False)
    assert again.code == "C -O2 (cached)"
    np.testing.assert_array_equal(again.states, first.states)
    np.testing.assert_array_equal(again.outputs, first.outputs)
