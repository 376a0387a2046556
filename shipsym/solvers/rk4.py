"""Fixed-step RK4 with the whole time loop in compiled code.

The state is augmented with the step counter k (t = t0 + k dt exactly, no accumulated round-off). One
call of the compiled chunk function advances `chunk_size` output steps of `output_every` RK4 steps each
and evaluates the outputs; Python only loops over chunks (for the progress bar and the checks). The one
solver for switching logic (a zig-zag rudder): its discrete updates are applied after every step.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from ..core.model import ShipModel
from ..errors import SolverError
from .base import (CHUNK_PARTS, MAX_CHUNK, LoopCache, Run, Solver, TimeGrid, check_chunk, interpreted_seconds,
                   solver_option, step_symbols)


def rk4_step(model: ShipModel) -> ca.Function:
    """One RK4 step of the augmented state [s; k]: (s_aug, t0, dt, p, d) -> s_aug(next)."""
    ns = model.n_states
    S = step_symbols(model)
    sa = S.sym("s_aug", ns + 1)
    t0, dt = S.sym("t0"), S.sym("dt")
    p, d = S.sym("p", model.parameters.size), S.sym("d", model.derived.numel_out())
    s, k = sa[:ns], sa[ns]
    t = t0 + k * dt
    if S is ca.MX:  # a large model is called, not inlined: call the function the outputs use too (one copy of
        def f(*args):  # its C in the loop, half the code to compile; its outputs cost a few % more per stage)
            return model.rhs_outputs_core(*args)[0]
    else:
        f = model.rhs_core
    k1 = f(t, s, p, d)
    k2 = f(t + dt / 2, s + dt / 2 * k1, p, d)
    k3 = f(t + dt / 2, s + dt / 2 * k2, p, d)
    k4 = f(t + dt, s + dt * k3, p, d)
    s_next = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    if model.has_discrete:
        s_next = model.discrete(t + dt, s_next, p)  # switching logic (zig-zag) between steps
    return ca.Function("rk4_step", [sa, t0, dt, p, d], [ca.vertcat(s_next, k + 1)],
                       ["s", "t0", "dt", "p", "d"], ["s_next"], {"cse": True})


def rk4_steps(model: ShipModel, n: int) -> ca.Function:
    """n RK4 steps of h / n from s: (s, t0, h, p, d) -> s(t0 + h), the steps' counter of `rk4_step` inside (an
    SX function for a model small enough to inline, as the optimal-control layer differentiates it)."""
    step = rk4_step(model)
    S = ca.SX if step.is_a("SXFunction") else ca.MX
    s, t0, h = S.sym("s", model.n_states), S.sym("t0"), S.sym("h")
    p, d = S.sym("p", model.parameters.size), S.sym("d", model.derived.numel_out())
    sa = ca.vertcat(s, 0)
    for _ in range(n):
        sa = step(sa, t0, h / n, p, d)
    return ca.Function(f"rk4_steps_{n}", [s, t0, h, p, d], [sa[:model.n_states]], ["s", "t0", "h", "p", "d"],
                       ["s_next"], {"cse": True})


#: the widest single mapaccum of RK4 steps: CasADi keeps every iteration's work (about 30 kB a step for the
#: KVLCC2), so longer runs of steps between two outputs are nested loops of at most this many
REPEAT_WIDTH = 64
#: the most RK4 steps between two outputs (beyond, the output grid is far coarser than the dynamics)
MAX_STEPS_PER_OUTPUT = 1_000_000


def repeated_step(step: ca.Function, n: int, ns: int, nd: int) -> ca.Function:
    """n RK4 steps as one function (s_aug, t0, dt, p, d) -> s_aug after n steps, with memory that grows with
    REPEAT_WIDTH x log(n), not n: loops of at most REPEAT_WIDTH steps nested, then the remainder."""
    s_in, t0, dt, p, d = ca.MX.sym("s", ns + 1), ca.MX.sym("t0"), ca.MX.sym("dt"), ca.MX.sym("p", step.size1_in(3)), \
        ca.MX.sym("d", nd)
    if n <= REPEAT_WIDTH:
        out = step.mapaccum(f"rk4_{n}", n)(s_in, t0, dt, p, d)[:, -1]
        return ca.Function(f"steps_{n}", [s_in, t0, dt, p, d], [out])
    blocks, rest = divmod(n, REPEAT_WIDTH)
    block = repeated_step(step, REPEAT_WIDTH, ns, nd)
    out = repeated_step(block, blocks, ns, nd)(s_in, t0, dt, p, d) if blocks > 1 else block(s_in, t0, dt, p, d)
    if rest:
        out = repeated_step(step, rest, ns, nd)(out, t0, dt, p, d)
    return ca.Function(f"steps_{n}", [s_in, t0, dt, p, d], [out])


def rk4_chunk_function(model: ShipModel, output_every: int, chunk_size: int, step: ca.Function | None = None,
                       name: str = "chunk") -> ca.Function:
    """(s_aug, t0, dt, p) -> (S_aug, Y[, W]): chunk_size output steps of output_every RK4 steps each (`step`:
    the model's `rk4_step`, if it is built already)."""
    step = rk4_step(model) if step is None else step
    ns = model.n_states
    sa = ca.MX.sym("s_aug", ns + 1)
    t0, dt, p = ca.MX.sym("t0"), ca.MX.sym("dt"), ca.MX.sym("p", model.parameters.size)
    d = model.derived(p)  # parameter-only terms (M_T^-1), once per chunk, not per step
    macro = repeated_step(step, output_every, ns, d.numel()) if output_every > 1 else step
    S = macro.mapaccum("rk4_loop", chunk_size)(sa, t0, dt, p, d)
    T = t0 + dt * S[ns, :]
    if step_symbols(model) is ca.MX:
        Y = model.rhs_outputs_core.map(chunk_size)(T, S[:ns, :], p, d)[1]
    else:
        Y = model.outputs_core.map(chunk_size)(T, S[:ns, :], p, d)
    outs = [S, Y]
    names = ["S", "Y"]
    if model.W is not None:
        outs.append(model.W_core.map(chunk_size)(T, S[:ns, :], p, d))  # 6 x 6K
        names.append("W")
    return ca.Function(name, [sa, t0, dt, p], outs, ["s", "t0", "dt", "p"], names)


_LOOPS = LoopCache()


def check_divides(every: int, output_step: float, dt: float) -> None:
    """Refuse a step dt that does not divide the output step (`every` steps of dt between two outputs)."""
    if abs(every * dt - output_step) > 1e-9 * output_step:
        raise SolverError(f"dt = {dt:g} s does not divide the output step {output_step:g} s; give a dt that does "
                          "(or change simulation.output_step)")


def check_steps_per_output(every: int, output_step: float, dt: float) -> None:
    """Refuse a loop of more than MAX_STEPS_PER_OUTPUT RK4 steps between two outputs."""
    if every > MAX_STEPS_PER_OUTPUT:
        raise SolverError(f"{every:,} RK4 steps of {dt:g} s between two outputs {output_step:g} s apart: more than "
                          f"{MAX_STEPS_PER_OUTPUT:,}; give a smaller output step or a larger dt")


@dataclass(frozen=True)
class RK4(Solver):
    """Classical fixed-step RK4; `dt` the step (default: the scenario's)."""

    dt: float | None = None
    name = "rk4"
    loops = _LOOPS
    fixed_step = True
    handles_discrete = True

    def __post_init__(self) -> None:
        dt = solver_option(self.dt, "RK4(dt=)", "time")
        if dt is not None and not dt > 0:
            raise SolverError(f"RK4(dt=): the step must be positive; got {dt:g} s")
        object.__setattr__(self, "dt", dt)

    def with_defaults(self, sim) -> "RK4":
        return self if self.dt is not None else replace(self, dt=sim.dt)

    def grid(self, sim, t_end: float) -> TimeGrid:
        check_divides(max(1, int(round(sim.output_step / self.dt))), sim.output_step, self.dt)
        return TimeGrid.between(sim.t_start, t_end, sim.output_step)

    def options(self) -> dict:
        return {"dt": self.dt}

    def chunks(self, grid: TimeGrid) -> tuple[int, int, int]:
        """(every, n_chunks, K): the RK4 steps between two outputs, the chunks of a run on `grid` and the outputs
        of each (equal chunks: the last one computes no waste)."""
        every = int(round(grid.output_step / self.dt))
        check_divides(every, grid.output_step, self.dt)
        check_steps_per_output(every, grid.output_step, self.dt)
        n_chunks = -(-grid.n // MAX_CHUNK)
        return every, n_chunks, -(-grid.n // n_chunks)

    def prepare(self, model: ShipModel, grid: TimeGrid, compiled: bool, announce=None):
        every, n_chunks, K = self.chunks(grid)
        part = -(-K // CHUNK_PARTS)

        def loop() -> list[ca.Function]:
            step = rk4_step(model)
            return [rk4_chunk_function(model, every, K, step), rk4_chunk_function(model, every, part, step, "part")]

        # a cold cache weighs the build against the run in the interpreter: 4 right-hand sides a step, the
        # outputs (about one more) at each output step
        build = _LOOPS.compiled(model, ("rk4", every, K), loop, compiled, announce,
                                lambda: interpreted_seconds(model, grid.n * (4 * every + 1)))
        dt = self.dt

        def run(s0: np.ndarray, p: np.ndarray, progress) -> Run:
            states, outputs = [], []
            sa = np.append(s0, 0.0)
            codes = []
            done = 0
            while done < grid.n:
                chunk, parts = build.get("chunk"), build.get("part")  # the optimised build once it has landed
                if not codes or codes[-1] != build.code:
                    codes.append(build.code)
                # the interpreter goes part by part (a build that lands is taken soon), and so does the tail
                fn, size = ((parts, part) if build.code.startswith("interpreted") or grid.n - done < K else
                            (chunk, K))
                res = fn(sa, grid.t0, dt, p)
                S = res[0].full()
                check_chunk(model, grid.t0 + dt * S[-1, :], S[:-1], res[2].full() if len(res) > 2 else None)
                states.append(S[:-1].T)
                outputs.append(res[1].full().T)
                sa = S[:, -1]
                progress(min(size, grid.n - done))
                done += size
            return Run(np.vstack(states)[:grid.n], np.vstack(outputs)[:grid.n], grid.n * every, " → ".join(codes))

        def trajectory(s0: np.ndarray, p: ca.MX) -> tuple[ca.MX, ca.MX]:
            """The same run as one CasADi expression of the parameters p: states and outputs at every output time
            from t0 (columns), through the loop's own chunk function, for forward AD through the whole run (an
            interpreted loop: a compiled one has no derivatives)."""
            if compiled:
                raise SolverError("the run's expression needs the interpreted loop: prepare(..., compiled=False)")
            chunk = build.get("chunk")
            sa = ca.MX(ca.DM(np.append(s0, 0.0)))
            S_parts, Y_parts = [ca.MX(ca.DM(s0))], [model.outputs(grid.t0, ca.DM(s0), p)]
            for _ in range(n_chunks):
                out = chunk(sa, grid.t0, dt, p)
                S_parts.append(out[0][:-1, :])
                Y_parts.append(out[1])
                sa = out[0][:, -1]
            return ca.horzcat(*S_parts)[:, :grid.n + 1], ca.horzcat(*Y_parts)[:, :grid.n + 1]

        run.trajectory = trajectory
        return run
