"""Error-controlled explicit Runge–Kutta: Dormand–Prince 5(4) with its step loop in compiled code.

The method is DOPRI5 (Dormand & Prince 1980, J. Comput. Appl. Math. 6, 19–26): 7 stages, first-same-as-last,
local extrapolation (the step is taken with the 5th-order solution, the 4th-order one estimates the error),
and the 4th-order continuous extension of Hairer, Nørsett & Wanner (Solving ODEs I, 2nd ed., §II.6 and
their code dopri5.f) for output between steps. The step-size controller is the standard one: accept when
the RMS of e_i / (atol + rtol max(|x_i|, |x_new,i|)) is ≤ 1, new h = h min(5, max(0.2, 0.9 err^(-1/5)))
(no increase right after a rejection).

One compiled call makes `attempts` step attempts (accepted or rejected) with the right-hand side inlined;
an attempt at or past the segment end is a no-op branch (CasADi `conditional`: the generated C evaluates
only the taken branch). Python loops over calls and over segments between the model's breakpoints (times
where the right-hand side has a kink, e.g. the start and end of an ideal rudder ramp): stopping exactly at
them avoids the rejected steps a kink costs and restarts the FSAL stage there.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..core.model import ShipModel
from ..errors import DivergenceError, SolverError
from .compiled import spare_core
from .base import (MAX_CHUNK, AdaptiveSolver, BufferedCall, LoopCache, Run, TimeGrid, checked_outputs,
                   first_non_finite, interpreted_seconds, outputs_function, step_symbols)

# Butcher tableau of DOPRI5
C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
    (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84),
)
B = A[6] + (0.0,)  # 5th order (the step); equal to the last row: FSAL
E = (71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40)  # b - b_hat (error)
# dense output (dopri5.f, Hairer & Wanner)
D = (-12715105075 / 11282082432, 0.0, 87487479700 / 32700410799, -10690763975 / 1880347072,
     701980252875 / 199316789632, -1453857185 / 822651844, 69997945 / 29380423)

SAFETY, FAC_MIN, FAC_MAX = 0.9, 0.2, 5.0
#: a run stops with a named cause past this many step attempts, or below this step (relative to t)
MAX_STEPS = 5_000_000
MIN_STEP_RATIO = 1e-12
#: step attempts per call of the compiled loop (those past the segment end are skipped branches)
ATTEMPTS = 32


@dataclass
class AdaptiveStats:
    steps: int = 0  #: accepted steps
    rejected: int = 0
    calls: int = 0  #: calls of the compiled loop


def inside_segment(t, t_start, t_stop):
    """A stage time moved inside the segment by a round-off margin: a kink at a segment end is then
    evaluated on the segment's own side (a step command switching at t_stop is not seen before it)."""
    margin = 1e-12 * ca.fmax(1.0, ca.fmax(ca.fabs(t_start), ca.fabs(t_stop)))
    return ca.fmin(ca.fmax(t, t_start + margin), t_stop - margin)


def attempt_function(model: ShipModel) -> ca.Function:
    """One DOPRI5 attempt: (c = [t, h, x, k1], t_start, t_stop, p, d, rtol, atol) -> (c_next, record).

    record = [status, t, h, r1, r2, r3, r4, r5]: status 1 accepted, -1 rejected (coefficients zero); r1…r5 are
    the step's dense-output coefficients.
    """
    if model.has_discrete:  # discrete updates between steps are RK4's (simulate refuses them up front)
        raise SolverError("this scenario has switching logic (e.g. a zig-zag rudder): use solver rk4")
    ns = model.n_states
    S = step_symbols(model)
    c = S.sym("c", 2 + 2 * ns)
    t_start, t_stop, rtol, atol = S.sym("t_start"), S.sym("t_stop"), S.sym("rtol"), S.sym("atol")
    p, d = S.sym("p", model.parameters.size), S.sym("d", model.derived.numel_out())
    t, h_in, x, k1 = c[0], c[1], c[2:2 + ns], c[2 + ns:]
    h = ca.fmin(h_in, t_stop - t)
    f = model.rhs_core
    k = [k1]
    for i in range(1, 7):
        xi = x + h * sum((a * k[j] for j, a in enumerate(A[i]) if a != 0.0), S.zeros(ns))
        k.append(f(inside_segment(t + C[i] * h, t_start, t_stop), xi, p, d))
    x_new = x + h * sum((b * k[j] for j, b in enumerate(B) if b != 0.0), S.zeros(ns))  # = stage 7's input
    err_vec = h * sum((e * k[j] for j, e in enumerate(E) if e != 0.0), S.zeros(ns))
    scale = atol + rtol * ca.fmax(ca.fabs(x), ca.fabs(x_new))
    err = ca.sqrt(ca.sumsqr(err_vec / scale) / ns)
    accept = err <= 1
    fac = ca.fmin(FAC_MAX, ca.fmax(FAC_MIN, SAFETY * ca.power(ca.fmax(err, 1e-10), -0.2)))
    h_next = h * ca.if_else(accept, fac, ca.fmin(1.0, fac))
    c_next = ca.vertcat(ca.if_else(accept, t + h, t), h_next, ca.if_else(accept, x_new, x),
                        ca.if_else(accept, k[6], k1))
    r2 = x_new - x
    r3 = h * k1 - r2
    r4 = r2 - h * k[6] - r3
    r5 = h * sum((dd * k[j] for j, dd in enumerate(D) if dd != 0.0), S.zeros(ns))
    status = ca.if_else(accept, 1, -1)  # 0: a skipped attempt (segment finished)
    record = ca.vertcat(status, ca.vertcat(t, h, x, r2, r3, r4, r5) * ca.if_else(accept, 1, 0))
    return ca.Function("dopri5_attempt", [c, t_start, t_stop, p, d, rtol, atol], [c_next, record],
                       ["c", "t_start", "t_stop", "p", "d", "rtol", "atol"], ["c_next", "record"], {"cse": True})


