"""Optimal control on the shipsym model: optimal rudder trajectories (direct multiple shooting, IPOPT).

Built on shipsym's public API (`shipsym`, `shipsym.extend`) only; its commands, report section and benchmark
plug into shipsym through entry points. Names are imported on first use.
"""
from __future__ import annotations

from shipsym.extend import lazy_exports

__all__ = ["HeadingOCP", "OCPResult", "OCPSpec", "load_ocp_spec", "solve_heading_ocp"]
__getattr__ = lazy_exports("ocp", globals(), {name: ("ocp.heading", name) for name in __all__})
