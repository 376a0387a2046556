"""`shipsym vessel check`: what a naval architect checks first on a vessel file, loaded alone.

Displacement against C_b L B d, GM, the radii of gyration against the usual fractions of L and B, the linear
course-stability index C' on the straight course, the straight-course self-propulsion point, and a first
35 deg turning circle with the IMO criteria. The ship is run with the vessel file's own models (gravity,
linear hydrostatics and damping, MMG hull, propeller, rudder), nothing else.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis.manoeuvres import Indices, indices
from ..analysis.stability import analyse_stability
from ..analysis.equilibrium import self_propulsion_speed
from ..core.model import ShipModel
from ..errors import ScenarioError
from ..estimate.vessel import MIN_GM
from ..loading.scenario_file import refuse_particulars_file, scenario_from_mapping
from ..scenario.spec import Scenario
from ..scenario.units import parse_quantity
from ..scenario.yamlfile import read_text, read_yaml
from ..solvers.simulate import simulate

#: the models a manoeuvre needs from the vessel file, in the order they are built
MANOEUVRING_MODELS = ("linear_hydrostatics", "linear_damping", "mmg_hull", "propeller", "rudder")
#: usual radii of gyration (fractions of B for roll, of Lpp for pitch and yaw) of merchant ships, loaded
#: (ITTC 7.5-02-07-02.1 seakeeping guidance; 0.25 Lpp is the MMG standard's assumption)
USUAL_RADII = {"kxx": (0.30, 0.45, "B"), "kyy": (0.22, 0.28, "Lpp"), "kzz": (0.22, 0.28, "Lpp")}
RUDDER_ANGLE = 35.0  # deg, the IMO turning circle
EXECUTE = 10.0  # s, the rudder is put over after a straight approach
STEPS_PER_LENGTH = 400  # integration steps per ship length travelled (the KVLCC2's 0.1 s at 15.5 kn)
TURN_LENGTHS = 40  # run time in ship lengths at the approach speed: a full circle of a 4 L circle and more
#: the heel a turn may reach: the 2008 IS Code's criterion for passenger ships turning (10 deg), used here as a
#: stated limit for every ship (a cargo ship has none; a larger heel is worth a look)
HEEL_LIMIT = 10.0  # deg
#: the roll left at the end of the turn that counts as settled (a steady turn has none)
ROLL_SETTLED = 0.5  # deg


@dataclass(frozen=True)
class Check:
    """One checked quantity: its value, what it is compared with, and the verdict."""

    name: str
    value: float
    unit: str
    reference: str  #: what it is compared with, in words and numbers
    ok: bool | None  #: None: reported, not judged

    def line(self) -> str:
        verdict = "" if self.ok is None else ("  ok" if self.ok else "  CHECK")
        return f"  {self.name:<34} {self.value:12.5g} {self.unit:<6} {self.reference}{verdict}"


@dataclass(frozen=True)
class VesselCheck:
    name: str
    speed: float  #: m/s
    checks: tuple[Check, ...]
    turning: Indices

    def report(self) -> str:
        lines = [f"{self.name}: vessel check at {self.speed:.4g} m/s ({self.speed * 3600 / 1852:.2f} kn)"]
        lines += [c.line() for c in self.checks]
        lines.append(self.turning.report())
        return "\n".join(lines)


def manoeuvring_mapping(vessel: Path, speed: float, rpm: float) -> dict:
    """The scenario of a 35 deg turn of the vessel file's own models (as a parsed mapping)."""
    data = read_yaml(read_text(vessel, "vessel"), vessel.name)
    refuse_particulars_file(data, "a vessel file")
    if not isinstance(data, dict):
        raise ScenarioError(vessel.name, f"expected a vessel file (a mapping of keys); got {type(data).__name__}")
    for key in ("models", "particulars"):
        if not isinstance(data.get(key) or {}, dict):
            raise ScenarioError(f"{vessel.name}: {key}", f"expected a mapping of keys; got a "
                                                         f"{type(data[key]).__name__}")
    models = data.get("models") or {}
    missing = [m for m in MANOEUVRING_MODELS if m not in models]
    if missing:
        raise ScenarioError(f"{vessel.name}: models", f"a vessel check needs the models {', '.join(missing)} "
                            "in the vessel file")
    lpp = (data.get("particulars") or {}).get("lpp")
    if lpp is None:
        raise ScenarioError(f"{vessel.name}: particulars.lpp", "a vessel check needs the vessel's Lpp")
    L = parse_quantity(lpp, "length", f"{vessel.name}: particulars.lpp")
    forces = [{"model": "gravity"}, *({"model": m} for m in MANOEUVRING_MODELS)]
    forces[4]["speed"] = f"{rpm} rpm"
    forces[5]["command"] = {"type": "step", "angle": f"{RUDDER_ANGLE} deg", "time": f"{EXECUTE} s"}
    dt = float(f"{L / speed / STEPS_PER_LENGTH:.2g}")
    output_step = 5 * dt
    t_end = output_step * math.ceil((EXECUTE + TURN_LENGTHS * L / speed) / output_step)
    return {"name": "vessel_check", "vessel": {"file": str(vessel.resolve())}, "forces": forces,
            "initial": {"u": f"{speed} m/s"},
            "simulation": {"t_end": f"{t_end!r} s", "dt": f"{dt!r} s", "output_step": f"{output_step!r} s",
                           "solver": "dopri5"}}


