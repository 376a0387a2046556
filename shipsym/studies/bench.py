"""`shipsym bench`: speed ratios measured in one run (compiled C, CasADi interpreter, numpy)."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..core.model import ShipModel
from ..loading.scenario_file import load_scenario
from ..solvers.compiled import compile_functions, wait_for_background_builds
from ..solvers.simulate import simulate
from ..verification.reference import NumpyShip
from .common import scenario, scenarios_dir

#: what the reference machine measured (this project's 2-core machine, one core used, nothing else running);
#: a benchmark states its figure beside these — on another machine or load it does not judge a target
REFERENCE = {
    "forced rhs C vs numpy": 150.0,  # x
    "rk4 steps/s": 540_000.0,
    "waves real time": 1_900.0,  # x
    "turning speed-up 3 DOF": 44.0,  # x over shipmmg 0.0.11
    "sweep s": 2.0,
    "batch s": 0.78,  # 1000 KVLCC2 turns, 6 DOF, DOPRI5 at rtol = atol = 1e-6, one core
    "polar s": 1.0,  # 16 x 19 balanced steady states, 2 worker processes
    "captive s": 3.5,  # the 100 tests of scenarios/kvlcc2_captive.yaml, 2 worker processes
}


def _scenario_path(name: str) -> Path:
    return scenarios_dir() / name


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
    velocity, attitude = model.states.velocity.indices, model.states.attitude.indices
    s[:, velocity] += 0.1 * rng.normal(size=(n, 6))
    q = s[:, attitude] + 0.02 * rng.normal(size=(n, 4))
    s[:, attitude] = q / np.linalg.norm(q, axis=1, keepdims=True)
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
    forced = ShipModel(load_scenario(path))
    free = ShipModel(scenario("towed_box", remove=("forcing",)))
    n, repeat = (2000, 5) if quick else (2000, 25)  # a batch that stays in cache; best of repeats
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
    wait_for_background_builds()  # time the optimised build, not the quick one that bridges a cold cache
    res = simulate(forced, t_end=t_end, progress=False)
    steps = res.steps / res.wall_time
    results["rk4 steps/s"] = steps
    print(f"RK4 simulation loop (towed box, dt = {res.dt:g} s, {res.steps} steps, outputs every "
          f"{forced.simulation.output_every} steps): {steps:,.0f} steps/s "
          f"({res.t[-1] / res.wall_time:,.0f}× real time)")
    print(f"reference machine: compiled {REFERENCE['forced rhs C vs numpy']:.0f}× numpy (forced), "
          f"{REFERENCE['rk4 steps/s']:,.0f} RK4 steps/s")
    results.update(run_startup_benchmark(quick))
    results.update(run_cold_start_benchmark(quick))
    results.update(run_turning_benchmark())
    results.update(run_sweep_benchmark(200 if quick else 1000))
    results.update(run_batch_benchmark(200 if quick else 1000))
    from ..plugins import plugin_entry_points

    for benchmark in plugin_entry_points("shipsym.benchmarks"):  # the OCP's, from its package
        results.update(benchmark())
    results.update(run_fmu_benchmark())
    results.update(run_waves_benchmark())
    results.update(run_polar_benchmark())
    results.update(run_captive_benchmark())
    return results


def run_fmu_benchmark(t_end: float = 1000.0) -> dict[str, float]:
    """The KVLCC2 35 deg turn as an FMU (FMI 2.0 Co-Simulation, RK4 dt = 0.1 s inside doStep): its cost per RK4
    step in FMPy (a doStep every 0.5 s and every step) and in libcosim (every step) against the same steps in
    `shipsym run`, and the wrapper's overhead per step (one doStep of the whole run against shipsym's loop)."""
    import tempfile

    try:
        import fmpy
        from fmpy.fmi2 import FMU2Slave
    except ImportError:
        print("\nFMU: FMPy not installed (pip install 'shipsym[fmi]'): skipped")
        return {}
    from ..fmi.export import co_simulation_scenario, export_fmu

    sc = load_scenario(_scenario_path("kvlcc2_turning_35_stbd.yaml"))
    sc = sc.replace(simulation=sc.simulation.replace(t_end=t_end))
    model = ShipModel(co_simulation_scenario(sc))
    simulate(model, progress=False)
    wait_for_background_builds()
    runs = [simulate(model, progress=False) for _ in range(3)]
    steps = runs[0].steps
    ours = min(r.wall_time for r in runs) / steps
    rows = {"shipsym run (its loop, ~70 outputs every 0.5 s)": ours}
    with tempfile.TemporaryDirectory() as tmp:
        path = export_fmu(sc, Path(tmp) / "turn.fmu")
        for every in (5, 1):
            start = time.perf_counter()
            fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=t_end,
                              output_interval=every * sc.simulation.dt, output=["x", "y", "psi"])
            rows[f"FMPy, a doStep every {every} step{'s' if every > 1 else ''}"] = (time.perf_counter() - start) / steps
        md = fmpy.read_model_description(str(path))
        unzipped = fmpy.extract(str(path), str(Path(tmp) / "x"))
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName="bench")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        start = time.perf_counter()
        fmu.doStep(0.0, t_end)
        whole = (time.perf_counter() - start) / steps
        fmu.terminate()
        fmu.freeInstance()
        rows["one doStep of the whole run (the wrapper)"] = whole
        try:
            from libcosimpy.CosimExecution import CosimExecution
            from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
            from libcosimpy.CosimSlave import CosimLocalSlave

            log_output_level(CosimLogLevel.WARNING)
            execution = CosimExecution.from_step_size(step_size=int(round(sc.simulation.dt * 1e9)))
            execution.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name="ship"))
            start = time.perf_counter()
            execution.simulate_until(int(round(t_end * 1e9)))
            rows["libcosim (OSP), a step every step"] = (time.perf_counter() - start) / steps
        except ImportError:
            print("  libcosimpy not installed: the OSP row is skipped")
    print(f"\nFMU (FMI 2.0 Co-Simulation) of the KVLCC2 35 deg turn, {t_end:g} s, {steps} RK4 steps of "
          f"{sc.simulation.dt:g} s")
    print(f"  {'':<44}{'µs / step':>10}{'vs shipsym run':>16}")
    for label, per_step in rows.items():
        print(f"  {label:<44}{per_step * 1e6:>10.2f}{per_step / ours:>15.1f}×")
    print(f"  wrapper overhead per step: {(whole - ours) * 1e6:+.2f} µs (the FMU's own loop against shipsym's, which "
          "also evaluates its outputs); an importer's call per communication step costs the rest")
    return {"fmu_wrapper_ratio": whole / ours,
            "fmu_fmpy_every_step_ratio": rows["FMPy, a doStep every 1 step"] / ours}


def run_captive_benchmark() -> dict[str, float]:
    """The 100 captive tests of scenarios/kvlcc2_captive.yaml after compilation (goal: < 30 s)."""
    from ..captive.programme import load_captive_spec
    from ..captive.run import run_programme

    spec = load_captive_spec(_scenario_path("kvlcc2_captive.yaml"))
    run_programme(spec, workers=1)  # compiles the loop (once, into the cache)
    wait_for_background_builds()
    tic = time.perf_counter()
    ds = run_programme(spec, workers=2)
    pooled = time.perf_counter() - tic
    tic = time.perf_counter()
    run_programme(spec, workers=1)
    serial = time.perf_counter() - tic
    steps = int(ds.sizes["sample"]) * ds.sizes["test"]
    print(f"\ncaptive tests (KVLCC2 model, heave and pitch free): {ds.sizes['test']} tests, {steps} outputs")
    print(f"  2 worker processes {pooled:.2f} s (goal < 30 s; reference machine {REFERENCE['captive s']:g} s), "
          f"serial {serial:.2f} s")
    return {"captive s": pooled, "captive serial s": serial}


def run_polar_benchmark() -> dict[str, float]:
    """The sailing polar of scenarios/kvlcc2_sails_polar.yaml at 99 rpm: 16 TWS x 19 TWA (goal: < 10 s)."""
    import dataclasses

    from ..analysis.polar import compute_polar, load_polar_spec

    spec = load_polar_spec(_scenario_path("kvlcc2_sails_polar.yaml"))
    spec = dataclasses.replace(spec, speeds=())
    serial_t = time.perf_counter()
    serial = compute_polar(spec, workers=1)
    serial_t = time.perf_counter() - serial_t
    pool_t = time.perf_counter()
    pooled = compute_polar(spec, workers=2)
    pool_t = time.perf_counter() - pool_t
    n = serial["status"].size
    balanced = int((serial["status"] <= 1).sum())
    same = bool(np.allclose(serial["speed"].values, pooled["speed"].values, equal_nan=True, rtol=1e-12))
    print(f"\nsailing polar (KVLCC2 + 3 sails, 99 rpm): {serial.sizes['tws']} TWS x {serial.sizes['twa']} TWA = {n} "
          f"steady states ({balanced} balanced, largest residual {float(serial['residual'].max()):.1e})")
    print(f"  2 worker processes {pool_t:.2f} s (goal < 10 s; reference machine {REFERENCE['polar s']:g} s), "
          f"serial {serial_t:.2f} s ({1e3 * serial_t / n:.1f} ms per point, models built included); "
          f"pool equals serial: {same}")
    return {"polar s": pool_t, "polar serial s": serial_t}


def run_waves_benchmark() -> dict[str, float]:
    """The paper's 1200 s full-scale case in wind and waves: nonlinear Froude-Krylov on the mesh, state-space
    radiation, diffraction, MMG, sails; RK4 at the scenario's step. Wall time of the loop, the real-time
    factor, and how far a run at a 5x smaller step moves the results (the step is converged)."""
    model = ShipModel(load_scenario(_scenario_path("forced_heading_waves_free.yaml")))
    simulate(model, t_end=10.0, progress=False)  # compile once
    wait_for_background_builds()
    res = min((simulate(model, progress=False) for _ in range(3)), key=lambda r: r.wall_time)
    rt = res.t[-1] / res.wall_time
    names = [c.name for c in model.channels]
    print(f"\nforced heading in wind and waves, 1200 s, RK4 dt = {res.dt:g} s ({res.steps} steps, "
          f"{model.rhs_core.n_instructions():,} instructions per right-hand side): {res.wall_time:.2f} s, "
          f"{rt:,.0f}x real time (reference machine: {REFERENCE['waves real time']:,.0f}x)")
    ref = simulate(model, dt=res.dt / 5, progress=False)  # same output step, five RK4 steps per old one
    psi = [np.degrees(np.unwrap(r.outputs[:, names.index("psi")])) for r in (res, ref)]
    dz = np.max(np.abs(res.states[:, 2] - ref.states[:, 2]))
    dpsi = np.max(np.abs(psi[0] - psi[1]))
    dphi = np.degrees(np.max(np.abs(res.outputs[:, names.index("phi")] - ref.outputs[:, names.index("phi")])))
    print(f"  step convergence against dt = {res.dt / 5:g} s: max |heave| difference {dz * 1e3:.2f} mm, "
          f"roll {dphi:.1e} deg, heading {dpsi:.1e} deg (heading at 1200 s: {psi[0][-1]:.2f} deg)")
    return {"waves_realtime": rt, "waves_dz_convergence": dz}


def _turning_model(three_dof: bool) -> ShipModel:
    from ..loading.transforms import horizontal_only

    sc = load_scenario(_scenario_path("kvlcc2_turning_35_stbd.yaml"))
    return ShipModel(horizontal_only(sc) if three_dof else sc)


def _peer_turning(ds, tol: float):
    """The same turn with the `shipmmg` package (same coefficients, its own wake formula), timed."""
    from shipmmg.mmg_3dof import Mmg3DofBasicParams, Mmg3DofManeuveringParams, simulate_mmg_3dof

    from ..forces.mmg_hull import MMGHull
    from ..forces.propeller import Propeller
    from ..forces.rudder import Rudder

    model = _turning_model(False)
    f = {type(m): m for m in model.forces}
    hull, prop, rud = f[MMGHull], f[Propeller], f[Rudder]
    v = model.scenario.vessel
    rho, L, d = 1025.0, hull.inputs.L, hull.inputs.d
    k = 0.5 * rho * L**2 * d
    c = hull.inputs.coef
    basic = Mmg3DofBasicParams(
        L_pp=L,
        B=v.particular("beam", "vessel"),
        d=d,
        x_G=float(v.cog[0]),
        D_p=prop.inputs.D,
        m=v.mass,
        I_zG=float(v.inertia[2, 2]),
        A_R=rud.inputs.geom["area"],
        η=prop.inputs.D / rud.inputs.geom["span"],
        m_x=k * c["m_x"],
        m_y=k * c["m_y"],
        J_z=k * L**2 * c["J_z"],
        f_α=rud.inputs.coef["f_alpha"],
        ϵ=rud.inputs.coef["epsilon"],
        t_R=rud.inputs.coef["t_R"],
        x_R=rud.inputs.coef["x_R"] * L,
        a_H=rud.inputs.coef["a_H"],
        x_H=rud.inputs.coef["x_H"] * L,
        γ_R_minus=rud.inputs.coef["gamma_R_negative"],
        γ_R_plus=rud.inputs.coef["gamma_R_positive"],
        l_R=rud.inputs.coef["l_R"],
        κ=rud.inputs.coef["kappa"],
        t_P=prop.inputs.t_P,
        w_P0=prop.inputs.w_P0,
        x_P=prop.inputs.x_P,
    )
    man = Mmg3DofManeuveringParams(
        k_0=prop.inputs.kt[0], k_1=prop.inputs.kt[1], k_2=prop.inputs.kt[2], R_0_dash=hull.inputs.R0,
        **{f"{name}_dash": value for name, value in c.items() if name[0] in "XYN"},
    )
    t = ds["time"].values
    delta = ds[rud.output("delta")].values  # the angle the forces use (an ideal rudder has no state)
    nps = np.full_like(t, ds[prop.output("rps")].values[0])
    wall = np.inf
    for _ in range(3):
        start = time.perf_counter()
        sol = simulate_mmg_3dof(basic, man, list(t), list(delta), list(nps), u0=float(ds.u[0]), ρ=rho,
                                t_eval=t, rtol=tol, atol=tol)
        wall = min(wall, time.perf_counter() - start)
    import xarray as xr

    u, vv, r, x, y, psi = sol.y[:6]
    command = rud.output("delta_command")
    peer = xr.Dataset({"x": ("time", x), "y": ("time", y), "psi": ("time", psi), "u": ("time", u),
                       "v": ("time", vv), command: ("time", ds[command].values)}, coords={"time": t})
    return peer, wall


def run_turning_benchmark(tol: float = 1e-8) -> dict[str, float]:
    """The KVLCC2 35 deg turn, 1000 s, at rtol = atol = tol: our compiled DOPRI5 (step control in C, FSAL,
    stops at the rudder-ramp breakpoints) and CVODES against shipmmg's scipy RK45, best of 5 each."""
    from ..analysis.manoeuvres import turning_indices
    from ..io.results import simulation_dataset

    print(f"\nKVLCC2 35 deg turning circle, 1000 s, rtol = atol = {tol:g}, outputs every 0.5 s")
    runs = {}
    for label, three in (("3 DOF (forcing)", True), ("6 DOF", False)):
        model = _turning_model(three)
        for solver in ("dopri5", "cvodes"):
            simulate(model, solver=solver, rtol=tol, atol=tol, progress=False)  # compile once
            wait_for_background_builds()
            results = [simulate(model, solver=solver, rtol=tol, atol=tol, progress=False) for _ in range(5)]
            # the states alone, as the peer computes (our wall time also evaluates ~100 output channels)
            runs[f"shipsym {label}, {solver}"] = (simulation_dataset(results[0]),
                                                  min(r.integration_time for r in results), results[0].steps,
                                                  min(r.wall_time for r in results))
    peer = "shipmmg 0.0.11 (scipy RK45)"
    try:
        ds, wall = _peer_turning(runs["shipsym 6 DOF, dopri5"][0], tol)
        runs[peer] = (ds, wall, 0, wall)
    except ImportError:
        print("  shipmmg not installed (pip install -e '.[bench]'): peer comparison skipped")
    L = _turning_model(False).scenario.vessel.particular("lpp", "vessel")
    print(f"  {'integration':<34}{'states [ms]':>12}{'+ outputs':>10}{'steps':>7}{'advance/L':>11}{'transfer/L':>12}"
          f"{'tact.diam/L':>13}")
    for label, (ds, wall, steps, total) in runs.items():
        ind = turning_indices(ds, L).values
        print(f"  {label:<34}{wall * 1e3:>12.2f}{total * 1e3:>10.2f}{steps or '':>7}{ind['advance']:>11.4f}"
              f"{ind['transfer']:>12.4f}{ind['tactical_diameter']:>13.4f}")
    out = {}
    if peer in runs:
        ratio = runs[peer][1] / runs["shipsym 3 DOF (forcing), dopri5"][1]
        ratio6 = runs[peer][1] / runs["shipsym 6 DOF, dopri5"][1]
        out = {"turning_speedup_3dof": ratio, "turning_speedup_6dof": ratio6}
        print(
            f"  speed-up over shipmmg: {ratio:.0f}x "
            f"(3 DOF; reference machine {REFERENCE['turning speed-up 3 DOF']:.0f}x), "
            f"{ratio6:.0f}x (6 DOF). shipmmg uses the older wake w_P = w_P0 exp(-4 beta_P^2), so about 1 % "
            "difference in the indices is expected"
        )
    return out


