"""The force models a scenario's `forces:` list chooses by `model:` — one line per model."""
from __future__ import annotations

from ..core.force_model import ForceModel
from .constant import ConstantForce
from .damping import LinearDamping, QuadraticDamping
from .diffraction import Diffraction
from .froude_krylov import NonlinearHydrostatics
from .gravity import Gravity
from .holtrop_mennen import HoltropMennen
from .hydrostatics import LinearHydrostatics
from .mmg_hull import MMGHull
from .propeller import Propeller
from .radiation import Radiation
from .rudder import Rudder
from .wind import Sails, Wind
from .windage import Windage

MODELS: tuple[type[ForceModel], ...] = (
    Gravity,
    LinearHydrostatics,
    NonlinearHydrostatics,
    LinearDamping,
    QuadraticDamping,
    ConstantForce,
    MMGHull,
    HoltropMennen,
    Propeller,
    Rudder,
    Wind,
    Sails,
    Windage,
    Radiation,
    Diffraction,
)

#: registered name (`model:` in a scenario) -> force-model class
REGISTRY: dict[str, type[ForceModel]] = {cls.kind: cls for cls in MODELS}
