"""Optimal control on the shipsym model: optimal rudder trajectories (direct multiple shooting, IPOPT).

Built on shipsym's public API (`shipsym`, `shipsym.extend`) only; its commands, report section and benchmark
plug into shipsym through entry points. Names are imported on first use.
"""
from __future__ import annotations

import importlib
from typing import Any

__all__ = ["HeadingOCP", "OCPResult", "OCPSpec", "load_ocp_spec", "solve_heading_ocp"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        value = getattr(importlib.import_module("ocp.heading"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ocp' has no attribute {name!r}")