def _remaining(t, t_stop):
    """Time left to t_stop, less a round-off tolerance (<= 0: the segment is done)."""
    return t_stop - t - 1e-12 * ca.fmax(1.0, ca.fabs(t_stop))


def dopri5_loop_function(model: ShipModel, attempts: int) -> ca.Function:
    """(t, h, x, t_start, t_stop, p, rtol, atol) -> (c_last, records): `attempts` attempts in the segment
    [t_start, t_stop], skipped once t = t_stop."""
    ns = model.n_states
    step = attempt_function(model)
    c, rtol, atol = ca.MX.sym("c", 2 + 2 * ns), ca.MX.sym("rtol"), ca.MX.sym("atol")
    t_start, t_stop = ca.MX.sym("t_start"), ca.MX.sym("t_stop")
    p, d = ca.MX.sym("p", model.parameters.size), ca.MX.sym("d", model.derived.numel_out())
    skip = ca.Function("dopri5_skip", [c, t_start, t_stop, p, d, rtol, atol], [c, ca.MX.zeros(3 + 5 * ns)])
    maybe = ca.Function.conditional("dopri5_maybe", [skip], step)  # selector 0 -> skip, else the attempt
    running = _remaining(c[0], t_stop) > 0
    maybe_step = ca.Function("dopri5_maybe_step", [c, t_start, t_stop, p, d, rtol, atol],
                             maybe(running, c, t_start, t_stop, p, d, rtol, atol))
    t, h, x = ca.MX.sym("t"), ca.MX.sym("h"), ca.MX.sym("x", ns)
    P = ca.MX.sym("p", model.parameters.size)
    dv = model.derived(P)
    k1 = model.rhs_core(inside_segment(t, t_start, t_stop), x, P, dv)
    loop = maybe_step.mapaccum("dopri5_loop", attempts)
    C_all, R = loop(ca.vertcat(t, h, x, k1), t_start, t_stop, P, dv, rtol, atol)
    return ca.Function("dopri5_chunk", [t, h, x, t_start, t_stop, P, rtol, atol], [C_all[:2 + ns, -1], R],
                       ["t", "h", "x", "t_start", "t_stop", "p", "rtol", "atol"], ["c", "records"])


_LOOPS = LoopCache()


def compiled_loop(model: ShipModel, attempts: int, compiled: bool = True, announce=None):
    """The attempts loop of this model, built and compiled once (cached per model): a LoopBuild.

    An adaptive run's length is not known before it ends: with a second core for the build, a cold cache starts
    it in the interpreter and `integrate` takes the library when it lands, so that it never waits longer than
    the interpreter would take; on one core it waits for the build."""
    interpreted = (lambda: 0.0) if spare_core() else None
    return _LOOPS.compiled(model, ("dopri5", attempts), lambda: dopri5_loop_function(model, attempts), compiled,
                           announce, interpreted)


def dense_output(records: np.ndarray, ns: int, t_out: np.ndarray) -> np.ndarray:
    """States at t_out (inside the accepted steps' span) from the steps' continuous extensions:
    x(t + theta h) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5)))."""
    t0, h = records[:, 1], records[:, 2]
    j = np.clip(np.searchsorted(t0, t_out, side="right") - 1, 0, len(t0) - 1)
    theta = (t_out - t0[j]) / h[j]
    w = np.empty((len(t_out), 5))  # the polynomial's weights of r1 … r5
    w[:, 0], w[:, 1], w[:, 2] = 1.0, theta, theta * (1 - theta)
    w[:, 3] = w[:, 2] * theta
    w[:, 4] = w[:, 3] * (1 - theta)
    return np.einsum("ki,kin->kn", w, records[j, 3:].reshape(len(t_out), 5, ns))


