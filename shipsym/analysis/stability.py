"""Exact linearisation about a steady state, its modes, course stability and spiral tests.

The linear state is e = (z, phi, theta, psi, u, v, w, p, q, r, force-model states): the horizontal position
is left out (calm water does not depend on it), the attitude is in Euler angles (the quaternion has one
redundant component). A = de_dot/de and B = de_dot/d(rudder command, propeller speed) come from CasADi's
exact derivatives of the model's own right-hand side.

Piecewise terms (the MMG rudder's flow-straightening gamma_R switches at beta_R = 0, the propeller wake at
beta_P = 0) make the straight course in calm water sit on a kink: there the derivative depends on the side.
`linearisations` then gives the two one-sided linearisations, each the exact Jacobian an infinitesimal
step (1e-7 of U and U/L) into that side: "starboard" (beta > 0, r > 0: the side a starboard turn lives on)
and "port".

Course stability (3 DOF, rudder fixed): the sway-yaw block of the linear damping D = M_T dV_dot/dV at G
(hull, rudder, propeller and the centripetal terms) gives the MMG criterion C' = Y'_v N'_r - N'_v Y'_r
(non-dimensional by 1/2 rho L d U^n; stable when C' > 0), and the transfer function
r/delta = K (1 + T3 s) / ((1 + T1 s)(1 + T2 s)) gives the Nomoto indices (first order: T = T1 + T2 - T3).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..core.model import ShipModel
from ..errors import AnalysisError, ScenarioError
from ..forces.rudder import ConstantCommand
from ..scenario.spec import Scenario
from ..names import state_variable_name
from .equilibrium import Equilibrium, SteadyProblem, attitude_state, course_rate_of

RIGID_STATES = ("z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
#: which degree of freedom each rigid-body linear state belongs to (for naming modes)
STATE_DOF = {"z": "heave", "w": "heave", "phi": "roll", "p": "roll", "theta": "pitch", "q": "pitch",
             "psi": "yaw", "r": "yaw", "u": "surge", "v": "sway"}
DOF_ORDER = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Dieudonné spirals of `analyse_stability`: rudder steps of 1 deg, DIEUDONNE_FINE_STEP within ±DIEUDONNE_FINE_RANGE
#: (deg), each angle held DIEUDONNE_HOLD_LENGTHS ship lengths (L/U)
DIEUDONNE_FINE_STEP, DIEUDONNE_FINE_RANGE, DIEUDONNE_HOLD_LENGTHS = 0.25, 2.0, 90.0
#: relative size of the one-sided step into a side of a kink (of U for v, of U/L for r)
SIDE_STEP = 1e-7
#: one-sided Jacobians that differ by more than this (relative) mean the point sits on a kink
KINK_TOLERANCE = 1e-5


@dataclass(frozen=True)
class Mode:
    """An eigenvalue of A, named by the degree of freedom (or model state) that participates most."""

    eigenvalue: complex
    name: str
    participation: dict[str, float]  #: normalised participation factors |l_k r_k| of the states, summing to 1

    @property
    def growth_rate(self) -> float:
        return float(self.eigenvalue.real)

    @property
    def time_to_double(self) -> float:
        """ln 2 / Re(lambda) for a growing mode (inf otherwise)."""
        return float(np.log(2) / self.growth_rate) if self.growth_rate > 0 else np.inf

    @property
    def time_to_halve(self) -> float:
        return float(np.log(2) / -self.growth_rate) if self.growth_rate < 0 else np.inf

    @property
    def period(self) -> float:
        return float(2 * np.pi / abs(self.eigenvalue.imag)) if self.eigenvalue.imag != 0 else np.inf

    @property
    def damping_ratio(self) -> float:
        return float(-self.eigenvalue.real / abs(self.eigenvalue)) if self.eigenvalue != 0 else 0.0


@dataclass(frozen=True)
class CourseStability:
    """The 3-DOF sway-yaw analysis (rudder fixed): linear derivatives, C', Nomoto indices."""

    derivatives: dict[str, float]  #: Y'_v, Y'_r, N'_v, N'_r at G (rudder, propeller, centripetal term included)
    C_prime: float
    K: float  #: 1/s
    T1: float  #: s
    T2: float  #: s
    T3: float  #: s
    length: float
    speed: float

    @property
    def stable(self) -> bool:
        return self.C_prime > 0

    @property
    def T(self) -> float:
        """First-order Nomoto time constant T1 + T2 - T3."""
        return self.T1 + self.T2 - self.T3

    def nondimensional(self) -> dict[str, float]:
        """K' = K L/U and T' = T U/L (first and second order)."""
        L, U = self.length, self.speed
        return {"K'": self.K * L / U, "T'": self.T * U / L, "T1'": self.T1 * U / L, "T2'": self.T2 * U / L,
                "T3'": self.T3 * U / L}