def _scenario(vessel: Path, speed: float, rpm: float) -> Scenario:
    import yaml

    mapping = manoeuvring_mapping(vessel, speed, rpm)
    return scenario_from_mapping(mapping, yaml.safe_dump(mapping), vessel)


def check_vessel(vessel: str | Path, speed: float) -> VesselCheck:
    """What a naval architect checks first on a vessel file, loaded alone.

    Parameters
    ----------
    vessel : str or os.PathLike
        A vessel file with the models linear_hydrostatics, linear_damping, mmg_hull, propeller and rudder.
    speed : float
        Approach speed, m/s.

    Returns
    -------
    VesselCheck
        Displacement against C_b L B d, GM_T (m), radii of gyration against the usual fractions, the
        self-propulsion propeller speed (rpm), C' on each side of the MMG kink, and a 35 deg turning circle
        with the IMO criteria; ``report()`` is what ``shipsym vessel check`` prints.
    """
    vessel = Path(vessel)
    if not vessel.is_file():
        raise ScenarioError("", f"no such vessel file: {vessel}")
    if not 0 < speed < float("inf"):
        raise ScenarioError("--speed", f"expected a positive, finite speed; got {speed:g} m/s")
    first = _scenario(vessel, speed, 60.0)
    v = first.vessel
    rho = v.rho
    checks = []
    part = v.particulars
    volume = v.mass / rho
    if all(k in part for k in ("block_coefficient", "lpp", "beam", "draught")):
        box = part["block_coefficient"] * part["lpp"] * part["beam"] * part["draught"]
        checks.append(Check("displacement volume m / rho", volume, "m^3",
                            f"C_b L B d = {box:.6g} m^3 ({100 * (volume / box - 1):+.2f} %)",
                            abs(volume / box - 1) < 0.01))
    hydro = first.force("linear_hydrostatics").inputs
    if hydro.waterplane is not None:
        checks.append(Check("GM_T", hydro.waterplane[1], "m", f"at least {MIN_GM:g} m (IMO IS Code 2008, A 2.2)",
                            hydro.waterplane[1] >= MIN_GM))
    radii = np.sqrt(np.diag(v.inertia) / v.mass)
    for (key, (lo, hi, of)), k in zip(USUAL_RADII.items(), radii):
        ref = part.get("beam" if of == "B" else "lpp")
        if ref is not None:
            checks.append(Check(f"{key} / {of}", k / ref, "", f"usual {lo:g} … {hi:g}", lo <= k / ref <= hi))
    model = ShipModel(first)
    omega = self_propulsion_speed(model, speed)
    rpm = omega * 30 / np.pi
    checks.append(Check("self-propulsion propeller speed", rpm, "rpm", "straight course, surge force zero", None))
    sc = _scenario(vessel, speed, rpm)
    analysis = analyse_stability(sc, solve=("rudder",))
    for lin in analysis.linearisations:
        if lin.course is not None:
            side = "" if lin.side == "smooth" else f" ({lin.side})"
            checks.append(Check(f"course stability C'{side}", lin.course.C_prime, "",
                                "C' = Y'_v N'_r - N'_v Y'_r > 0: stable", lin.course.stable))
    # the same model with its propeller at the self-propulsion speed, by parameter (no second build)
    speed_parameter = first.force("propeller").parameter("speed")
    run = simulate(model, parameters={speed_parameter: omega}, progress=False)
    checks += heel_checks(run.t, run["phi"])
    turn = indices(run.to_dataset())
    return VesselCheck(v.name, speed, tuple(checks), turn)


def heel_checks(t: np.ndarray, phi: np.ndarray) -> list[Check]:
    """The heel in the 35 deg turn: its steady value and remaining roll over the run's last fifth, and the largest
    heel after the execute, judged against stated limits (HEEL_LIMIT, ROLL_SETTLED); a GM of 0.6 m gave a turn
    that heeled from -22.5 to +9.5 deg and still rolled +-7.7 deg after 600 s with every check "ok"."""
    after = t >= EXECUTE
    tail = t >= t[0] + 0.8 * (t[-1] - t[0])
    steady = float(np.degrees(np.mean(phi[tail])))
    roll = float(np.degrees(0.5 * np.ptp(phi[tail])))
    largest = float(np.degrees(phi[after][np.argmax(np.abs(phi[after]))]))
    return [
        Check("steady heel in the 35 deg turn", steady, "deg", f"|heel| <= {HEEL_LIMIT:g} deg (stated limit)",
              abs(steady) <= HEEL_LIMIT),
        Check("largest heel in the turn", largest, "deg", f"|heel| <= {HEEL_LIMIT:g} deg (stated limit)",
              abs(largest) <= HEEL_LIMIT),
        Check("roll amplitude at the end of the turn", roll, "deg",
              f"<= {ROLL_SETTLED:g} deg: the roll has settled", roll <= ROLL_SETTLED),
    ]
