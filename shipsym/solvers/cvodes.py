"""SUNDIALS CVODES (BDF, through CasADi) on the compiled right-hand side and its exact Jacobian; for stiff
models. It restarts at each chunk of output steps, so chunks are long."""
from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..core.model import ShipModel
from .base import (MAX_CHUNK, AdaptiveSolver, BufferedCall, LoopCache, Run, TimeGrid, checked_outputs,
                   outputs_function)
from .compiled import LoopBuild


def cvodes_function(model: ShipModel, h: float, K: int, rtol: float, atol: float, compiled: bool,
                    announce=None) -> tuple[ca.Function, str]:
    """CVODES over K output steps of h from t = 0 (a chunk starting at t_c passes t_c as a parameter).

    The DAE is handed over as a Function of CasADi's (t, x, z, p, u) signature, so CVODES calls the
    compiled code directly.
    """
    t, x, P, empty = ca.SX.sym("t"), ca.SX.sym("x", model.n_states), model.parameters.symbols, ca.SX(0, 1)
    t_off = ca.SX.sym("t_offset")
    dyn = ca.Function("dyn", [t, x, empty, ca.vertcat(P, t_off), empty],
                      [model.rhs(t + t_off, x, P), empty, empty, empty],
                      ca.dyn_in(), ca.dyn_out(), {"cse": True})
    build = LoopBuild([dyn, dyn.jacobian()], "dyn", compiled, announce)
    integ = ca.integrator("cvodes", "cvodes", build.get("dyn"), 0.0, [h * (k + 1) for k in range(K)],
                          {"abstol": atol, "reltol": rtol, "max_num_steps": 100000})
    return integ, build.code


_LOOPS = LoopCache()


@dataclass(frozen=True)
class Cvodes(AdaptiveSolver):
    """CVODES with relative and absolute tolerances (default: the scenario's rtol and atol)."""

    name = "cvodes"
    loops = _LOOPS

    def prepare(self, model: ShipModel, grid: TimeGrid, compiled: bool, announce=None):
        n_chunks = -(-grid.n // (20 * MAX_CHUNK))
        K = -(-grid.n // n_chunks)
        h = grid.output_step
        integ, code = _LOOPS.get(model, ("cvodes", h, K, self.rtol, self.atol, compiled),
                                 lambda: cvodes_function(model, h, K, self.rtol, self.atol, compiled, announce))
        outputs_build = _LOOPS.compiled(model, ("outputs", K), lambda: outputs_function(model, K), compiled,
                                        announce)

        def run(s0: np.ndarray, p: np.ndarray, progress) -> Run:
            states, ys, out_fn = [], [], BufferedCall(outputs_build.get("outputs_map"))
            integration = 0.0
            x0 = s0
            for c in range(n_chunks):
                t_c = grid.t0 + h * c * K
                tic = time.perf_counter()
                S = integ(x0=x0, p=np.append(p, t_c))["xf"].full()
                integration += time.perf_counter() - tic
                T = t_c + h * (1 + np.arange(K))
                states.append(S.T)
                ys.append(checked_outputs(model, out_fn, K, T, S, p))
                x0 = S[:, -1]
                progress(min(K, grid.n - c * K))
            return Run(np.vstack(states)[:grid.n], np.vstack(ys)[:grid.n], 0, code, integration)

        return run
