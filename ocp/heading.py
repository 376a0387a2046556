"""Heading keeping by an optimal rudder: direct multiple shooting with CasADi Opti and IPOPT.

The dynamics are the very same symbolic ship model as the simulator's (`shipsym.model.ShipModel`), with
the rudder actuator in its `rate` form: the rudder angle delta is a state and its rate the control,
piecewise constant on each interval, so that the angle limit |delta| <= max_angle and the rate limit
|delta_dot| <= rate_limit are plain NLP bounds. The rudder angle command is then the piecewise-linear
delta(t). Each interval is integrated by `substeps` RK4 steps of the model's right-hand side.

    minimise  sum_k h [ w_heading ((psi_k - psi_ref) / 1 deg)^2 + w_rate (delta_dot_k / rate_limit)^2 ]

subject to the shooting constraints X_{k+1} = F(X_k, delta_dot_k), X_0 = initial state, and the bounds.
States are scaled for IPOPT. The initial guess comes from a simulation with a PID autopilot. By default
F and its Jacobian are generated C (cached), and IPOPT uses the Gauss-Newton Hessian of the
least-squares objective; `hessian: exact` uses CasADi's exact Lagrangian Hessian instead (evaluated by its
SX virtual machine: generated C for it is ~80 MB, too large to compile).
"""
from __future__ import annotations

import hashlib
import os
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from shipsym import AnalysisError, Scenario, ScenarioError, ShipModel, load_scenario, simulate
from shipsym.extend import (DEGREE, AutopilotCommand, LoopBuild, RateCommand, Rudder, check_stop, open_study_file,
                            result_attributes, rk4_steps)

#: the code that builds the interval map: its library's record names it, since the model's digest covers
#: shipsym's sources, not this package's (a changed interval map must not load a library of the old one)
INTERVAL_CODE = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:16]
#: servo of the autopilot run that makes the initial guess when the rudder's actuator is ideal
GUESS_SERVO_TIME_CONSTANT = 0.5  # s, full scale, assumed


#: the largest NLP the heading OCP builds: shooting nodes, and RK4 steps per interval (unrolled symbolically)
MAX_NODES = 20_000
MAX_SUBSTEPS = 100
#: the interval map's C is large (3.4 MB for the KVLCC2 with sails): -O1 builds it in a third of -O2's time
INTERVAL_FLAGS = ("-O1",)
#: threads that evaluate the interval map and its Jacobian in IPOPT's callbacks (the same numbers as one thread;
#: on two cores the interpreted solve of a cold cache takes 3.6 s instead of 5.3 s, the compiled one 1.2 s, not 1.3)
MAP_THREADS = max(1, min(8, os.cpu_count() or 1))


@dataclass(frozen=True)
class OCPSpec:
    """An OCP scenario: the ship scenario it optimises and the problem's settings (SI)."""

    name: str
    ship: Path
    horizon: float = 300.0
    interval: float = 1.0
    substeps: int = 2
    heading: float = 0.0
    w_heading: float = 1.0
    w_rate: float = 0.1
    compare: tuple[Path, ...] = ()
    text: str = ""
    max_iter: int = 300
    heading_tolerance: float | None = None  #: optional hard bound on |psi - psi_ref| [rad]
    hessian: str = "gauss-newton"  #: or "exact" (CasADi's exact Lagrangian Hessian, SX virtual machine)

    def check(self) -> None:
        """The horizon is a whole number of intervals (the shooting grid ends exactly at it)."""
        if self.horizon < self.interval:
            raise ScenarioError("ocp.horizon", f"{self.horizon:g} s is shorter than one interval ({self.interval:g} s)")
        n = round(self.horizon / self.interval)
        if n > MAX_NODES:
            raise ScenarioError("ocp.interval", f"{self.horizon:g} s in intervals of {self.interval:g} s is {n:,.0f} "
                                f"shooting nodes, more than {MAX_NODES:,} (an NLP of that size would not fit in memory "
                                "nor solve in a session): give a longer interval or a shorter horizon")
        if abs(n * self.interval - self.horizon) > 1e-9 * self.horizon:
            raise ScenarioError("ocp.horizon", f"{self.horizon:g} s is not a whole number of intervals of "
                                f"{self.interval:g} s: give {n * self.interval:g} s or another interval")
        if self.substeps > MAX_SUBSTEPS:
            raise ScenarioError("ocp.substeps", f"{self.substeps:,} RK4 steps per interval (unrolled in the NLP's "
                                f"expressions): more than {MAX_SUBSTEPS}; give a shorter interval instead")


