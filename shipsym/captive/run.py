"""Running a captive-test programme: every test through one compiled RK4 loop, reduced to what a towing tank
reports.

The carriage applies the rig force tau_hat = T_tau_mu mu (at G, body axes). What the dynamometer gives,
once the model's own rigid-body inertia is taken off, is the hydrodynamic force on the model:
F = M_RB V_dot - C(V) V - tau_hat (Eq. 4 with the rig force moved across), i.e. hull, rudder, propeller and
added-mass (radiation) forces. It is reported at midship in body axes (N_m = N_G + x_G Y - y_G X) and made
non-dimensional as in the MMG standard method: X' = X / (1/2 rho L d U^2), N' = N / (1/2 rho L^2 d U^2).
Steady tests give the mean over the last half of the run; PMM tests the mean and the first-harmonic
components in phase with the oscillating velocity (v, r or u) and with its acceleration, over whole periods
after the transient.
"""
from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np
import xarray as xr

from ..core.dynamics import fictitious_force
from ..core.model import ShipModel
from ..errors import ForcingError, ScenarioError
from ..parallel import parallel_map
from ..solvers.base import TimeGrid
from ..solvers.rk4 import MAX_STEPS_PER_OUTPUT, RK4
from ..solvers.simulate import PreparedRun, prepare
from ..io.results import result_attributes
from .carriage import CARRIAGE, captive_scenario
from .programme import MEAN_FRACTION, CaptiveSpec, CaptiveTest, load_captive_spec
from ..names import EXTRA_FORCE, force_output_names, output_name, parameter_name

#: the time series kept for every test (model outputs and states), beside the hydrodynamic force
SERIES = ("x", "y", "psi", "u", "v", "r", "z", "theta", "phi")
FORCES = ("X", "Y", "N")


class CaptiveRig:
    """The programme's ship on the carriage, built once (per process), with what the reduction needs."""

    def __init__(self, spec: CaptiveSpec) -> None:
        self.spec = spec
        self.model = ShipModel(captive_scenario(spec.ship, spec.free, spec.rig))
        m = self.model
        p = m.parameter_values()
        M = m.rigid_mass(p).full()  # the tests do not change the mass
        self.mass = float(M[0, 0])
        V, V_dot = ca.SX.sym("V", 6), ca.SX.sym("V_dot", 6)
        #: (V, V_dot) -> M V_dot - C(V) V (Eqs. 4, 8): the model's own rigid-body inertia, which the rig force
        #: carries on top of the hydrodynamic force
        self.rigid_inertia = ca.Function("rigid_inertia", [V, V_dot], [
            ca.mtimes(ca.DM(M), V_dot) - fictitious_force(self.mass, ca.DM(M[3:, 3:]), V)])
        self.cog = np.array([p[k] for k in m.cog_indices])
        self.rudder = spec.ship.find_force("rudder")
        self.propeller = spec.ship.find_force("propeller")
        tests = spec.tests
        L = spec.length
        durations = [t.duration(L, spec.settle, spec.transient_periods, spec.periods) for t in tests]
        longest = int(np.argmax(durations))
        # one output step count for every test; the RK4 step divides each test's output step
        steps = np.ceil(durations[longest] / spec.samples / m.simulation.dt)
        if not np.isfinite(steps) or steps > MAX_STEPS_PER_OUTPUT:
            raise ScenarioError(f"tests[{longest}]", f"the {tests[longest].kind} test lasts {durations[longest]:.4g} s "
                                f"({durations[longest] * tests[longest].speed / L:.4g} ship lengths): {steps:.4g} RK4 "
                                f"steps of {m.simulation.dt:g} s between its {spec.samples} outputs, more than "
                                f"{MAX_STEPS_PER_OUTPUT:,}: check its frequency, carriage.speed and settle_lengths")
        self.every = max(1, int(steps))
        #: the programme's RK4 steps and a time estimate (s, one core; about 3e9 instructions/s assumed, four
        #: right-hand sides a step)
        self.steps = len(tests) * spec.samples * self.every
        self.estimated_time = self.steps * 4 * m.rhs_core.n_instructions() / 3e9

    def parameters(self, test: CaptiveTest) -> np.ndarray:
        m = self.model
        values = {parameter_name(CARRIAGE, k): v for k, v in test.carriage(self.spec.length).items()}
        rudder, propeller = m.control("rudder", "command_angle"), m.control("propeller", "speed")
        if rudder is not None:
            values[rudder.name] = test.rudder_angle
        if propeller is not None:
            values[propeller.name] = test.propeller_speed
        return m.parameter_values(values)

    def start(self, test: CaptiveTest) -> tuple[np.ndarray, np.ndarray]:
        """(p, s0) of a test; a carriage whose forces cannot achieve its motion is refused (Eq. 31)."""
        m = self.model
        p = self.parameters(test)
        s0 = m.initial_state(p)
        delta = m.states.of(self.rudder.name, "delta") if self.rudder is not None else None
        if delta is not None:
            s0[delta.index] = test.rudder_angle
        m.check_forcing(0.0, s0, p)
        return p, s0

    def loop(self, test: CaptiveTest) -> PreparedRun:
        """The prepared run of a test on its own time grid (one compiled RK4 loop serves every test)."""
        spec = self.spec
        h = test.duration(spec.length, spec.settle, spec.transient_periods, spec.periods) / spec.samples
        return prepare(self.model, solver=RK4(dt=h / self.every), grid=TimeGrid(0.0, h, spec.samples))

    def run(self, test: CaptiveTest) -> dict[str, np.ndarray]:
        """The time series of one test: times, states, outputs, accelerations and the hydrodynamic force at
        midship (F)."""
        m = self.model
        p, s0 = self.start(test)
        res = self.loop(test).run(p=p, s0=s0)
        S, Y, t = res.states, res.outputs, res.t
        V_dot = m.rhs.map(len(t))(t[None, :], S.T, p).full().T[:, m.states.velocity.indices]
        return {"t": t, "S": S, "Y": Y, "V_dot": V_dot, "p": p,
                "F": self.at_midship(self.hydrodynamic_force(S, Y, V_dot))}

    def hydrodynamic_force(self, S: np.ndarray, Y: np.ndarray, V_dot: np.ndarray) -> np.ndarray:
        """F = M V_dot - C(V) V - tau_hat at G (rows: samples, columns X … N)."""
        m = self.model
        tau_hat = np.column_stack([Y[:, m.channel_index(name)] for name in force_output_names(EXTRA_FORCE)])
        inertial = self.rigid_inertia.map(len(S))(S[:, m.states.velocity.indices].T, V_dot.T).full().T
        return inertial - tau_hat

    def at_midship(self, F: np.ndarray) -> np.ndarray:
        """X, Y, N at midship (the body origin is midship: the force moved from G)."""
        x_G, y_G = self.cog[0], self.cog[1]
        return np.column_stack([F[:, 0], F[:, 1], F[:, 5] + x_G * F[:, 1] - y_G * F[:, 0]])