@dataclass(frozen=True, repr=False)
class Linearisation:
    """A = de_dot/de and B = de_dot/du about a steady state (on one side of a kink, or smooth)."""

    equilibrium: Equilibrium
    side: str  #: "smooth", "starboard" or "port"
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    modes: tuple[Mode, ...]
    course: CourseStability | None = field(default=None)

    @property
    def stable(self) -> bool:
        """No growing mode (a neutral heading mode, Re = 0, counts as stable)."""
        return all(m.growth_rate <= 1e-12 * max(1.0, np.max(np.abs(self.A))) for m in self.modes)

    def __repr__(self) -> str:
        """A summary of at most 10 lines (`report()` gives every mode)."""
        growing = [m for m in self.modes if m.growth_rate > 0]
        lines = [f"Linearisation of {self.equilibrium.model.name} ({self.side}): {len(self.states)} states, "
                 f"{len(self.inputs)} inputs, {'stable' if self.stable else 'UNSTABLE'}"]
        lines += [f"  growing mode {m.name}: eigenvalue {m.eigenvalue:.4g} 1/s, doubles in {m.time_to_double:.4g} s"
                  for m in growing[:5]]
        if self.course is not None:
            verdict = "course-stable" if self.course.stable else "course-unstable"
            lines.append(f"  C' = {self.course.C_prime:.4g} ({verdict}), Nomoto K = {self.course.K:.4g} 1/s, "
                         f"T = {self.course.T:.4g} s")
        return "\n".join(lines[:10])

    def to_dataset(self):
        """A, B and the modes as an xarray Dataset (state and input coordinates), with the attributes every
        result file carries."""
        import xarray as xr

        from ..io.results import result_attributes

        model = self.equilibrium.model
        ev = np.array([m.eigenvalue for m in self.modes])
        data = {"A": (("state", "state_from"), self.A, {"long_name": "d e_dot / d e"}),
                "B": (("state", "input"), self.B, {"long_name": "d e_dot / d u"}),
                "eigenvalue_real": ("mode", ev.real, {"units": "1/s"}),
                "eigenvalue_imag": ("mode", ev.imag, {"units": "rad/s"})}
        coords = {"state": list(self.states), "state_from": list(self.states), "input": list(self.inputs),
                  "mode": [m.name for m in self.modes]}
        attrs = result_attributes("linearisation", model.name, model.scenario.text, side=self.side,
                                  stable=int(self.stable))
        if self.course is not None:
            attrs.update({"C_prime": self.course.C_prime, "nomoto_K": self.course.K, "nomoto_T": self.course.T})
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def report(self) -> str:
        lines = [f"  linearisation ({self.side}): {len(self.states)} states, "
                 f"{'stable' if self.stable else 'UNSTABLE'}",
                 f"    {'mode':<22}{'eigenvalue [1/s]':>26}{'double/halve [s]':>18}{'period [s]':>12}"]
        for m in self.modes:
            ev = f"{m.eigenvalue.real:.5g}" + (f" {m.eigenvalue.imag:+.4g}j" if m.eigenvalue.imag else "")
            t2 = m.time_to_double if m.growth_rate > 0 else m.time_to_halve
            tag = "x2 " if m.growth_rate > 0 else "/2 "
            lines.append(f"    {m.name:<22}{ev:>26}{(tag + f'{t2:.4g}') if np.isfinite(t2) else 'neutral':>18}"
                         f"{m.period:>12.4g}")
        if self.course is not None:
            c = self.course
            d = ", ".join(f"{k} {v:.5g}" for k, v in c.derivatives.items())
            nd = c.nondimensional()
            K_nd, T_nd = nd["K'"], nd["T'"]
            lines += [f"    sway-yaw derivatives at G (rudder fixed): {d}",
                      f"    course-stability criterion C' = {c.C_prime:.4g} "
                      f"({'course-stable' if c.stable else 'course-UNSTABLE'}, C' > 0 is stable)",
                      f"    Nomoto: K = {c.K:.4g} 1/s (K' {K_nd:.4g}), T = {c.T:.4g} s "
                      f"(T' {T_nd:.4g}); second order T1 {c.T1:.4g} s, T2 {c.T2:.4g} s, "
                      f"T3 {c.T3:.4g} s"]
        return "\n".join(lines)


