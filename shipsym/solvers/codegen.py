"""Standalone C code of a scenario's right-hand side and its Jacobian, with an example program."""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from .compiled import generate_source
from ..core.model import ShipModel

_EXAMPLE = """\
/* Example: evaluate the shipsym right-hand side and its Jacobian without Python.
   Build: gcc -O2 -o example example.c {name}.c -lm */
#include <stdio.h>
#include "{name}.h"

static const casadi_real t0 = {t0:.17g};
static const casadi_real s0[{ns}] = {{{s0}}};
static const casadi_real p[{np}] = {{{p}}};

int main(void) {{
  casadi_real s_dot[{ns}], jac[{nnz}];
  casadi_real w[{nw}];
  casadi_int iw[{niw}];
  const casadi_real *arg[3] = {{&t0, s0, p}};
  casadi_real *res[1] = {{s_dot}};
  if (rhs(arg, res, iw, w, 0)) return 1;
  printf("s_dot");
  for (int i = 0; i < {ns}; ++i) printf(" %.17g", s_dot[i]);
  printf("\\n");
  res[0] = jac;
  if (jac_rhs(arg, res, iw, w, 0)) return 1;
  printf("jacobian_nnz {nnz}\\n");
  printf("jacobian");
  for (int i = 0; i < {nnz}; ++i) printf(" %.17g", jac[i]);
  printf("\\n");
  return 0;
}}
"""


def write_standalone(model: ShipModel, directory: str | Path, name: str = "shipsym_model") -> list[Path]:
    """Write {name}.c, {name}.h, example.c and Makefile; returns their paths.

    Functions: rhs(t, s, p) -> s_dot and jac_rhs(t, s, p) -> d s_dot / d s (sparse, column-major
    nonzeros), with p in the order of `parameters.txt`.
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    t, s, P = model.t, model.s, model.parameters.symbols
    rhs = model.rhs
    s_dot = rhs(t, s, P)
    jac = ca.Function("jac_rhs", [t, s, P], [ca.jacobian(s_dot, s)], ["t", "s", "p"], ["jac"], {"cse": True})
    files = generate_source([rhs, jac], name, with_header=True)
    paths = []
    for fname, text in files.items():
        (out / fname).write_text(text)
        paths.append(out / fname)
    p = model.parameter_values()
    s0 = model.initial_state(p)
    sizes = [f.sz_w() for f in (rhs, jac)]
    example = _EXAMPLE.format(
        name=name, t0=model.simulation.t_start, ns=len(s0), np=max(len(p), 1),
        s0=", ".join(f"{v:.17g}" for v in s0), p=", ".join(f"{v:.17g}" for v in p) or "0",
        nnz=jac.sparsity_out(0).nnz(), nw=max(max(sizes), 1), niw=max(rhs.sz_iw(), jac.sz_iw(), 1),
    )
    (out / "example.c").write_text(example)
    (out / "Makefile").write_text(
        f"example: example.c {name}.c {name}.h\n\t$(CC) -O2 -o example example.c {name}.c -lm\n"
    )
    (out / "parameters.txt").write_text(
        "".join(
            f"{k}\t{n}\t{v:.17g}\t{u}\n"
            for k, (n, v, u) in enumerate(zip(model.parameters.names, p, model.parameters.units))
        )
    )
    paths += [out / "example.c", out / "Makefile", out / "parameters.txt"]
    return paths


def expected_output(model: ShipModel) -> tuple[np.ndarray, np.ndarray]:
    """What example.c prints, computed in Python: s_dot and the Jacobian nonzeros."""
    p = model.parameter_values()
    s0 = model.initial_state(p)
    t0 = model.simulation.t_start
    s_dot = model.rhs(t0, s0, p).full().ravel()
    J = ca.jacobian(model.rhs(model.t, model.s, model.parameters.symbols), model.s)
    jf = ca.Function("j", [model.t, model.s, model.parameters.symbols], [J])
    return s_dot, np.array(jf(t0, s0, p).nonzeros())