def integrate(model: ShipModel, x0: np.ndarray, p: np.ndarray, t0: float, t_out: np.ndarray, rtol: float,
              atol: float, breakpoints: list[float] = (), attempts: int = ATTEMPTS, compiled: bool = True,
              progress=None, max_steps: int | None = None) -> tuple[np.ndarray, AdaptiveStats]:
    """x(t_out) by DOPRI5 from x(t0) = x0; t_out increasing, t_out[-1] the end.

    `breakpoints`: times where the right-hand side has a kink; the integration stops and restarts there.
    """
    build = compiled_loop(model, attempts, compiled)
    current = build.get("dopri5_chunk")
    fn = BufferedCall(current)
    ns = model.n_states
    max_steps = MAX_STEPS if max_steps is None else max_steps
    t_end = float(t_out[-1])
    stops = sorted({float(b) for b in breakpoints if t0 < b < t_end} | {t_end})
    stats = AdaptiveStats()
    t, x = t0, np.asarray(x0, dtype=float)
    h = min(1e-3 * (t_end - t0), stops[0] - t0)  # the controller grows it by up to 5x per step
    chunks = []
    for t_start, t_stop in zip([t0] + stops[:-1], stops):
        while float(_remaining(t, t_stop)) > 0:
            latest = build.get("dopri5_chunk")  # the library once its build has landed
            if latest is not current:
                current, fn = latest, BufferedCall(latest)
            c, rec = fn(t, h, x, t_start, t_stop, p, rtol, atol)
            stats.calls += 1
            rec = rec.reshape(attempts, -1)
            acc = rec[:, 0] > 0.5
            stats.steps += int(acc.sum())
            stats.rejected += int(np.count_nonzero(rec[:, 0] < -0.5))
            failed = not np.all(np.isfinite(c)) or c[1] <= 0
            if failed or not acc.any():  # a non-finite right-hand side never passes the error test: name it
                cause = first_non_finite(model, t, x, p)
                if cause is not None:
                    raise DivergenceError(f"the right-hand side is not finite at t = {t:g} s: {cause}")
            if failed:
                raise DivergenceError(f"the adaptive integration failed at t = {c[0]:g} s (step size {c[1]:g} s)")
            if acc.any():
                chunks.append(rec[acc])  # a copy: the buffer is overwritten by the next call
            if stats.steps + stats.rejected > max_steps:
                raise DivergenceError(f"the adaptive integration took more than {max_steps:,} steps by t = "
                                      f"{float(c[0]):g} s (of {t_end:g} s): the problem is stiff or the "
                                      "tolerances too tight; try solver cvodes or looser rtol/atol")
            if c[1] < MIN_STEP_RATIO * max(1.0, abs(t)):
                cause = first_non_finite(model, t, x, p)
                raise DivergenceError(f"the adaptive integration stalled at t = {t:g} s (step {c[1]:.3g} s)"
                                      + (f": {cause}" if cause else ": the solution changes faster than the "
                                         "tolerances allow (a singularity?)"))
            t, h, x = float(c[0]), float(c[1]), c[2:].copy()
            if progress is not None:
                progress(t)
    return dense_output(np.vstack(chunks), ns, np.asarray(t_out, dtype=float)), stats


@dataclass(frozen=True)
class Dopri5(AdaptiveSolver):
    """Dormand–Prince 5(4) with error control; rtol and atol default to the scenario's."""

    name = "dopri5"
    loops = _LOOPS

    def prepare(self, model: ShipModel, grid: TimeGrid, compiled: bool, announce=None):
        loop = compiled_loop(model, ATTEMPTS, compiled, announce)  # built and loaded here, outside the wall time
        n_chunks = -(-grid.n // MAX_CHUNK)
        K = -(-grid.n // n_chunks)
        outputs_build = _LOOPS.compiled(model, ("outputs", K), lambda: outputs_function(model, K), compiled,
                                        announce, lambda: interpreted_seconds(model, grid.n))
        T = grid.times[1:]

        def run(s0: np.ndarray, p: np.ndarray, progress) -> Run:
            code = loop.code
            breaks = model.breakpoints(p).full().ravel()
            done = [0]

            def report(t: float) -> None:
                k = int((t - grid.t0) / grid.output_step)
                progress(k - done[0])
                done[0] = k

            tic = time.perf_counter()
            S_all, stats = integrate(model, s0, p, grid.t0, T, self.rtol, self.atol, list(breaks),
                                     compiled=compiled, progress=report)
            integration = time.perf_counter() - tic
            if loop.code != code:
                code = f"{code} → {loop.code}"
            out_fn = BufferedCall(outputs_build.get("outputs_map"))
            outputs = [checked_outputs(model, out_fn, K, T[c * K:(c + 1) * K], S_all[c * K:(c + 1) * K].T, p)
                       for c in range(n_chunks)]
            return Run(S_all, np.vstack(outputs), stats.steps, code, integration)

        return run
