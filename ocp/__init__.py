"""Optimal control on the shipsym model: optimal rudder trajectories (direct multiple shooting, IPOPT)."""
from __future__ import annotations

from .heading import HeadingOCP, OCPResult, OCPSpec, load_ocp_spec, solve_heading_ocp

__all__ = ["HeadingOCP", "OCPResult", "OCPSpec", "load_ocp_spec", "solve_heading_ocp"]