def load_ocp_spec(path: str | Path) -> OCPSpec:
    """An OCP scenario file (see scenarios/ocp_heading_wind.yaml)."""
    path = Path(path)
    text, top, name = open_study_file(path, "OCP scenario")  # the guards of scenario files (duplicate keys, …)
    ship = top.path_to("ship")
    if not ship.is_file():
        raise ScenarioError("ship", f"no such scenario file: {ship}")
    o = top.node("ocp")
    settings = dict(
        name=name, ship=ship, horizon=o.quantity("horizon", "time", 300.0, positive=True),
        interval=o.quantity("interval", "time", 1.0, positive=True),
        substeps=int(o.number("substeps", 2, positive=True, integer=True)), heading=o.quantity("heading", "angle", 0.0),
        text=text, max_iter=int(o.number("max_iterations", 300, positive=True, integer=True)),
        # a band, not an equality: a zero tolerance makes the problem infeasible at the first node
        heading_tolerance=o.quantity("heading_tolerance", "angle", None, positive=True),
        hessian=o.string("hessian", "gauss-newton", choices=("gauss-newton", "exact")),
    )
    w = o.node("weights", {})
    settings.update(w_heading=w.number("heading", 1.0, positive=True),
                    w_rate=w.number("rudder_rate", 0.1, nonnegative=True))
    w.finish()
    o.finish()
    spec = OCPSpec(**settings, compare=tuple(Path(path.parent / c) for c in top.list("compare", [])))
    top.finish()
    spec.check()
    return spec


def rate_controlled(scenario: Scenario) -> tuple[Scenario, Rudder]:
    """A copy of the scenario whose rudder takes its rate as input (the OCP's actuator)."""
    for f in scenario.forces:
        if isinstance(f, Rudder):
            return scenario.with_force(f.with_command(RateCommand(0.0))), f
    raise ScenarioError("forces", "the OCP needs a rudder force model in the ship scenario")


def _state_scale(model: ShipModel) -> np.ndarray:
    scale = {"x": 1000, "y": 100, "z": 0.1, "qr": 1, "qi": 0.01, "qj": 0.01, "qk": 0.1, "u": 10, "v": 1, "w": 0.01,
             "p": 0.001, "q": 0.001, "r": 0.001}
    out = np.array([scale.get(n, 1.0) for n in model.state_names], dtype=float)
    out[model.states[model.first_force("rudder").state("delta")].index] = 0.1  # rad
    return out


def heading_error(psi, reference: float):
    """psi - reference wrapped into (-pi, pi]: headings are angles (360 deg is north)."""
    if isinstance(psi, (ca.SX, ca.MX, ca.DM)):
        return ca.atan2(ca.sin(psi - reference), ca.cos(psi - reference))
    return np.arctan2(np.sin(psi - reference), np.cos(psi - reference))


