"""Force models, registered by name; a scenario's `forces:` list chooses them by `model:`."""
from __future__ import annotations

from .base import ForceContext, ForceModel, ForceResult, Scope

REGISTRY: dict[str, type[ForceModel]] = {}


def register(cls: type[ForceModel]) -> type[ForceModel]:
    """Class decorator: make a force model available under `cls.kind`."""
    REGISTRY[cls.kind] = cls
    return cls


# one line per force model module
from . import gravity  # noqa: E402,F401
from . import hydrostatics  # noqa: E402,F401
from . import damping  # noqa: E402,F401
from . import constant  # noqa: E402,F401
from . import mmg_hull  # noqa: E402,F401
from . import propeller  # noqa: E402,F401
from . import rudder  # noqa: E402,F401
from . import holtrop_mennen  # noqa: E402,F401
from . import wind  # noqa: E402,F401
from . import froude_krylov  # noqa: E402,F401
from . import radiation  # noqa: E402,F401
from . import diffraction  # noqa: E402,F401

__all__ = ["REGISTRY", "register", "ForceContext", "ForceModel", "ForceResult", "Scope"]
