"""`shipsym bench`: speed ratios measured in one run (compiled C, CasADi interpreter, numpy)."""
from __future__ import annotations

import time
from importlib import resources
from pathlib import Path

import numpy as np

from .compiled import compile_functions
from .model import ShipModel
from .reference import NumpyShip
from .scenario import parse_scenario
from .simulate import simulate

#: targets of the core issue for the towed box, one core
TARGET_RATIO_NUMPY = 100.0
TARGET_RK4_STEPS = 500_000.0


def _scenario_path(name: str) -> Path:
    here = Path(__file__).resolve().parents[1] / "scenarios" / name
    if here.is_file():
        return here
    raise FileNotFoundError(f"benchmark scenario {name} not found (run from a source checkout)")


def _best(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _states(model: ShipModel, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    s = np.tile(model.initial_state(), (n, 1))
    s[:, 7:13] += 0.1 * rng.normal(size=(n, 6))
    q = s[:, 3:7] + 0.02 * rng.normal(size=(n, 4))
    s[:, 3:7] = q / np.linalg.norm(q, axis=1, keepdims=True)
    return s


def rhs_timings(model: ShipModel, forced: bool, n: int, repeat: int) -> dict[str, float]:
    """Microseconds per right-hand-side evaluation: compiled C, interpreter, numpy reference."""
    import casadi as ca

    p = model.parameter_values()
    S = _states(model, n)
    # the function the time loop evaluates: M_T^-1 (parameters only) is an input, computed once
    args = [ca.DM(np.full((1, n), 1.0)), ca.DM(S.T), ca.DM(p), model.derived(p)]
    batch = model.rhs_core.map(n)
    compiled = compile_functions([batch], f"bench_rhs_{n}")[batch.name()]
    compiled(*args)
    c_us = _best(lambda: compiled(*args), repeat) / n * 1e6
    i_us = _best(lambda: batch(*args), max(1, repeat // 2)) / n * 1e6
    ref = NumpyShip(model.scenario)
    presc = (lambda t: (model.layout.forced, np.zeros(model.layout.n))) if forced else None
    m = min(n, 2000)
    n_us = _best(lambda: [ref.rhs(1.0, S[k], presc) for k in range(m)], max(1, repeat // 2)) / m * 1e6
    return {"compiled": c_us, "interpreter": i_us, "numpy": n_us,
            "instructions": float(model.rhs_core.n_instructions())}


def run_benchmarks(quick: bool = False) -> dict[str, float]:
    path = _scenario_path("towed_box.yaml")
    text = path.read_text()
    forced = ShipModel(parse_scenario(text, path))
    free = ShipModel(parse_scenario(text[: text.index("\nforcing:")] + text[text.index("\ninitial:"):], path))
    n, repeat = (5000, 3) if quick else (20000, 7)
    print("shipsym bench — towed box (gravity, linear hydrostatics, linear + quadratic damping, constant force)")
    print(f"{'right-hand side':<28}{'compiled C':>12}{'interpreter':>13}{'numpy':>11}{'C vs numpy':>12}{'instr.':>8}")
    results: dict[str, float] = {}
    for label, model, is_forced in (("free (6 DOF)", free, False), ("forced (x, y, phi, psi)", forced, True)):
        r = rhs_timings(model, is_forced, n, repeat)
        ratio = r["numpy"] / r["compiled"]
        results[f"{label} ratio"] = ratio
        print(f"{label:<28}{r['compiled']:>10.3f}µs{r['interpreter']:>11.3f}µs{r['numpy']:>9.1f}µs"
              f"{ratio:>11.0f}×{int(r['instructions']):>8d}")
    t_end = 2000.0 if quick else 10000.0
    simulate(forced, t_end=50.0, progress=False)  # compile the loop once, outside the timing
    res = simulate(forced, t_end=t_end, progress=False)
    steps = res.steps / res.wall_time
    results["rk4 steps/s"] = steps
    print(f"RK4 simulation loop (towed box, dt = {res.dt:g} s, {res.steps} steps, outputs every "
          f"{forced.scenario.simulation.output_every} steps): {steps:,.0f} steps/s "
          f"({res.t[-1] / res.wall_time:,.0f}× real time)")
    ok_ratio = results["forced (x, y, phi, psi) ratio"] >= TARGET_RATIO_NUMPY
    ok_steps = steps >= TARGET_RK4_STEPS
    print(f"targets: compiled ≥ {TARGET_RATIO_NUMPY:.0f}× numpy: {'met' if ok_ratio else 'NOT met'}; "
          f"≥ {TARGET_RK4_STEPS:,.0f} RK4 steps/s: {'met' if ok_steps else 'NOT met'}")
    return results