@dataclass
class OCPResult:
    t: np.ndarray  #: node times
    states: np.ndarray  #: (N + 1) x n_states
    rate: np.ndarray  #: N rudder rates [rad/s]
    success: bool
    status: str
    iterations: int
    solve_time: float
    objective: float
    model: ShipModel
    p: np.ndarray
    message: str = ""
    spec: "OCPSpec | None" = None  #: the OCP file it solved (names the result's attributes)

    def to_dataset(self):
        """The solution as an xarray Dataset on the node times (`ocp_dataset`): states, every output, the
        optimal rudder rate, with the result attributes of every shipsym result file."""
        if self.spec is None:
            raise AnalysisError("this OCPResult does not know its OCP file (spec): use ocp_dataset(res, spec)")
        return ocp_dataset(self, self.spec)

    def __repr__(self) -> str:
        """A summary of a few lines (the trajectories are in `states` and `rate`)."""
        return (f"OCPResult of {self.model.name}: {'solved' if self.success else 'FAILED'} ({self.status}) in "
                f"{self.iterations} iterations, {self.solve_time:.3g} s\n"
                f"  {len(self.t) - 1} intervals to t = {self.t[-1]:g} s, objective {self.objective:.6g}, "
                f"max |rudder rate| {np.degrees(np.max(np.abs(self.rate))):.3g} deg/s")

    def rudder_angle(self) -> np.ndarray:
        """The rudder angle delta at the nodes [rad] (the model's first rudder)."""
        return self.states[:, self.model.states[self.model.first_force("rudder").state("delta")].index]

    def psi(self) -> np.ndarray:
        """The heading at the nodes [rad], continuous in time as in every shipsym result (no 2 pi jumps)."""
        return self.model.heading(self.states)