def reference_signals(test: CaptiveTest, t: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit first-harmonic signals in phase with the PMM's oscillating velocity and with its acceleration."""
    w = test.omega(length)
    if test.kind == "pure_yaw":  # psi ~ psi_0 cos(w t): r ~ -sin, r_dot ~ -cos
        return -np.sin(w * t), -np.cos(w * t)
    return np.cos(w * t), -np.sin(w * t)  # y (x) = a sin(w t): v (u) ~ cos, acceleration ~ -sin


def harmonic(t: np.ndarray, f: np.ndarray, e: np.ndarray) -> float:
    """(2/T) integral of f e over the window (whole periods)."""
    return float(2 * np.trapezoid(f * e, t) / (t[-1] - t[0]))


def reduce_test(rig: CaptiveRig, test: CaptiveTest, series: dict[str, np.ndarray]) -> dict[str, float]:
    """The steady values of one test (SI, and non-dimensional X', Y', N')."""
    spec, m = rig.spec, rig.model
    t, S, Y, F = series["t"], series["S"], series["Y"], series["F"]
    rho = series["p"][m.environment_parameter("water_density")]
    L, d = spec.length, float(spec.ship.vessel.particulars["draught"])
    U = test.speed
    q = 0.5 * rho * L * d * U**2
    scale = np.array([q, q, q * L])
    out: dict[str, float] = {}
    channel = {ch.name: k for k, ch in enumerate(m.channels)}

    def col(name: str) -> np.ndarray:
        if name in m.state_names:
            return S[:, m.state_names.index(name)]
        return Y[:, channel[name]]

    extras = {"sinkage": "z", "trim": "theta", "heel": "phi"}
    if rig.rudder is not None:
        extras.update({"rudder_normal_force": rig.rudder.output("normal_force"),
                       "rudder_inflow_speed": rig.rudder.output("inflow_speed")})
    if rig.propeller is not None:
        extras.update({"propeller_thrust": rig.propeller.output("thrust"),
                       "propeller_surge_force": rig.propeller.output("X_P")})
    else:  # a towed model: no propeller force to take off the hull's
        out["propeller_surge_force"] = 0.0
    if test.pmm:
        period = 2 * np.pi / test.omega(L)
        window = t >= t[-1] - spec.periods * period - 1e-9 * period
        tw = t[window]
        e_v, e_a = reference_signals(test, tw, L)
        k = {"pure_sway": 1, "pure_surge": 0, "pure_yaw": 5}[test.kind]
        V = S[window][:, m.states.velocity.indices].copy()
        V[:, 1] -= rig.cog[0] * V[:, 5]  # sway at midship
        out["velocity_amplitude"] = harmonic(tw, V[:, k], e_v)
        out["acceleration_amplitude"] = harmonic(tw, series["V_dot"][window, k] -
                                                 (rig.cog[0] * series["V_dot"][window, 5] if k == 1 else 0.0), e_a)
        for j, c in enumerate(FORCES):
            out[f"{c}"] = float(np.mean(F[window, j]))
            out[f"{c}_in_phase"] = harmonic(tw, F[window, j], e_v)
            out[f"{c}_quadrature"] = harmonic(tw, F[window, j], e_a)
            out[f"{c}'"] = out[c] / scale[j]
        for key, name in extras.items():
            out[key] = float(np.mean(col(name)[window]))
        return out
    window = t >= t[-1] * (1 - MEAN_FRACTION)
    for j, c in enumerate(FORCES):
        out[c] = float(np.mean(F[window, j]))
        out[f"{c}'"] = out[c] / scale[j]
        # how steady the test was: the spread of the averaged part against the mean force's scale
        out[f"{c}_spread"] = float(np.ptp(F[window, j]) / scale[j])
    tau_hat = np.column_stack([Y[:, channel[output_name(EXTRA_FORCE, c)]] for c in FORCES])
    for j, c in enumerate(FORCES):
        out[f"rig_{c}"] = float(np.mean(tau_hat[window, j]))
    for key, name in extras.items():
        out[key] = float(np.mean(col(name)[window]))
    return out


@lru_cache(maxsize=2)
def _rig(path: str, mtime: float) -> CaptiveRig:
    return CaptiveRig(load_captive_spec(path))


def run_chunk(work: tuple[str, float, tuple[int, ...]]) -> list[tuple[dict[str, float], dict[str, np.ndarray]]]:
    """Some tests of a programme file (a picklable unit of work: the file is read in the worker)."""
    path, mtime, indices = work
    rig = _rig(path, mtime)
    return [_one(rig, rig.spec.tests[k]) for k in indices]


def _one(rig: CaptiveRig, test: CaptiveTest) -> tuple[dict[str, float], dict[str, np.ndarray]]:
    series = rig.run(test)
    return reduce_test(rig, test, series), series


def run_programme(spec: CaptiveSpec, *, workers: int = 2, dask_address: str | None = None,
                  progress=None, announce=None) -> xr.Dataset:
    """Run every test of a captive programme by the forcing method (the virtual towing tank).

    Parameters
    ----------
    spec : CaptiveSpec
        From `load_captive_spec`.
    workers : int
        Processes of the local pool.
    dask_address : str, optional
        A Dask scheduler instead.
    progress : callable, optional
        Called as tests finish.
    announce : callable, optional
        Hears the programme's size and time estimate before the tests run.

    Returns
    -------
    xarray.Dataset
        A ``test`` dimension (type, drift angle in rad, r', rudder angle in rad, speed in m/s) with the steady
        values (rig and hydrodynamic forces in N and N m, non-dimensional X', Y', N') and the time series
        (dims test, sample).
    """
    if not isinstance(spec, CaptiveSpec):
        raise ScenarioError("", f"run_programme: expected a CaptiveSpec (load_captive_spec(path)); got "
                                f"{type(spec).__name__}")
    n = len(spec.tests)
    rig = CaptiveRig(spec)
    check_programme(rig)
    if announce is not None:
        announce(f"{rig.steps:.3g} RK4 steps, about {rig.estimated_time / max(1, min(workers, n)):.2g} s on "
                 f"{max(1, min(workers, n))} worker(s)")
    if spec.path is not None and (workers > 1 or dask_address) and n > 1:
        rig.loop(spec.tests[0])  # compiles the loop once, into the cache the workers read
        chunks = np.array_split(np.arange(n), min(n, 4 * max(workers, 1)))
        mtime = spec.path.stat().st_mtime
        work = [(str(spec.path), mtime, tuple(int(k) for k in c)) for c in chunks if len(c)]
        sizes = np.cumsum([len(w[2]) for w in work])
        parts = parallel_map(
            run_chunk,
            work,
            dask_address=dask_address,
            workers=workers,
            progress=None if progress is None else lambda done, total: progress(int(sizes[done - 1]), n),
        )
        results = [r for part in parts for r in part]
    else:
        results = []
        for k, test in enumerate(spec.tests):
            results.append(_one(rig, test))
            if progress is not None:
                progress(k + 1, n)
    return captive_dataset(spec, rig, results)


def captive_dataset(spec: CaptiveSpec, rig: CaptiveRig,
                    results: list[tuple[dict[str, float], dict[str, np.ndarray]]]) -> xr.Dataset:
    tests = spec.tests
    keys = sorted({k for r, _ in results for k in r})
    data = {k: ("test", np.array([r.get(k, np.nan) for r, _ in results])) for k in keys}
    m = rig.model
    series = {}
    for name in SERIES:
        series[name] = (("test", "sample"), np.array([
            s["S"][:, m.state_names.index(name)] if name in m.state_names else s["Y"][:, m.channel_index(name)]
            for _, s in results]))
    for j, c in enumerate(FORCES):
        series[f"{c}_series"] = (("test", "sample"), np.array([s["F"][:, j] for _, s in results]))
    units = {"X": "N", "Y": "N", "N": "N*m", "sinkage": "m", "trim": "rad", "heel": "rad", "rudder_normal_force": "N",
             "rudder_inflow_speed": "m/s", "propeller_thrust": "N", "propeller_surge_force": "N"}
    ds = xr.Dataset(
        {**data, **series},
        coords={
            "test": np.arange(len(tests)),
            "type": ("test", [t.kind for t in tests]),
            "speed": ("test", [t.speed for t in tests], {"units": "m/s", "long_name": "carriage speed U"}),
            "drift_angle": (
                "test",
                [t.drift_angle for t in tests],
                {"units": "rad", "long_name": "drift angle beta at midship"},
            ),
            "yaw_rate": ("test", [t.yaw_rate for t in tests], {"units": "1", "long_name": "r' = r L / U"}),
            "rudder_angle": ("test", [t.rudder_angle for t in tests], {"units": "rad"}),
            "frequency": ("test", [t.frequency for t in tests], {"units": "1", "long_name": "w' = w L / U"}),
            "amplitude": (
                "test",
                [t.amplitude for t in tests],
                {"units": "m or rad", "long_name": "PMM amplitude (sway, surge: m; yaw: rad)"},
            ),
            "propeller_speed": ("test", [t.propeller_speed / (2 * np.pi) for t in tests], {"units": "1/s"}),
            "time": (("test", "sample"), np.array([s["t"] for _, s in results]), {"units": "s"}),
        },
    )
    for key in list(ds.data_vars):
        base = key.split("_")[0] if key[0] in "XYN" and not key.endswith("'") else key
        if key.endswith("'"):
            ds[key].attrs["units"] = "1"
        elif base in units:
            ds[key].attrs["units"] = units[base]
        elif key in units:
            ds[key].attrs["units"] = units[key]
    rudder = rig.rudder
    attrs = result_attributes("captive tests", spec.name, spec.text)
    attrs.update({
        "programme": spec.text,
        "ship_scenario": spec.ship.text, "lpp": spec.length, "draught": float(spec.ship.vessel.particulars["draught"]),
        "water_density": float(rig.model.parameter_values()[m.environment_parameter("water_density")]),
        "mass": rig.mass, "cog_x": rig.cog[0], "free_dofs": " ".join(spec.free) or "none",
        "reference_point": "midship (the body origin), body axes",
        "force_definition": "hydrodynamic force F = M_RB V_dot - C(V) V - tau_hat (rig force minus the rigid-body "
                            "inertia, sign as a force on the model)",
    })
    if rudder is not None:
        attrs.update({"rudder_area": rudder.inputs.geom["area"], "rudder_f_alpha": rudder.inputs.coef["f_alpha"],
                      "rudder_x_R": rudder.inputs.coef["x_R"]})
    ds.attrs.update(attrs)
    return ds


def check_programme(rig: CaptiveRig) -> None:
    """Refuse, before anything runs, a carriage whose forces cannot achieve the prescribed motion (Eq. 31)."""
    try:
        rig.start(rig.spec.tests[0])
    except ForcingError as exc:
        raise ScenarioError("carriage.rig" if rig.spec.rig else "carriage", str(exc)) from None



def steady_table(ds: xr.Dataset):
    """The steady values, one row per test (angles in degrees), as a pandas DataFrame (the CSV output)."""
    table = ds.drop_dims("sample").reset_coords().to_dataframe()
    for name in ("drift_angle", "rudder_angle"):
        table[name] = np.degrees(table[name])
    table = table.rename(columns={"drift_angle": "drift_angle [deg]", "rudder_angle": "rudder_angle [deg]"})
    first = ["type", "speed", "drift_angle [deg]", "yaw_rate", "rudder_angle [deg]", "frequency", "amplitude",
             "propeller_speed"]
    return table[first + [c for c in table.columns if c not in first]]