class LinearModel:
    """The linear-state right-hand side e_dot(e, p) of a model and its exact Jacobians, built once."""

    def __init__(self, model: ShipModel, t: float | None = None) -> None:
        if model.layout is not None:
            raise AnalysisError("a stability analysis needs the free ship: this scenario forces "
                                f"{', '.join(model.forced_dofs)} (remove the forcing)")
        self.model = model
        self.t = model.simulation.t_end if t is None else t
        states = model.states
        self.states = RIGID_STATES + model.state_names[states.internal.indices]
        #: model state -> the force model it belongs to (modes of a model's states are named by the model)
        self.owners = {state_variable_name(f.name, n): f.name for f in model.forces for n in f.state_names}
        self.inputs = tuple(c.name for c in (model.control("rudder", "command_angle"),
                                             model.control("propeller", "speed")) if c is not None)
        n_int = states.internal.size
        e, p = ca.SX.sym("e", 10 + n_int), ca.SX.sym("p", model.parameters.size)
        s, rates = attitude_state(model, e[0], e[1], e[2], e[3], e[4:10], e[10:], p)
        s_dot = model.rhs(self.t, s, p)
        e_dot = ca.vertcat(s_dot[states.index_of("z")], rates[3:6], s_dot[states.velocity.indices],
                           s_dot[states.internal.indices])
        u_index = [model.parameters.index(n) for n in self.inputs]
        B = ca.jacobian(e_dot, p)[:, u_index] if u_index else ca.SX(e_dot.numel(), 0)
        self.function = ca.Function("linear", [e, p], [e_dot, ca.jacobian(e_dot, e), B], ["e", "p"],
                                    ["e_dot", "A", "B"])

    def state_of(self, eq: Equilibrium) -> np.ndarray:
        """The linear state e of a steady state."""
        states = self.model.states
        return np.concatenate([[eq.s[states.index_of("z")], eq["phi"], eq["theta"], eq["psi"]],
                               eq.s[states.velocity.indices], eq.s[states.internal.indices]])

    def states_of(self, S: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """The linear states e of a run's states S and outputs Y (rows: samples)."""
        ch, states = self.model.channel_index, self.model.states
        return np.column_stack([S[:, states.index_of("z")], Y[:, ch("phi")], Y[:, ch("theta")], Y[:, ch("psi")],
                                S[:, states.velocity.indices], S[:, states.internal.indices]])

    def jacobians(self, e: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        _, A, B = self.function(e, p)
        return A.full(), B.full()


def with_fixed_rudder(scenario: Scenario, angle: float | None = None) -> Scenario:
    """The scenario with its rudder held at a constant command angle (rad; default: the angle its command
    settles at, e.g. a step's, else 0): what a linearisation with the rudder as an input, and the spiral
    tests, need."""
    rudder = scenario.find_force("rudder")
    if rudder is None:
        raise AnalysisError("the course-stability analysis needs a rudder model")
    if angle is None:
        angle = float(getattr(rudder.inputs.command, "value", 0.0))
    return scenario.with_force(rudder.with_command(ConstantCommand(angle)))


def _length(model: ShipModel) -> float:
    particulars = model.scenario.vessel.particulars
    if "lpp" not in particulars:
        raise AnalysisError("the stability analysis needs the ship's length: give vessel.particulars.lpp")
    return float(particulars["lpp"])


def side_step(eq: Equilibrium, length: float) -> np.ndarray:
    """A step into the starboard side (beta > 0, r > 0) of a kink, in the linear state."""
    U = float(np.hypot(eq["u"], eq["v"]))
    d = np.zeros(len(eq.s) - 3)
    d[5] = -SIDE_STEP * U  # v < 0: drift angle beta = -atan(v/u) > 0
    d[9] = SIDE_STEP * U / length
    return d


def linearisations(eq: Equilibrium, linear: LinearModel | None = None) -> tuple[Linearisation, ...]:
    """The exact linearisation about a steady state.

    Parameters
    ----------
    eq : Equilibrium
        The steady state (`solve_equilibrium`).
    linear : LinearModel, optional
        A linear model of the same ship already built.

    Returns
    -------
    tuple of Linearisation
        One, or the two one-sided ones (starboard, port) on a kink of the model (the MMG gamma_R and the
        propeller wake at beta = 0): A and B (SI, per s), the modes, and the course-stability analysis.
    """
    if not isinstance(eq, Equilibrium):
        raise AnalysisError(f"linearisations: expected an Equilibrium (solve_equilibrium(model)); got "
                            f"{type(eq).__name__}")
    linear = LinearModel(eq.model) if linear is None else linear
    L = _length(eq.model)
    e0 = linear.state_of(eq)
    d = side_step(eq, L)
    (A_s, B_s), (A_p, B_p) = linear.jacobians(e0 + d, eq.p), linear.jacobians(e0 - d, eq.p)
    # compared in state scales (lengths by L, speeds by U, rates by U/L) so that units do not weigh
    U = max(float(np.hypot(eq["u"], eq["v"])), 1e-3)
    scale = np.array([L, 1, 1, 1, U, U, U, U / L, U / L, U / L] + [1.0] * (len(e0) - 10))
    scaled = lambda A: A * scale[None, :] / scale[:, None]  # noqa: E731
    jump = np.max(np.abs(scaled(A_s) - scaled(A_p))) / max(np.max(np.abs(scaled(A_s))), 1e-300)
    if jump < KINK_TOLERANCE:
        A, B = linear.jacobians(e0, eq.p)
        return (_linearisation(eq, linear, "smooth", A, B, e0),)
    return (_linearisation(eq, linear, "starboard", A_s, B_s, e0 + d),
            _linearisation(eq, linear, "port", A_p, B_p, e0 - d))


def _linearisation(eq: Equilibrium, linear: LinearModel, side: str, A: np.ndarray, B: np.ndarray,
                   e: np.ndarray) -> Linearisation:
    return Linearisation(eq, side, linear.states, linear.inputs, A, B, modes(A, linear.states, linear.owners),
                         course_stability(eq, linear, e))


def modes(A: np.ndarray, states: tuple[str, ...], owners: dict[str, str] | None = None) -> tuple[Mode, ...]:
    """Eigenvalues of A, each named by the DOF (or the force model whose states) with the largest participation
    factor; `owners` maps model states to their model's name. Real parts at round-off of the largest
    eigenvalue are zero (a neutral mode: the heading in calm water)."""
    lam, R = np.linalg.eig(A)
    try:
        Lft = np.linalg.inv(R)
    except np.linalg.LinAlgError:
        Lft = np.linalg.pinv(R)
    neutral = 1e-12 * max(float(np.max(np.abs(lam))), 1e-300)
    owners = owners or {}
    out = []
    for k in np.argsort(-lam.real):
        part = np.abs(Lft[k, :] * R[:, k])
        part = part / max(part.sum(), 1e-300)
        groups: dict[str, float] = {}
        for name, value in zip(states, part):
            key = STATE_DOF.get(name, owners.get(name, name))
            groups[key] = groups.get(key, 0.0) + float(value)
        ranked = sorted(groups, key=groups.get, reverse=True)
        # a coupled mode (the course mode: sway and yaw) is named by both
        top = ranked[:2] if len(ranked) > 1 and groups[ranked[1]] >= 0.5 * groups[ranked[0]] else ranked[:1]
        name = "-".join(sorted(top, key=lambda g: DOF_ORDER.index(g) if g in DOF_ORDER else len(DOF_ORDER)))
        real = 0.0 if abs(lam[k].real) < neutral else float(lam[k].real)
        out.append(Mode(complex(real, float(lam[k].imag)), name, {s: float(v) for s, v in zip(states, part)}))
    return tuple(out)


def course_stability(eq: Equilibrium, linear: LinearModel, e: np.ndarray) -> CourseStability | None:
    """The sway-yaw analysis (rudder fixed) at linear state e; None without a rudder."""
    model = eq.model
    rudder = model.find_force("rudder")
    if rudder is None:
        return None
    A, _ = linear.jacobians(e, eq.p)
    M = model.mass_matrix(eq.p).full()
    sy = [5, 9]  # v, r in e
    D = M[np.ix_([1, 5], range(6))] @ A[np.ix_([4, 5, 6, 7, 8, 9], sy)]
    M_sy = M[np.ix_([1, 5], [1, 5])]
    # the rudder angle itself as the input: its actuator state, or (ideal actuator) its command
    delta_state = state_variable_name(rudder.name, "delta")
    if rudder.inputs.T_servo > 0 and delta_state in linear.states:
        b = M[[1, 5], :] @ A[4:10, linear.states.index(delta_state)]
    else:
        _, B = linear.jacobians(e, eq.p)
        b = M[[1, 5], :] @ B[4:10, linear.inputs.index(rudder.parameter("command_angle"))]
    L = _length(model)
    draught = model.scenario.vessel.particulars.get("draught")
    if draught is None:
        raise AnalysisError("the course-stability criterion needs vessel.particulars.draught")
    rho = eq.p[model.environment_parameter("water_density")]
    U = float(np.hypot(eq["u"], eq["v"]))
    q = 0.5 * rho * L * draught * U
    derivatives = {"Y'_v": D[0, 0] / q, "Y'_r": D[0, 1] / (q * L), "N'_v": D[1, 0] / (q * L),
                   "N'_r": D[1, 1] / (q * L**2)}
    C = derivatives["Y'_v"] * derivatives["N'_r"] - derivatives["N'_v"] * derivatives["Y'_r"]
    a = np.linalg.solve(M_sy, D)
    bv, br = np.linalg.solve(M_sy, b)
    det, tr = np.linalg.det(a), np.trace(a)
    numerator = a[1, 0] * bv - a[0, 0] * br
    K = numerator / det
    T3 = br / numerator
    # T1, T2: roots of T^2 - (T1 + T2) T + T1 T2 with T1 + T2 = -tr/det, T1 T2 = 1/det
    roots = np.roots([1.0, tr / det, 1.0 / det])
    T1, T2 = sorted(roots.real, reverse=True)
    return CourseStability(derivatives, float(C), float(K), float(T1), float(T2), float(T3), L, U)


@dataclass(frozen=True)
class Spiral:
    """A spiral test: rudder angle (rad) against the steady course rate psi_dot (rad/s), in test order."""

    kind: str  #: "dieudonne" (rudder steps, simulated) or "reverse" (course rate given, rudder solved)
    rudder: np.ndarray
    course_rate: np.ndarray
    length: float
    speed: float  #: the approach speed (straight course) that makes r' non-dimensional

    @property
    def loop_width(self) -> float:
        """Width of the hysteresis loop in rudder angle (rad); 0 for a course-stable ship.

        Dieudonné: the rudder angles at which psi_dot changes sign going down and coming back up. Reverse:
        the largest fall of the rudder angle towards larger course rates (the S-curve's unstable branch)."""
        if self.kind == "reverse":
            order = np.argsort(self.course_rate)
            d = self.rudder[order]
            return float(max(0.0, np.max(np.maximum.accumulate(d) - d)))
        half = int(np.argmin(self.rudder))
        down, up = (self.rudder[:half + 1], self.course_rate[:half + 1]), (self.rudder[half:], self.course_rate[half:])
        return float(max(0.0, _sign_change(*up) - _sign_change(*down)))

    @property
    def rates_nondimensional(self) -> np.ndarray:
        """r' = psi_dot L / U, with U the approach speed (the same for every point of both tests)."""
        return self.course_rate * self.length / self.speed


def _sign_change(rudder: np.ndarray, rate: np.ndarray) -> float:
    """The rudder angle where the course rate first changes sign (linear between the two test points)."""
    change = np.nonzero(np.sign(rate[1:]) != np.sign(rate[:-1]))[0]
    if not len(change):
        raise AnalysisError("the spiral's course rate never changes sign: widen its rudder range")
    k = change[0]
    return float(rudder[k] + (rudder[k + 1] - rudder[k]) * rate[k] / (rate[k] - rate[k + 1]))


def reverse_spiral(model: ShipModel, rates_nondimensional: np.ndarray, *, speed: float | None = None,
                   p: np.ndarray | None = None) -> Spiral:
    """Bech's reverse spiral from steady states: for each r' the rudder angle that holds that turn
    (continuation outwards from the straight course, each solve warm-started from its neighbour)."""
    problem = SteadyProblem(model, ("rudder",))
    straight = problem.solve(p)
    L = _length(model)
    U = float(np.hypot(straight["u"], straight["v"])) if speed is None else speed
    rates = np.asarray(rates_nondimensional, float) * U / L
    delta = np.empty_like(rates)
    name = next(k for k in straight.solved)
    for sign in (1, -1):
        guess = straight
        for k in (np.argsort(rates) if sign > 0 else np.argsort(-rates)):
            if sign * rates[k] < 0:
                continue
            guess = problem.solve(p, course_rate=float(rates[k]), guess=guess)
            delta[k] = guess.solved[name]
    return Spiral("reverse", delta, rates, L, U)


def dieudonne_angles(largest: float, fine: float, step: float) -> np.ndarray:
    """Rudder angles of a Dieudonné spiral: +largest down to -largest and back, finer within ±fine."""
    outer = np.arange(largest, fine - 1e-12, -max(step * 4, step))
    inner = np.arange(fine, -1e-12, -step)
    half = np.unique(np.concatenate([outer, inner]))[::-1]
    down = np.concatenate([half, -half[::-1][1:]])
    return np.concatenate([down, down[::-1][1:]])


def dieudonne_spiral(model: ShipModel, angles: np.ndarray, *, hold: float, dt: float, speed: float,
                     p: np.ndarray | None = None) -> Spiral:
    """Dieudonné's spiral, simulated: the rudder held at each angle in turn for `hold` seconds, starting
    from the steady turn at the first angle; the course rate at the end of each hold. One compiled RK4 loop
    serves every hold (the rudder angle is a parameter). `speed`: the approach speed for r'."""
    from ..solvers.base import TimeGrid
    from ..solvers.rk4 import RK4
    from ..solvers.simulate import prepare

    p = model.parameter_values() if p is None else np.array(p, float)
    rudder = model.first_force("rudder")
    k_angle = model.parameters.index(rudder.parameter("command_angle"))
    L = _length(model)
    run = prepare(model, solver=RK4(dt=dt), grid=TimeGrid.between(0.0, hold, hold))
    p[k_angle] = angles[0]
    start = SteadyProblem(model).solve(p)  # the steady turn at the first angle
    s = start.s
    rates = np.empty(len(angles))
    for k, angle in enumerate(angles):
        p[k_angle] = angle
        s = run.run(p=p, s0=s).states[-1]
        rates[k] = course_rate_of(model, s, p)
    return Spiral("dieudonne", np.asarray(angles, float), rates, L, speed)


def linear_response(lin: Linearisation, du: np.ndarray, times: np.ndarray) -> np.ndarray:
    """e(t) - e_eq of the linearised model after a step du of its inputs at t = 0 (exact, by the
    exponential of the augmented matrix); rows: times, columns: lin.states."""
    from scipy.linalg import expm

    n = lin.A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = lin.A, lin.B @ np.asarray(du, float)
    return np.array([expm(M * t)[:n, n] for t in times])


def modal_amplitude(lin: Linearisation, mode: Mode, de: np.ndarray) -> np.ndarray:
    """The amplitude of one (real) mode in departures de from the steady state (rows: samples, columns:
    lin.states): its left eigenvector applied to them, which isolates it from every other mode."""
    lam, R = np.linalg.eig(lin.A)
    k = int(np.argmin(np.abs(lam - mode.eigenvalue)))
    left = np.linalg.inv(R)[k]
    return (np.asarray(de) @ left).real


def exponential_growth_rate(t: np.ndarray, y: np.ndarray) -> float:
    """lambda of the least-squares fit y ~ a + b exp(lambda t) (1/s)."""
    from scipy.optimize import least_squares

    t = np.asarray(t, float) - t[0]
    span = max(t[-1], 1e-300)

    def residual(x: np.ndarray) -> np.ndarray:
        basis = np.column_stack([np.ones_like(t), np.exp(x[0] * t)])
        coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
        return basis @ coef - y

    return float(least_squares(residual, [1.0 / span]).x[0])


@dataclass(frozen=True)
class StabilityAnalysis:
    """What `shipsym stability` computes: the steady state, its linearisations, and the spiral tests."""

    equilibrium: Equilibrium
    linearisations: tuple[Linearisation, ...]
    reverse: Spiral | None = None
    dieudonne: Spiral | None = None

    def report(self) -> str:
        lines = [self.equilibrium.report()]
        if len(self.linearisations) > 1:
            lines.append("  the straight course sits on a kink of the model (MMG gamma_R, propeller wake at beta = 0): "
                         "one-sided linearisations to starboard (beta, r > 0) and to port")
        lines += [lin.report() for lin in self.linearisations]
        for spiral, what in ((self.reverse, "reverse spiral (steady states, rudder solved for each r')"),
                             (self.dieudonne, "Dieudonné spiral (simulated rudder steps)")):
            if spiral is not None:
                lines.append(f"  {what}: hysteresis loop width {np.degrees(spiral.loop_width):.3g} deg")
        return "\n".join(lines)


def check_spiral_options(scenario: Scenario, spiral_range: float, hold: float | None) -> None:
    """Refuse a spiral range beyond the rudder's limit (or not positive) and a hold that is not positive."""
    rudder = scenario.find_force("rudder")
    largest = rudder.inputs.max_angle if rudder is not None else np.pi
    if not 0 < spiral_range <= largest:
        raise ScenarioError("spiral_range", f"expected an angle in (0, {np.degrees(largest):.3g}] deg (the "
                                            f"rudder's limit); got {np.degrees(spiral_range):.3g} deg")
    if hold is not None and not hold > 0:
        raise ScenarioError("hold", f"expected a positive time; got {hold:g} s")


def analyse_stability(scenario: Scenario, *, solve: tuple[str, ...] = ("rudder",), speed: float | None = None,
                      spiral: bool = False, spiral_range: float = np.radians(10), hold: float | None = None
                      ) -> StabilityAnalysis:
    """The steady state, its linearisations and optionally the spiral tests.

    Parameters
    ----------
    scenario : Scenario
        The ship; its rudder is held at a constant angle.
    solve : tuple of str
        Controls solved for the steady state (default the rudder).
    speed : float, optional
        Target speed, m/s (with the propeller speed solved).
    spiral : bool
        Also the reverse spiral (steady states over the yaw rates of the Dieudonné steps) and Dieudonné's
        (simulated rudder steps in 1 deg steps, 0.25 deg within 2 deg).
    spiral_range : float
        Largest rudder angle of the Dieudonné steps, rad.
    hold : float, optional
        Time each step is held, s (default 90 L/U).

    Returns
    -------
    StabilityAnalysis
        ``equilibrium``, ``linearisations``, ``reverse`` and ``dieudonne`` (spirals, rudder angles in rad);
        ``report()`` is what ``shipsym stability`` prints.
    """
    if not isinstance(scenario, Scenario):
        raise AnalysisError(
            f"analyse_stability: expected a Scenario (load_scenario(path)); got {type(scenario).__name__}"
        )
    if spiral:
        check_spiral_options(scenario, spiral_range, hold)
    model = ShipModel(with_fixed_rudder(scenario))
    eq = SteadyProblem(model, solve, speed=speed is not None).solve(speed=speed)
    model_p = eq.p  # the rudder held at the solved angle (and the solved propeller speed) from now on
    lins = linearisations(eq)
    if not spiral:
        return StabilityAnalysis(eq, lins)
    L = _length(model)
    U = float(np.hypot(eq["u"], eq["v"]))
    hold = DIEUDONNE_HOLD_LENGTHS * L / U if hold is None else hold
    dt = model.simulation.dt
    hold = dt * np.ceil(hold / dt)
    angles = np.radians(dieudonne_angles(np.degrees(spiral_range), DIEUDONNE_FINE_RANGE, DIEUDONNE_FINE_STEP))
    dieu = dieudonne_spiral(model, angles, hold=hold, dt=dt, speed=U, p=model_p)
    r_max = float(np.max(np.abs(dieu.rates_nondimensional)))
    rev = reverse_spiral(model, np.linspace(-r_max, r_max, 81), p=model_p)
    return StabilityAnalysis(eq, lins, rev, dieu)