class HeadingOCP:
    """The NLP of one ship scenario, built once; solve() may be called with other parameter values."""

    def __init__(self, scenario: Scenario, spec: OCPSpec, announce=None) -> None:
        self.spec = spec
        sc, self.rudder = rate_controlled(scenario)
        self.model = model = ShipModel(sc)
        self.N = N = int(round(spec.horizon / spec.interval))
        self.h = h = spec.horizon / N
        self.k_rate = model.parameters.index(self.rudder.parameter("command_rate"))
        self.i_delta = model.states[self.rudder.state("delta")].index
        ns, n_p = model.n_states, model.parameters.size
        # the interval map: `substeps` RK4 steps with the control in the rudder-rate parameter
        steps = rk4_steps(model, spec.substeps)
        x, u, t0 = ca.SX.sym("x", ns), ca.SX.sym("u"), ca.SX.sym("t0")
        P, d = ca.SX.sym("p", n_p), ca.SX.sym("d", model.derived.numel_out())
        Pu = ca.vertcat(P[: self.k_rate], u, P[self.k_rate + 1:])
        # an SX function: CasADi differentiates it exactly (constraint Jacobian and Lagrangian Hessian are
        # maps of its derivatives over the intervals, evaluated by CasADi's SX virtual machine)
        F = ca.Function("interval", [x, u, t0, P, d], [steps(x, t0, h, Pu, d)], {"cse": True})
        self.hessian = spec.hessian
        self.code = "interpreted (CasADi SX virtual machine)"
        if spec.hessian == "gauss-newton":
            # generated C for the interval map and its Jacobian, cached by source hash: IPOPT's constraints and
            # their Jacobian are maps of these compiled functions
            # IPOPT needs a handful of iterations: interpreted while the optimised build is not yet cached. The
            # library is recorded under the model's structure, the substeps and the interval (h is in the C): a
            # warm start loads it without differentiating F or generating its 3 MB of C
            ref = None if model.digest is None else (model.digest, "ocp_interval", INTERVAL_CODE, spec.substeps, h)
            build = None if ref is None else LoopBuild.recorded(ref, INTERVAL_FLAGS)
            if build is None:
                build = LoopBuild([F, F.jacobian()], "ocp_interval", announce=announce, flags=INTERVAL_FLAGS,
                                  quick="interpreted", ref=ref)
            F, self.code = build.get("interval"), build.code
        self.F = F
        self.scale = _state_scale(model)
        opti = self.opti = ca.Opti()
        Xs = opti.variable(ns, N + 1)
        self.U = opti.variable(1, N)
        self.X = ca.diag(self.scale) @ Xs
        self.Xs = Xs
        self.x0 = opti.parameter(ns)
        self.P = opti.parameter(n_p)
        self.D = opti.parameter(model.derived.numel_out())
        self.t0 = opti.parameter()
        self.rate_max = opti.parameter()
        self.angle_max = opti.parameter()
        tk = self.t0 + h * ca.DM(np.arange(N)).T
        nxt = self.F.map(N, "thread", MAP_THREADS)(self.X[:, :-1], self.U, tk, self.P, self.D)
        opti.subject_to((self.X[:, 0] - self.x0) / self.scale == 0)
        opti.subject_to(ca.diag(1 / self.scale) @ (self.X[:, 1:] - nxt) == 0)
        opti.subject_to(opti.bounded(-self.rate_max, self.U, self.rate_max))
        opti.subject_to(opti.bounded(-self.angle_max, self.X[self.i_delta, :], self.angle_max))
        psi = model.heading(self.X[:, 1:])
        if spec.heading_tolerance is not None:
            opti.subject_to(opti.bounded(-spec.heading_tolerance, heading_error(psi, spec.heading),
                                         spec.heading_tolerance))
        err = heading_error(psi, spec.heading) / DEGREE
        residual = ca.vertcat(
            ca.vec(np.sqrt(h * spec.w_heading) * err), ca.vec(np.sqrt(h * spec.w_rate) * self.U / self.rate_max)
        )
        J = ca.sumsqr(residual)
        opti.minimize(J)
        self.J = J
        options = {"print_time": False, "expand": False}
        if spec.hessian == "gauss-newton":
            # the objective is a sum of squares: its Gauss-Newton Hessian 2 J_r^T J_r stands for the Lagrangian's
            # (the constraints' curvature is left out; the converged solution satisfies the same KKT conditions)
            lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", opti.ng)
            Jr = ca.jacobian(residual, opti.x)
            options["hess_lag"] = ca.Function("hess_gauss_newton", [opti.x, opti.p, lam_f, lam_g],
                                              [ca.triu(2 * lam_f * ca.mtimes(Jr.T, Jr))])
        opti.solver("ipopt", options,
                    {"print_level": 0, "sb": "yes", "max_iter": spec.max_iter, "tol": 1e-8, "acceptable_tol": 1e-6,
                     "mu_strategy": "adaptive"})

    def initial_guess(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States and rudder rates at the nodes from a simulation with a PID heading autopilot."""
        autopilot = AutopilotCommand(self.spec.heading, kp=3.0, ki=0.0, kd=20.0)  # a PID that holds it roughly
        servo = self.rudder.inputs.T_servo or GUESS_SERVO_TIME_CONSTANT  # an ideal actuator cannot follow a PID
        sc = self.model.scenario.with_force(self.rudder.with_command(autopilot, servo))
        every = max(1, int(round(self.h / sc.simulation.dt)))
        sim = sc.simulation.replace(output_every=every, dt=self.h / every)
        m = ShipModel(sc.replace(simulation=sim))
        pg = m.parameter_values()
        for name, value in zip(self.model.parameters.names, p):
            if name in m.parameters.names:
                pg[m.parameters.index(name)] = value
        res = simulate(m, p=pg, t_end=sim.t_start + self.spec.horizon, progress=False)
        X = res.states[: self.N + 1, : self.model.n_states]
        U = np.clip(np.diff(X[:, self.i_delta]) / self.h, -self.rudder.inputs.rate, self.rudder.inputs.rate)
        return X, U

    def solve(self, p: np.ndarray | None = None) -> OCPResult:
        model = self.model
        p = model.parameter_values() if p is None else np.asarray(p, float)
        opti = self.opti
        x0 = model.initial_state(p)
        opti.set_value(self.x0, x0)
        opti.set_value(self.P, p)
        opti.set_value(self.D, model.derived(p).full().ravel())
        opti.set_value(self.t0, model.simulation.t_start)
        opti.set_value(self.rate_max, self.rudder.inputs.rate)
        opti.set_value(self.angle_max, self.rudder.inputs.max_angle)
        Xg, Ug = self.initial_guess(p)
        opti.set_initial(self.Xs, (Xg / self.scale).T)
        opti.set_initial(self.U, Ug)
        start = time.perf_counter()
        try:
            sol = opti.solve()
            value, success = sol.value, True
        except RuntimeError:
            check_stop()  # a signal that IPOPT reported as an exception of its own is a stop, not a failure
            value, success = opti.debug.value, False
        check_stop()
        wall = time.perf_counter() - start
        stats = opti.stats()
        X = np.array(value(self.X)).T
        U = np.atleast_1d(np.array(value(self.U)).ravel())
        res = OCPResult(
            t=model.simulation.t_start + self.h * np.arange(self.N + 1),
            states=X,
            rate=U,
            success=success and stats.get("success", False),
            status=stats.get("return_status", "unknown"),
            iterations=int(stats.get("iter_count", -1)),
            solve_time=wall,
            objective=float(value(self.J)),
            model=model,
            p=p,
            spec=self.spec,
        )
        if not res.success:
            res.message = self.diagnose(res)
        return res

    def diagnose(self, res: OCPResult) -> str:
        """Which constraint binds in a failed solve, in words."""
        tol = 1e-3
        at_angle = np.abs(res.states[:, self.i_delta]) >= self.rudder.inputs.max_angle * (1 - tol)
        at_rate = np.abs(res.rate) >= self.rudder.inputs.rate * (1 - tol)
        parts = [f"IPOPT: {res.status}"]
        if at_angle.any():
            parts.append(
                f"rudder angle limit ±{self.rudder.inputs.max_angle / DEGREE:.3g}° binds at {int(at_angle.sum())} of "
                f"{len(at_angle)} nodes (from t = {res.t[np.argmax(at_angle)]:.0f} s)"
            )
        if at_rate.any():
            parts.append(
                f"rudder rate limit ±{self.rudder.inputs.rate / DEGREE:.3g}°/s binds on {int(at_rate.sum())} intervals"
            )
        nxt = np.array([self.F(res.states[k], res.rate[k], res.t[k], res.p, self.model.derived(res.p)).full().ravel()
                        for k in range(self.N)])
        defect = np.max(np.abs((nxt - res.states[1:]) / self.scale))
        if defect > 1e-6:
            parts.append(f"the dynamics are not satisfied (largest scaled defect {defect:.2g})")
        parts.append(f"max |ψ − ψ_ref| = {np.max(np.abs(heading_error(res.psi(), self.spec.heading))) / DEGREE:.2f}°"
                     + (f" (bound {self.spec.heading_tolerance / DEGREE:g}°)" if self.spec.heading_tolerance else ""))
        return "; ".join(parts)


def solve_heading_ocp(spec: OCPSpec, overrides: dict[str, float] | None = None) -> OCPResult:
    """Build and solve the OCP of a spec, with parameter overrides (e.g. {'rudder.area': 100.0})."""
    ocp = HeadingOCP(load_scenario(spec.ship), spec)
    return ocp.solve(ocp.model.parameter_values(overrides))


def node_outputs(res: OCPResult) -> dict[str, np.ndarray]:
    """The model's output channels at the OCP nodes (rudder forces, Euler angles, …), by name."""
    model, ocp_rate = res.model, np.append(res.rate, res.rate[-1])
    k = model.parameters.index(model.first_force("rudder").parameter("command_rate"))
    P = np.tile(res.p[:, None], (1, len(res.t)))
    P[k, :] = ocp_rate
    Y = model.outputs.map(len(res.t))(res.t, res.states.T, P).full()
    return {c.name: Y[i] for i, c in enumerate(model.channels)}


def ocp_dataset(res: OCPResult, spec: OCPSpec):
    """The OCP solution as an xarray Dataset on the node times."""
    import xarray as xr

    model = res.model
    data = {
        n: ("time", res.states[:, i], {"units": u})
        for i, (n, u) in enumerate(zip(model.state_names, model.state_units))
    }
    outputs = node_outputs(res)  # once: every channel's values on the nodes
    for c in model.channels:
        data.setdefault(c.name, ("time", outputs[c.name], {"units": c.unit, "long_name": c.long_name}))
    data["rudder_rate"] = ("time", np.append(res.rate, np.nan), {"units": "rad/s", "long_name": "optimal rudder rate"})
    attrs = result_attributes("OCP", spec.name, spec.text, ship_scenario=model.scenario.text, ipopt_status=res.status,
                              iterations=res.iterations, solve_time_s=res.solve_time, objective=res.objective,
                              success=int(res.success))
    return xr.Dataset(data, coords={"time": ("time", res.t, {"units": "s"})}, attrs=attrs)
