"""Many turning circles in one compiled call: DOPRI5 with its own error control per case, and the turning
indices' events found inside the compiled code.

Each case (one parameter vector) carries its own time, step, state and first stage; one call of the compiled
function makes `ATTEMPTS` step attempts for every case (a finished case's attempts are skipped branches).
Per case, an attempt stops exactly at the model's breakpoints (the step command, the end of an ideal rudder
ramp: kinks of the right-hand side), restarting the first stage on the new side. After each accepted step the
heading change since the rudder execute (the first breakpoint, as the step command's time) is accumulated,
and when it passes 90° or 180° the crossing is located on the step's continuous extension (regula falsi on
x(t + theta h)), where the advance, transfer and tactical diameter are taken. The speed ratio is the final
speed over the speed at the execute.

Differences from `manoeuvre_indices` on a run's output grid: the events here are located on the dense output,
not by linear interpolation between outputs 0.5 s apart (about 1e-4 Lpp in the distances).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from ..core.kinematics import yaw_angle
from ..core.model import ShipModel
from ..errors import AnalysisError, DivergenceError
from ..solvers.compiled import compile_functions
from ..solvers.dopri5 import attempt_function, inside_segment
from .indices import (HEADING_CHANGE_90, HEADING_CHANGE_180, TURNING_EVENTS, TURNING_INDICES, ZIGZAG_INDICES, across,
                      along)

#: step attempts per call for every case
ATTEMPTS = 64
#: regula-falsi iterations locating an event on a step's continuous extension
EVENT_ITERATIONS = 6
#: the accumulated events per case: executed, psi0, x0, y0, speed0, dpsi, found90, t90, along90, across90,
#: found180, t180, across180
N_EVENTS = 13


def _dense(x, r2, r3, r4, r5, theta):
    """The DOPRI5 continuous extension x(t + theta h) (dopri5.f's contd5)."""
    return x + theta * (r2 + (1 - theta) * (r3 + theta * (r4 + (1 - theta) * r5)))


def _wrap(a):
    return ca.atan2(ca.sin(a), ca.cos(a))


def _falsi(g, ga, gb, iterations: int = EVENT_ITERATIONS):
    """theta in [0, 1] where g changes sign, g(0) = ga and g(1) = gb of opposite signs (regula falsi)."""
    a, b = 0.0, 1.0
    for _ in range(iterations):
        m = a - ga * (b - a) / (gb - ga)
        gm = g(m)
        left = gm * ga < 0
        b, gb, a, ga = ca.if_else(left, m, b), ca.if_else(left, gm, gb), ca.if_else(left, a, m), \
            ca.if_else(left, ga, gm)
    return a - ga * (b - a) / (gb - ga)


def event_function(model: ShipModel, locate_events: bool = True) -> ca.Function:
    """(ev, t, h, x, record, accepted, t_exec, sign, lpp) -> ev: the events of one attempt (with
    `locate_events` False, the heading change is accumulated but no crossing is located: the attempts that
    cross nothing take that cheaper branch)."""
    ns = model.n_states
    pos, att, vel = model.states.position.indices, model.states.attitude.indices, model.states.velocity.indices
    ev = ca.SX.sym("ev", N_EVENTS)
    t, h, accepted = ca.SX.sym("t"), ca.SX.sym("h"), ca.SX.sym("accepted")
    x = ca.SX.sym("x", ns)
    r = ca.SX.sym("r", 4 * ns)  # r2 … r5 of the accepted step
    t_exec, sign, lpp = ca.SX.sym("t_exec"), ca.SX.sym("sign"), ca.SX.sym("lpp")
    r2, r3, r4, r5 = (r[k * ns:(k + 1) * ns] for k in range(4))
    x_new = x + r2
    t_new = t + h
    psi = lambda s: yaw_angle(s[att] / ca.norm_2(s[att]))  # noqa: E731
    speed = lambda s: ca.norm_2(s[vel][:2])  # noqa: E731
    executed, psi0, x0, y0, speed0, dpsi = ev[0], ev[1], ev[2], ev[3], ev[4], ev[5]
    tol = 1e-9 * ca.fmax(1.0, ca.fabs(t_exec))
    # the rudder execute: the accepted step that ends at t_exec (the integration stops there)
    now_exec = ca.logic_and(accepted > 0, ca.logic_and(executed < 0.5, t_new >= t_exec - tol))
    psi0_n = ca.if_else(now_exec, psi(x_new), psi0)
    x0_n = ca.if_else(now_exec, x_new[pos][0], x0)
    y0_n = ca.if_else(now_exec, x_new[pos][1], y0)
    speed0_n = ca.if_else(now_exec, speed(x_new), speed0)
    counting = ca.logic_and(accepted > 0, executed > 0.5)
    step_dpsi = sign * _wrap(psi(x_new) - psi(x))
    dpsi_n = ca.if_else(counting, dpsi + step_dpsi, dpsi)
    out = [ca.if_else(now_exec, 1, executed), psi0_n, x0_n, y0_n, speed0_n, dpsi_n]
    c0, s0 = ca.cos(psi0), ca.sin(psi0)

    def locate(level):
        """theta in [0, 1] where the heading change passes `level` within the step."""
        g = lambda th: dpsi + sign * _wrap(psi(_dense(x, r2, r3, r4, r5, th)) - psi(x)) - level  # noqa: E731
        return _falsi(g, dpsi - level, dpsi_n - level)

    if not locate_events:
        out += [ev[k] for k in range(6, N_EVENTS)]
        return ca.Function("turn_events_none", [ev, t, h, x, r, accepted, t_exec, sign, lpp], [ca.vertcat(*out)],
                           {"cse": True})
    for level, first in zip(TURNING_EVENTS, (6, 10)):
        found = ev[first]
        crossing = ca.logic_and(counting, ca.logic_and(found < 0.5, dpsi_n >= level))
        theta = locate(level)
        xe = _dense(x, r2, r3, r4, r5, theta)
        dx, dy = xe[pos][0] - x0, xe[pos][1] - y0
        along_, across_ = along(dx, dy, c0, s0), across(dx, dy, c0, s0, sign)
        out.append(ca.if_else(crossing, 1, found))
        out.append(ca.if_else(crossing, t + theta * h - t_exec, ev[first + 1]))
        if first == 6:
            out += [ca.if_else(crossing, along_ / lpp, ev[8]), ca.if_else(crossing, across_ / lpp, ev[9])]
        else:
            out.append(ca.if_else(crossing, across_ / lpp, ev[12]))
    return ca.Function("turn_events", [ev, t, h, x, r, accepted, t_exec, sign, lpp], [ca.vertcat(*out)],
                       {"cse": True})


def crossing_due(model: ShipModel) -> ca.Function:
    """(ev, x, record, accepted, sign) -> 1 if the attempt's step crosses 90 or 180 deg not yet found."""
    ns = model.n_states
    att = model.states.attitude.indices
    ev, x, r = ca.SX.sym("ev", N_EVENTS), ca.SX.sym("x", ns), ca.SX.sym("r", 4 * ns)
    accepted, sign = ca.SX.sym("accepted"), ca.SX.sym("sign")
    psi = lambda s: yaw_angle(s[att] / ca.norm_2(s[att]))  # noqa: E731
    dpsi_n = ev[5] + sign * _wrap(psi(x + r[:ns]) - psi(x))
    due = ca.logic_and(ca.logic_and(accepted > 0, ev[0] > 0.5),
                       ca.logic_or(ca.logic_and(ev[6] < 0.5, dpsi_n >= HEADING_CHANGE_90),
                                   ca.logic_and(ev[10] < 0.5, dpsi_n >= HEADING_CHANGE_180)))
    return ca.Function("crossing_due", [ev, x, r, accepted, sign], [due])


def refuse_initial_state_parameters(model: ShipModel, names: Sequence[str], p0: np.ndarray, why: str) -> None:
    """Refuse, naming it, a parameter whose change moves the initial state (which is computed from the
    parameters, not integrated or differentiated): `why` says what that would break."""
    s0 = model.initial_state(p0)
    for name in names:
        k = model.parameters.index(name)
        probe = p0.copy()
        probe[k] += 1e-6 * max(1.0, abs(probe[k]))
        if not np.array_equal(model.initial_state(probe), s0):
            raise AnalysisError(f"{name} changes the initial state ({why})")


def zigzag_command(scenario):
    """The scenario's rudder's zig-zag command, or None."""
    from ..forces.rudder import ZigzagCommand

    rudder = scenario.find_force("rudder")
    command = rudder.inputs.command if rudder is not None else None
    return command if isinstance(command, ZigzagCommand) else None


def first_stage_function(model: ShipModel) -> ca.Function:
    """(fresh, t, x, k, t_start, t_stop, p) -> k1: the first stage on the segment's own side (after a breakpoint,
    an event or at the start), only then evaluated (a conditional: the generated C takes one branch), else k,
    the last stage of the step before (FSAL)."""
    ns = model.n_states
    t, x, k, a, b = ca.MX.sym("t"), ca.MX.sym("x", ns), ca.MX.sym("k", ns), ca.MX.sym("a"), ca.MX.sym("b")
    p = ca.MX.sym("p", model.parameters.size)
    keep = ca.Function("keep", [t, x, k, a, b, p], [k])
    refresh = ca.Function("refresh", [t, x, k, a, b, p],
                          [model.rhs_core(inside_segment(t, a, b), x, p, model.derived(p))])
    return ca.Function.conditional("first_stage", [keep], refresh)


def segment(stops, t, tol, t0=-1e300):
    """[t_start, t_stop]: the stops (breakpoints, the end) around t (t_start at least t0)."""
    t_stop = ca.mmin(ca.if_else(stops > t + tol, stops, 1e300))
    t_start = ca.fmax(ca.mmax(ca.if_else(stops <= t + tol, stops, -1e300)), t0)
    return t_start, t_stop


def batch_attempt_function(model: ShipModel, t_end: float) -> ca.Function:
    """One attempt of one case, its segment between breakpoints found from its parameters: (c, p, rtol, atol,
    t_exec, sign, lpp) -> c, with c = [t, h, x, k1, fresh, events, accepted steps]."""
    ns = model.n_states
    step = attempt_function(model)
    events = ca.Function.conditional("turn_events_maybe", [event_function(model, False)], event_function(model))
    due = crossing_due(model)
    n_c = 2 + 2 * ns + 1 + N_EVENTS + 1  # [t, h, x, k1, fresh, events, accepted steps]
    c = ca.MX.sym("c", n_c)
    p = ca.MX.sym("p", model.parameters.size)
    rtol, atol, t_exec, sign, lpp = (ca.MX.sym(n) for n in ("rtol", "atol", "t_exec", "sign", "lpp"))
    d = model.derived(p)
    t, h, x, k1, fresh = c[0], c[1], c[2:2 + ns], c[2 + ns:2 + 2 * ns], c[2 + 2 * ns]
    ev, steps = c[3 + 2 * ns:3 + 2 * ns + N_EVENTS], c[-1]
    tol = 1e-12 * max(1.0, t_end)
    t_start, t_stop = segment(ca.vertcat(model.breakpoints(p), t_end), t, tol)
    k1 = first_stage_function(model)(fresh > 0.5, t, x, k1, t_start, t_stop, p)
    c_next, record = step(ca.vertcat(t, h, x, k1), t_start, t_stop, p, d, rtol, atol)
    accepted = record[0] > 0.5
    landed = ca.logic_and(accepted, ca.fabs(c_next[0] - t_stop) <= tol)
    # record = [status, t, h, x, r2, r3, r4, r5] (zero but the status for a rejected attempt)
    r = record[3 + ns:3 + 5 * ns]
    ev_next = events(due(ev, x, r, accepted, sign), ev, t, record[2], x, r, accepted, t_exec, sign, lpp)
    attempt = ca.Function("attempt", [c, p, rtol, atol, t_exec, sign, lpp],
                          [ca.vertcat(c_next, ca.if_else(landed, 1, 0), ev_next, steps + accepted)])
    skip = ca.Function("skip", [c, p, rtol, atol, t_exec, sign, lpp], [c])
    maybe = ca.Function.conditional("maybe_attempt", [skip], attempt)
    running = t_end - t - tol > 0
    return ca.Function("batch_attempt", [c, p, rtol, atol, t_exec, sign, lpp],
                       [maybe(running, c, p, rtol, atol, t_exec, sign, lpp)])


@dataclass(frozen=True)
class BatchResult:
    """The turning indices of each case (rows in the order of the parameter rows; NaN: not reached), and how
    the batch ran."""

    names: tuple[str, ...]
    rows: np.ndarray
    indices: np.ndarray  #: cases x labels
    labels: tuple[str, ...]  #: the indices' names (TURNING_INDICES or ZIGZAG_INDICES)
    steps: np.ndarray  #: accepted steps per case
    calls: int
    wall_time: float  #: s, the compiled calls
    code: str

    def __getitem__(self, index: str) -> np.ndarray:
        return self.indices[:, self.labels.index(index)]


class TurningBatch:
    """The compiled batch of a turning-circle model: `run(names, rows)` gives the indices of every row."""

    def __init__(self, model: ShipModel, batch: int = 250, rtol: float | None = None, atol: float | None = None,
                 compiled: bool = True) -> None:
        if model.has_discrete:
            raise AnalysisError("the batch integrates turning circles: this model has switching logic (a zig-zag)")
        rudder = model.find_force("rudder")
        if rudder is None or not len(model.breakpoints(model.parameter_values()).full()):
            raise AnalysisError("the batch needs a turning circle: a rudder with a step command (its time is the "
                                "execute)")
        self.model, self.batch = model, batch
        sim = model.simulation
        self.t0, self.t_end = sim.t_start, sim.t_end
        self.rtol = sim.rtol if rtol is None else rtol
        self.atol = sim.atol if atol is None else atol
        self.lpp = model.scenario.vessel.particular("lpp", "vessel")
        self.command = model.control("rudder", "command_angle")
        self.indices = TURNING_INDICES
        one = batch_attempt_function(model, self.t_end)
        loop = one.mapaccum("batch_attempts", ATTEMPTS)
        c = ca.MX.sym("c", one.size1_in(0))
        p = ca.MX.sym("p", model.parameters.size)
        scalars = [ca.MX.sym(n) for n in ("rtol", "atol", "t_exec", "sign", "lpp")]
        per_case = ca.Function("turn_case", [c, p, *scalars], [loop(c, p, *scalars)[:, -1]])
        fn = per_case.map(batch)
        self.ns = model.n_states
        self.n_c = one.size1_in(0)
        built = compile_functions([fn], "turning_batch") if compiled else {fn.name(): fn}
        self.fn = built[fn.name()]
        self.code = "compiled" if built[fn.name()] is not fn else "interpreted"

    def run(self, names: Sequence[str], rows: np.ndarray, max_calls: int = 10_000) -> BatchResult:
        """The indices of each row of parameter values (SI, in the order of `names`)."""
        model = self.model
        rows = np.atleast_2d(np.asarray(rows, dtype=float))
        index = [model.parameters.index(n) for n in names]
        p0 = model.parameter_values()
        P = np.repeat(p0[:, None], len(rows), axis=1)
        P[index, :] = rows.T
        refuse_initial_state_parameters(model, names, p0, "the batch starts every case from one")
        s0 = model.initial_state(p0)
        breaks = np.array([model.breakpoints(P[:, i]).full().ravel() for i in range(len(rows))])
        t_exec = breaks.min(axis=1)
        sign = np.sign(P[self.command.index, :]) if self.command else np.ones(len(rows))
        sign[sign == 0] = 1.0
        first = min(1e-3 * (self.t_end - self.t0), float(t_exec.min()) - self.t0)
        out = np.full((len(rows), len(TURNING_INDICES)), np.nan)
        steps = np.zeros(len(rows), dtype=int)
        calls, wall = 0, 0.0
        for start in range(0, len(rows), self.batch):
            sl = slice(start, min(start + self.batch, len(rows)))
            n = sl.stop - sl.start
            C = np.zeros((self.n_c, self.batch))
            C[0], C[1], C[2:2 + self.ns] = self.t0, first, s0[:, None]
            C[2 + 2 * self.ns] = 1.0  # the first stage to compute
            Pb = np.repeat(P[:, sl][:, :1], self.batch, axis=1)
            Pb[:, :n] = P[:, sl]
            te = np.full(self.batch, t_exec[sl][0])
            te[:n] = t_exec[sl]
            sg = np.full(self.batch, sign[sl][0])
            sg[:n] = sign[sl]
            args = (ca.DM(self.rtol), ca.DM(self.atol), ca.DM(te).T, ca.DM(sg).T, ca.DM(self.lpp))
            while True:
                tic = time.perf_counter()
                C = np.array(self.fn(C, Pb, *args))
                wall += time.perf_counter() - tic
                calls += 1
                if not np.all(np.isfinite(C[:, :n])):
                    bad = int(np.argmax(~np.all(np.isfinite(C[:, :n]), axis=0)))
                    raise DivergenceError(f"case {start + bad}: the batch's integration is not finite")
                if np.all(C[0, :n] >= self.t_end - 1e-9 * max(1.0, self.t_end)):
                    break
                if calls > max_calls:
                    raise DivergenceError(f"the batch took more than {max_calls * ATTEMPTS:,} attempts per case")
            ev = C[3 + 2 * self.ns:3 + 2 * self.ns + N_EVENTS, :n]
            steps[sl] = C[-1, :n]
            vel = model.states.velocity.indices
            final = np.hypot(C[2 + vel.start, :n], C[2 + vel.start + 1, :n])
            found90, found180 = ev[6] > 0.5, ev[10] > 0.5
            out[sl, 0] = np.where(found90, ev[8], np.nan)
            out[sl, 1] = np.where(found90, ev[9], np.nan)
            out[sl, 2] = np.where(found180, ev[12], np.nan)
            out[sl, 3] = np.where(found90, ev[7], np.nan)
            out[sl, 4] = np.where(found180, ev[11], np.nan)
            out[sl, 5] = final / ev[4]
        return BatchResult(tuple(names), rows, out, TURNING_INDICES, steps, calls, wall, self.code)


# -- zig-zags: the reversals located as events ------------------------------------------------------------------

def _heading_rate(model: ShipModel, s):
    """d psi / dt from the body rates and the Euler angles: (q sin phi + r cos phi) / cos theta."""
    from ..core.kinematics import euler_angles

    att, vel = model.states.attitude.indices, model.states.velocity.indices
    e = euler_angles(s[att] / ca.norm_2(s[att]))
    w = s[vel]
    return (w[4] * ca.sin(e[0]) + w[5] * ca.cos(e[0])) / ca.cos(e[1])


def zigzag_step_function(model: ShipModel) -> ca.Function:
    """After one attempt: (z, t, h, x, record, accepted, t_exec, switch, psi_init, first) -> (z, t, x, fresh),
    z = [sign, reversals, executed, psi0, ext1, ext2, speed0]: a reversal inside the step cuts it there (the state on
    the continuous extension), flips the command's sign and restarts the first stage; the heading's extremes
    between reversals are located where d psi / dt = 0."""
    ns = model.n_states
    att = model.states.attitude.indices
    vel = model.states.velocity.indices
    z, t, h, accepted = ca.SX.sym("z", 7), ca.SX.sym("t"), ca.SX.sym("h"), ca.SX.sym("accepted")
    x, r = ca.SX.sym("x", ns), ca.SX.sym("r", 4 * ns)
    t_exec, switch, psi_init, first = (ca.SX.sym(n) for n in ("t_exec", "switch", "psi_init", "first"))
    r2, r3, r4, r5 = (r[k * ns:(k + 1) * ns] for k in range(4))
    psi = lambda s: yaw_angle(s[att] / ca.norm_2(s[att]))  # noqa: E731
    dense = lambda th: _dense(x, r2, r3, r4, r5, th)  # noqa: E731
    sign, reversals, executed, psi0, ext1, ext2 = (z[k] for k in range(6))
    x_new, t_new = x + r2, t + h
    tol = 1e-9 * ca.fmax(1.0, ca.fabs(t_exec))
    ok = accepted > 0
    now_exec = ca.logic_and(ok, ca.logic_and(executed < 0.5, t_new >= t_exec - tol))
    running = ca.logic_and(ok, executed > 0.5)
    # the reversal: sign * (psi - psi_init) reaches the switching heading
    g = lambda th: sign * _wrap(psi(dense(th)) - psi_init) - switch  # noqa: E731
    g0, g1 = sign * _wrap(psi(x) - psi_init) - switch, sign * _wrap(psi(x_new) - psi_init) - switch
    reverse = ca.logic_and(running, ca.logic_and(g0 < 0, g1 >= 0))
    theta_rev = ca.if_else(reverse, _falsi(g, g0, g1), 1.0)
    x_end, t_end_step = dense(theta_rev), t + theta_rev * h
    # the heading change since the execute, and its extreme within the (cut) step
    rel = lambda s: first * _wrap(psi(s) - psi0)  # noqa: E731
    rate = lambda th: _heading_rate(model, dense(th * theta_rev))  # noqa: E731
    q0, q1 = rate(0.0), rate(1.0)
    peak = ca.logic_and(q0 * q1 < 0, running)
    theta_peak = ca.if_else(peak, _falsi(rate, q0, q1), 1.0) * theta_rev
    candidates = ca.vertcat(rel(x_end), ca.if_else(peak, rel(dense(theta_peak)), rel(x_end)))
    ext1_n = ca.if_else(ca.logic_and(running, reversals == 1), ca.fmax(ext1, ca.mmax(candidates)), ext1)
    ext2_n = ca.if_else(ca.logic_and(running, reversals == 2), ca.fmax(ext2, ca.mmax(-candidates)), ext2)
    z_next = ca.vertcat(ca.if_else(now_exec, first, ca.if_else(reverse, -sign, sign)),
                        reversals + ca.if_else(reverse, 1, 0), ca.if_else(now_exec, 1, executed),
                        ca.if_else(now_exec, psi(x_new), psi0), ext1_n, ext2_n,
                        ca.if_else(now_exec, ca.norm_2(x_new[vel][:2]), z[6]))
    fresh = ca.logic_or(now_exec, reverse)
    return ca.Function("zigzag_step", [z, t, h, x, r, accepted, t_exec, switch, psi_init, first],
                       [z_next, t_end_step, x_end, fresh], {"cse": True})


class ZigzagBatch:
    """The compiled batch of a zig-zag: `run(names, rows)` gives the first and second overshoots of each row.

    The scenario's zig-zag command becomes a constant command whose angle the batch sets — 0 before the
    execute, then ± the zig-zag's angle, reversed at the located events — with the scenario's rudder servo."""

    def __init__(self, scenario, batch: int = 250, rtol: float | None = None, atol: float | None = None,
                 compiled: bool = True) -> None:
        from ..forces.rudder import ConstantCommand

        command = zigzag_command(scenario)
        if command is None:
            raise AnalysisError("the zig-zag batch needs a rudder with a zigzag command")
        self.zigzag = command
        forces = tuple(f.with_command(ConstantCommand(0.0)) if f.kind == "rudder" else f for f in scenario.forces)
        model = ShipModel(scenario.replace(forces=forces))
        self.model, self.batch = model, batch
        sim = model.simulation
        self.t0, self.t_end = sim.t_start, sim.t_end
        self.rtol = sim.rtol if rtol is None else rtol
        self.atol = sim.atol if atol is None else atol
        self.k_cmd = model.control("rudder", "command_angle").index
        self.lpp = scenario.vessel.particular("lpp", "vessel")
        self.indices = ZIGZAG_INDICES
        ns = self.ns = model.n_states
        step = attempt_function(model)
        after = zigzag_step_function(model)
        n_c = 2 + 2 * ns + 1 + 7 + 1  # [t, h, x, k1, fresh, z, accepted steps]
        c = ca.MX.sym("c", n_c)
        p = ca.MX.sym("p", model.parameters.size)
        rtol_, atol_, t_exec, angle, switch, psi_init, first = (ca.MX.sym(n) for n in (
            "rtol", "atol", "t_exec", "angle", "switch", "psi_init", "first"))
        t, h, x, k1, fresh = c[0], c[1], c[2:2 + ns], c[2 + ns:2 + 2 * ns], c[2 + 2 * ns]
        z, steps = c[3 + 2 * ns:10 + 2 * ns], c[-1]
        unit = np.zeros(model.parameters.size)
        unit[self.k_cmd] = 1.0
        p_eff = p + ca.DM(unit) * (z[0] * z[2] * angle - p[self.k_cmd])  # 0 before the execute
        d = model.derived(p)
        tol = 1e-12 * max(1.0, self.t_end)
        t_start, t_stop = segment(ca.vertcat(t_exec, self.t_end), t, tol, self.t0)
        k1 = first_stage_function(model)(fresh > 0.5, t, x, k1, t_start, t_stop, p_eff)
        c_next, record = step(ca.vertcat(t, h, x, k1), t_start, t_stop, p_eff, d, rtol_, atol_)
        accepted = record[0] > 0.5
        z_next, t_cut, x_cut, cut = after(z, t, record[2], x, record[3 + ns:3 + 5 * ns], accepted, t_exec, switch,
                                          psi_init, first)
        landed = ca.logic_and(accepted, ca.fabs(c_next[0] - t_stop) <= tol)
        t_next = ca.if_else(accepted, t_cut, c_next[0])
        x_next = ca.if_else(accepted, x_cut, c_next[2:2 + ns])
        attempt = ca.Function("zigzag_attempt", [c, p, rtol_, atol_, t_exec, angle, switch, psi_init, first],
                              [ca.vertcat(t_next, c_next[1], x_next, c_next[2 + ns:2 + 2 * ns],
                                          ca.if_else(ca.logic_or(landed, cut), 1, 0), z_next, steps + accepted)])
        args = [c, p, rtol_, atol_, t_exec, angle, switch, psi_init, first]
        skip = ca.Function("skip", args, [c])
        maybe = ca.Function.conditional("maybe_zigzag_attempt", [skip], attempt)
        one = ca.Function("zigzag_batch_attempt", args, [maybe(self.t_end - t - tol > 0, *args)])
        loop = one.mapaccum("zigzag_attempts", ATTEMPTS)
        per_case = ca.Function("zigzag_case", args, [loop(*args)[:, -1]])
        fn = per_case.map(batch)
        self.n_c = n_c
        self._loop, self._args = loop, args
        built = compile_functions([fn], "zigzag_batch") if compiled else {fn.name(): fn}
        self.fn = built[fn.name()]
        self.code = "compiled" if built[fn.name()] is not fn else "interpreted"

    def run(self, names: Sequence[str], rows: np.ndarray, max_calls: int = 10_000) -> BatchResult:
        """The first and second overshoots (deg) of each row of parameter values (SI, in the order of names)."""
        model, zz = self.model, self.zigzag
        rows = np.atleast_2d(np.asarray(rows, dtype=float))
        index = [model.parameters.index(n) for n in names]
        p0 = model.parameter_values()
        s0 = model.initial_state(p0)
        P = np.repeat(p0[:, None], len(rows), axis=1)
        P[index, :] = rows.T
        first = 1.0 if zz.first == "starboard" else -1.0
        out = np.full((len(rows), len(ZIGZAG_INDICES)), np.nan)
        steps = np.zeros(len(rows), dtype=int)
        calls, wall = 0, 0.0
        h0 = min(1e-3 * (self.t_end - self.t0), zz.time - self.t0) if zz.time > self.t0 else 1e-3
        scalars = (ca.DM(self.rtol), ca.DM(self.atol), ca.DM(zz.time), ca.DM(abs(zz.value)), ca.DM(zz.heading),
                   ca.DM(zz.initial_heading), ca.DM(first))
        for start in range(0, len(rows), self.batch):
            sl = slice(start, min(start + self.batch, len(rows)))
            n = sl.stop - sl.start
            C = np.zeros((self.n_c, self.batch))
            C[0], C[1], C[2:2 + self.ns] = self.t0, h0, s0[:, None]
            C[2 + 2 * self.ns] = 1.0
            Pb = np.repeat(P[:, sl][:, :1], self.batch, axis=1)
            Pb[:, :n] = P[:, sl]
            while True:
                tic = time.perf_counter()
                C = np.array(self.fn(C, Pb, *scalars))
                wall += time.perf_counter() - tic
                calls += 1
                if not np.all(np.isfinite(C[:, :n])):
                    raise DivergenceError("the zig-zag batch's integration is not finite")
                if np.all(C[0, :n] >= self.t_end - 1e-9 * max(1.0, self.t_end)):
                    break
                if calls > max_calls:
                    raise DivergenceError(f"the batch took more than {max_calls * ATTEMPTS:,} attempts per case")
            z = C[3 + 2 * self.ns:10 + 2 * self.ns, :n]
            steps[sl] = C[-1, :n]
            switch = np.degrees(zz.heading)
            out[sl, 0] = np.degrees(abs(zz.value))
            out[sl, 1] = np.where(z[1] >= 2, np.degrees(z[4]) - switch, np.nan)
            out[sl, 2] = np.where(z[1] >= 3, np.degrees(z[5]) - switch, np.nan)
            out[sl, 3] = self.lpp / z[6]
        return BatchResult(tuple(names), rows, out, ZIGZAG_INDICES, steps, calls, wall, self.code)


def batch_kind(scenario, model: ShipModel) -> str:
    """"zigzag" or "turning": the manoeuvre a batch can integrate for this scenario (else an AnalysisError)."""
    if zigzag_command(scenario) is not None:
        return "zigzag"
    rudder = scenario.find_force("rudder")
    if model.has_discrete:
        raise AnalysisError("the batch integrates turning circles and zig-zags: this model has other switching logic")
    if rudder is None or not model.breakpoints(model.parameter_values()).numel():
        raise AnalysisError("the batch needs a turning circle (a rudder with a step command: its time is the "
                            "execute) or a zig-zag")
    return "turning"


def batch_for(scenario, **options) -> TurningBatch | ZigzagBatch:
    """The batch of a scenario: a zig-zag's (a rudder with a zigzag command) or a turning circle's."""
    if zigzag_command(scenario) is not None:
        return ZigzagBatch(scenario, **options)
    return TurningBatch(ShipModel(scenario), **options)


def zigzag_sensitivities(scenario, names: Sequence[str], p_values: np.ndarray, rtol: float | None = None,
                         atol: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The zig-zag's indices (ZIGZAG_INDICES) and their exact derivatives with respect to `names` (at the
    parameter values `p_values`, SI): forward AD through the batch's DOPRI5 (its step control, the located
    reversals and extremes included), the tangents carried from call to call."""
    zb = ZigzagBatch(scenario, batch=1, rtol=rtol, atol=atol, compiled=False)
    model, zz = zb.model, zb.zigzag
    index = [model.parameters.index(n) for n in names]
    n = len(index)
    c, p, *scalars = zb._args
    dc = ca.MX.sym("dc", c.numel(), n)
    out = zb._loop(c, p, *scalars)[:, -1]
    seeds_p = ca.DM.zeros(p.numel(), n)
    for j, k in enumerate(index):
        seeds_p[k, j] = 1.0
    dout = ca.jtimes(out, ca.vertcat(c, p), ca.vertcat(dc, seeds_p))
    fn = ca.Function("zigzag_tangents", [c, dc, p, *scalars], [out, dout])
    fn = compile_functions([fn], "zigzag_tangents")[fn.name()]
    p0 = model.parameter_values()
    p0[index] = p_values
    s0 = model.initial_state(p0)
    C = np.zeros(zb.n_c)
    C[0], C[2:2 + zb.ns] = zb.t0, s0
    C[1] = min(1e-3 * (zb.t_end - zb.t0), zz.time - zb.t0) if zz.time > zb.t0 else 1e-3
    C[2 + 2 * zb.ns] = 1.0
    dC = np.zeros((zb.n_c, n))
    first = 1.0 if zz.first == "starboard" else -1.0
    args = (zb.rtol, zb.atol, zz.time, abs(zz.value), zz.heading, zz.initial_heading, first)
    for _ in range(10_000):
        C, dC = (np.array(v) for v in fn(C, dC, p0, *args))
        C = C.ravel()
        if C[0] >= zb.t_end - 1e-9 * max(1.0, zb.t_end):
            break
    else:
        raise DivergenceError("the zig-zag's tangent integration did not reach t_end")
    z, dz = C[3 + 2 * zb.ns:10 + 2 * zb.ns], dC[3 + 2 * zb.ns:10 + 2 * zb.ns]
    if z[1] < 3:
        raise AnalysisError("fewer than three rudder reversals by t_end: run the zig-zag longer")
    switch = np.degrees(zz.heading)
    values = np.array([np.degrees(abs(zz.value)), np.degrees(z[4]) - switch, np.degrees(z[5]) - switch,
                       zb.lpp / z[6]])
    grads = np.vstack([np.zeros(n), np.degrees(dz[4]), np.degrees(dz[5]), -zb.lpp / z[6] ** 2 * dz[6]])
    return values, grads