def run_sweep_benchmark(n_cases: int = 1000, dt: float = 0.5) -> dict[str, float]:
    """1000 turning circles (rudder 5–35 deg x speed) through one compiled CasADi map, 3 DOF via forcing."""
    import casadi as ca

    from ..analysis.equilibrium import self_propulsion_speed
    from ..analysis.indices import Dual, turning_values
    from ..errors import AnalysisError
    from ..solvers.rk4 import rk4_step

    model = _turning_model(True)
    p0 = model.parameter_values()
    n_speed = 10
    speeds = np.linspace(10, 16, n_speed) * 1852 / 3600
    angles = np.radians(np.linspace(5, 35, n_cases // n_speed))
    rpm = np.array([self_propulsion_speed(model, U) for U in speeds])
    P = np.tile(p0[:, None], (1, n_cases))
    S0 = np.tile(np.append(model.initial_state(p0), 0.0)[:, None], (1, n_cases))
    i_angle = model.parameters.index(model.first_force("rudder").parameter("command_angle"))
    i_speed = model.parameters.index(model.first_force("propeller").parameter("speed"))
    for k in range(n_cases):
        P[i_angle, k] = angles[k % len(angles)]
        P[i_speed, k] = rpm[k // len(angles)]
        S0[model.states.velocity.indices.start, k] = speeds[k // len(angles)]  # u
    every = int(round(2.0 / dt))
    n_out = int(round(1000.0 / (every * dt)))
    step = rk4_step(model)
    sa = ca.MX.sym("s", model.n_states + 1)
    t0, h, p = ca.MX.sym("t0"), ca.MX.sym("dt"), ca.MX.sym("p", len(p0))
    d = model.derived(p)
    inner = step.mapaccum("inner", every)
    s_in, d_in = ca.MX.sym("s", model.n_states + 1), ca.MX.sym("d", d.numel())
    macro = ca.Function("macro", [s_in, t0, h, p, d_in], [inner(s_in, t0, h, p, d_in)[:, -1]])
    S = macro.mapaccum("loop", n_out)(sa, t0, h, p, d)
    traj = ca.Function("trajectory", [sa, t0, h, p], [S[:model.n_states, :]])
    t_c = time.perf_counter()
    sweep = compile_functions([traj.map(n_cases)], "sweep")[f"map{n_cases}_trajectory"]
    t_compile = time.perf_counter() - t_c
    start = time.perf_counter()
    out = sweep(S0, 0.0, dt, P).full()
    wall = time.perf_counter() - start
    ns = model.n_states
    out = (
        out.reshape(ns, n_cases, n_out)
        if out.shape[1] == n_cases * n_out
        else out.reshape(ns, n_out, n_cases).transpose(0, 2, 1)
    )
    td = np.full(n_cases, np.nan)
    t_out = dt * every * np.arange(1, n_out + 1)
    t_exec = float(np.min(model.breakpoints(p0).full()))
    lpp = model.scenario.vessel.particular("lpp", "vessel")
    pos, vel = model.states.position.indices, model.states.velocity.indices
    for k in range(n_cases):  # the indices as `manoeuvre_indices` defines them, on this sweep's output grid
        rows = out[:, k, :]
        track = (rows[pos][0], rows[pos][1], model.heading(rows.T), rows[vel][0], rows[vel][1])  # indices.TRACK
        command = np.where(t_out >= t_exec, angles[k % len(angles)], 0.0)
        try:
            td[k] = turning_values(t_out, *(Dual.constant(v) for v in track), command, lpp)["tactical_diameter"].value
        except AnalysisError:
            pass  # not 180 deg in 1000 s
    print(f"\nsweep: {n_cases} turning circles (rudder 5–35 deg x {n_speed} speeds 10–16 kn), 1000 s each, "
          f"3 DOF via forcing, RK4 dt = {dt:g} s, one compiled map: {wall:.2f} s "
          f"(compile {t_compile:.1f} s; reference machine {REFERENCE['sweep s']:g} s); "
          f"{n_cases * n_out * every / wall:,.0f} RK4 steps/s")
    print(f"  tactical diameter / Lpp: {np.nanmin(td):.2f} (35 deg) … {np.nanmax(td):.2f}; "
          f"{int(np.isnan(td).sum())} cases do not reach 180 deg in 1000 s")
    return {"sweep_s": wall}


def run_batch_benchmark(n_cases: int = 1000) -> dict[str, float]:
    """1000 KVLCC2 35 deg turns (6 DOF; rudder area and Y'_v varied) by the batch integrator — DOPRI5 per case,
    the indices' events in the compiled code — against one adaptive turn run alone, per manoeuvre."""
    from ..analysis.batch import TurningBatch

    model = ShipModel(load_scenario(_scenario_path("kvlcc2_turning_35_stbd.yaml")))
    rng = np.random.default_rng(0)
    rows = np.column_stack([rng.uniform(60.0, 140.0, n_cases), rng.uniform(-0.35, -0.28, n_cases)])
    names = [model.first_force("rudder").parameter("area"), model.first_force("mmg_hull").parameter("Y_v")]
    print(f"\nbatch: {n_cases} KVLCC2 35 deg turning circles, 6 DOF, 1000 s each (rudder area 60–140 m², Y'_v), "
          "DOPRI5 per case, events in compiled code; against one adaptive turn alone (DOPRI5, best of 5)")
    print(f"  {'rtol = atol':<12}{'batch [s]':>10}{'per turn [ms]':>15}{'steps':>7}{'alone [ms]':>12}"
          f"{'alone, states [ms]':>20}{'ratio':>8}")
    out = {}
    for tol in (1e-8, 1e-6):
        batch = TurningBatch(model, rtol=tol, atol=tol)
        batch.run(names, rows[:2])  # compiled and loaded outside the timing
        result = batch.run(names, rows)
        simulate(model, rtol=tol, atol=tol, progress=False)
        alone = [simulate(model, rtol=tol, atol=tol, progress=False) for _ in range(5)]
        wall, states = min(r.wall_time for r in alone), min(r.integration_time for r in alone)
        per = result.wall_time / n_cases
        print(f"  {tol:<12g}{result.wall_time:>10.2f}{per * 1e3:>15.2f}{result.steps.mean():>7.0f}"
              f"{wall * 1e3:>12.2f}{states * 1e3:>20.2f}{per / wall:>8.2f}")
        out[f"batch_per_turn_ratio_{tol:g}"] = per / wall
    print("  goal: a batch's turn costs at most one turn run alone (ratio <= 1), 1000 turns under 1 s per core "
          f"(reference machine {REFERENCE['batch s']:g} s at 1e-6)")
    from ..analysis.batch import ZigzagBatch

    zz = ZigzagBatch(load_scenario(_scenario_path("kvlcc2_zigzag_10_stbd.yaml")), rtol=1e-6, atol=1e-6)
    zz.run(names, rows[:2])
    result = zz.run(names, rows)
    print(f"  {n_cases} 10/10 zig-zags, 900 s each, reversals located as events, rtol 1e-6: {result.wall_time:.2f} s "
          f"({result.wall_time / n_cases * 1e3:.2f} ms a zig-zag, {result.steps.mean():.0f} steps)")
    out["batch_zigzags_s"] = result.wall_time
    return out


def _timed_command(args: list[str], cache: Path) -> float:
    """Wall time of a shipsym command in a fresh interpreter with the given compile cache."""
    import sys

    return _best_command([sys.executable, "-m", "shipsym.cli", *args], cache, 1)


def _builds_settle(cache: Path, timeout: float = 600.0) -> None:
    """Wait until the background builds a command left have landed (their lock files are gone)."""
    deadline = time.monotonic() + timeout
    while list(cache.glob("*.building")) and time.monotonic() < deadline:
        time.sleep(0.5)


#: start-up goals, as ratios to `python -c "import casadi"` on the same machine (the figure: its extra time)
STARTUP_GOALS = {"import shipsym": 1.5, "shipsym --help": 1.5, "run --no-plot (warm)": 3.0, "figure (extra)": 1.0}


def _best_command(argv: list[str], cache: Path, repeat: int) -> float:
    """The best wall time of a command in fresh interpreters (the compile cache given), with Python's bytecode
    written and used as an installed package has it (pip compiles the libraries' at install; shipsym's own is
    written at its first import): an environment that turns bytecode off (PYTHONDONTWRITEBYTECODE, as CI
    machines often do) would time the compilation of every module of shipsym at every start instead."""
    import os
    import subprocess

    env = dict(os.environ, SHIPSYM_CACHE=str(cache))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        proc = subprocess.run(argv, env=env, capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(argv)} failed: {proc.stderr.strip()[-300:]}")
    return best


def run_startup_benchmark(quick: bool = False) -> dict[str, float]:
    """What a user waits for at the door, against `python -c "import casadi"` on this machine: importing
    shipsym, `shipsym --help`, a warm `shipsym run` of the KVLCC2 35° turn without and with its figure."""
    import sys
    import tempfile

    repeat = 2 if quick else 5
    turn = str(_scenario_path("kvlcc2_turning_35_stbd.yaml"))
    with tempfile.TemporaryDirectory() as tmp:
        cache, out = Path(tmp) / "cache", Path(tmp) / "turn.nc"
        run = [sys.executable, "-m", "shipsym.cli", "run", turn, "-o", str(out)]
        _best_command([*run, "--no-plot"], cache, 1)  # the compile cache filled: a warm start is timed
        _builds_settle(cache)
        times = {
            "python -c 'import casadi'": _best_command([sys.executable, "-c", "import casadi"], cache, repeat),
            "import shipsym": _best_command([sys.executable, "-c", "import shipsym"], cache, repeat),
            "shipsym --help": _best_command([sys.executable, "-m", "shipsym.cli", "--help"], cache, repeat),
            "run --no-plot (warm)": _best_command([*run, "--no-plot"], cache, repeat),
        }
        times["figure (extra)"] = max(_best_command(run, cache, repeat) - times["run --no-plot (warm)"], 0.0)
    base = times["python -c 'import casadi'"]
    print(f"\nstart-up (best of {repeat}, fresh interpreters), as multiples of python -c 'import casadi' "
          f"({base:.2f} s)")
    print(f"  {'':<28}{'time [s]':>10}{'ratio':>8}{'goal':>7}")
    results = {}
    for label, seconds in times.items():
        goal = STARTUP_GOALS.get(label)
        ratio = seconds / base
        verdict = "" if goal is None else ("" if ratio <= goal else "  over the goal")
        print(f"  {label:<28}{seconds:>10.2f}{ratio:>8.2f}{'' if goal is None else f'{goal:>7.1f}'}{verdict}")
        if goal is not None:
            results[f"startup {label} ratio"] = ratio
    return results


def run_cold_start_benchmark(quick: bool = False) -> dict[str, float]:
    """Every shipped scenario from an empty compile cache against the same run once its optimised build is
    cached: whole commands (interpreter start, model build, compilation, run, files), goal cold <= 2 warm + 3 s."""
    import tempfile

    from ..scenario.yamlfile import read_yaml

    root = scenarios_dir()
    files = sorted(root.glob("*.yaml"))
    # polar and captive files name a ship scenario (`ship:`) instead of being one
    ships = [p for p in files if not p.name.startswith("ocp_") and "ship" not in read_yaml(p.read_text())]
    runs = [["run", str(p), "--no-plot"] for p in ships]
    runs += [["ocp", str(p)] for p in files if p.name.startswith("ocp_")]
    if quick:  # the two whose compilation is long
        runs = [r for r in runs if "forced_heading_waves_free" in r[1] or r[0] == "ocp"]
    print("\ncold start: whole commands from an empty compile cache, then warm (goal: cold <= 2 x warm + 3 s)")
    print(f"  {'command':<52}{'cold [s]':>10}{'warm [s]':>10}{'goal [s]':>10}")
    worst = 0.0
    for args in runs:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "out.nc"
            cmd = [*args, "-o", str(out)]
            cold = _timed_command(cmd, Path(tmp) / "cache")
            _builds_settle(Path(tmp) / "cache")
            warm = _timed_command(cmd, Path(tmp) / "cache")
        goal = 2 * warm + 3
        worst = max(worst, cold / goal)
        label = f"shipsym {args[0]} {Path(args[1]).name}"
        print(f"  {label:<52}{cold:>10.1f}{warm:>10.1f}{goal:>10.1f}{'' if cold <= goal else '  over the goal'}")
    return {"cold_over_goal_worst": worst}
