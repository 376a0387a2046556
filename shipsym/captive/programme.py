"""A captive-test programme file: the ship, the carriage and the tests (see scenarios/kvlcc2_captive.yaml).

Test types (ITTC 7.5-02-06-02; Yasukawa & Yoshimura 2015): `static_drift` (drift angles), `static_rudder`
(rudder angles at beta = 0), `drift_rudder` (their grid), `circular_motion` (non-dimensional yaw rates
r' = r L / U, each with drift angles: the rotating arm), `pure_sway`, `pure_yaw` and `pure_surge` (the planar
motion mechanism: amplitudes and frequencies w' = w L / U, or with units). Every test may give its own
`speed` and `propeller_speed`; the carriage's are the defaults.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ScenarioError
from ..loading.study_file import load_ship, open_study_file
from ..loading.transforms import extra_force_column
from ..scenario.yamlfile import path_argument
from ..scenario.schema import Node
from ..scenario.spec import Scenario

TEST_TYPES = ("static_drift", "static_rudder", "drift_rudder", "circular_motion", "pure_sway", "pure_yaw",
              "pure_surge")
PMM_TYPES = ("pure_sway", "pure_yaw", "pure_surge")
#: defaults of the carriage (non-dimensional times: in units of L/U, the time the ship takes to run its length)
SETTLE_LENGTHS = 10.0  # ship lengths run before and while a steady test is averaged
MEAN_FRACTION = 0.5  # the last half of a steady test is averaged
TRANSIENT_PERIODS = 2  # PMM periods discarded before the Fourier analysis
ANALYSED_PERIODS = 3  # whole PMM periods analysed
SAMPLES = 400  # outputs per test (one compiled loop for every test: the step follows each test's duration)


@dataclass(frozen=True)
class CaptiveTest:
    """One test: its type and the carriage's numbers (SI)."""

    kind: str
    speed: float  #: U, m/s
    propeller_speed: float  #: rad/s
    drift_angle: float = 0.0  #: rad
    rudder_angle: float = 0.0  #: rad
    yaw_rate: float = 0.0  #: r' (non-dimensional)
    frequency: float = 0.0  #: w' (non-dimensional)
    amplitude: float = 0.0  #: PMM amplitude: m (sway, surge) or rad (yaw, the heading amplitude)

    @property
    def pmm(self) -> bool:
        return self.kind in PMM_TYPES

    def omega(self, length: float) -> float:
        return self.frequency * self.speed / length

    def carriage(self, length: float) -> dict[str, float]:
        """The carriage parameters (`captive.*`) of this test."""
        w = self.omega(length)
        values = {"speed": self.speed, "drift_angle": self.drift_angle, "yaw_rate": self.yaw_rate * self.speed / length,
                  "surge_amplitude": 0.0, "sway_amplitude": 0.0, "frequency": w, "yaw_follows_track": 0.0}
        if self.kind == "pure_sway":
            values["sway_amplitude"] = self.amplitude
        elif self.kind == "pure_surge":
            values["surge_amplitude"] = self.amplitude
        elif self.kind == "pure_yaw":  # the track's amplitude that gives the heading amplitude psi_0
            values["sway_amplitude"] = self.speed * np.tan(self.amplitude) / w
            values["yaw_follows_track"] = 1.0
        return values

    def duration(self, length: float, settle: float, transient: int, periods: int) -> float:
        if self.pmm:
            return (transient + periods) * 2 * np.pi / self.omega(length)
        return settle * length / self.speed


@dataclass(frozen=True)
class CaptiveSpec:
    name: str
    text: str
    ship: Scenario
    tests: tuple[CaptiveTest, ...]
    free: tuple[str, ...]  #: DOFs among heave, roll, pitch left free
    rig: tuple[tuple[list[float], str], ...] | None  #: carriage force directions for x, y, psi (None: default)
    settle: float = SETTLE_LENGTHS
    transient_periods: int = TRANSIENT_PERIODS
    periods: int = ANALYSED_PERIODS
    samples: int = SAMPLES
    path: Path | None = field(default=None, compare=False)

    @property
    def length(self) -> float:
        return float(self.ship.vessel.particulars["lpp"])


def _values(node: Node, key: str, dimension: str, *, nondimensional: bool = False,
            default: list | None = None) -> list[float]:
    """A sweep: values with units (or plain numbers where `nondimensional`), a list or {from, to, step}."""
    dim = None if nondimensional else dimension
    return node.grid(key, dim) if default is None else node.grid(key, dim, default)


def _expand(t: Node, kind: str, speed: float, rpm: float, length: float, where: str) -> list[CaptiveTest]:
    limit = np.radians(89.0)

    def angles(key: str, default=None) -> list[float]:
        values = _values(t, key, "angle", default=default)
        for k, v in enumerate(values):
            if abs(v) > limit:
                raise ScenarioError(f"{t.sub(key)}[{k}]", f"expected |angle| < 89 deg; got {np.degrees(v):g} deg")
        return values

    base = dict(speed=speed, propeller_speed=rpm)
    if kind == "static_drift":
        return [CaptiveTest(kind, drift_angle=b, **base) for b in angles("drift_angle")]
    if kind == "static_rudder":
        return [CaptiveTest(kind, rudder_angle=d, **base) for d in angles("rudder_angle")]
    if kind == "drift_rudder":
        return [CaptiveTest(kind, drift_angle=b, rudder_angle=d, **base)
                for b, d in itertools.product(angles("drift_angle"), angles("rudder_angle"))]
    if kind == "circular_motion":
        rates = _values(t, "yaw_rate", "", nondimensional=True)
        for k, r in enumerate(rates):
            if r == 0:
                raise ScenarioError(f"{t.sub('yaw_rate')}[{k}]", "a circular motion needs r' != 0 (its radius is "
                                                                  "L / r'); a straight run is a static_drift test")
            if abs(r) > 2.0:
                raise ScenarioError(f"{t.sub('yaw_rate')}[{k}]", f"expected |r'| <= 2 (a radius of half a ship "
                                                                  f"length); got {r:g}")
        return [CaptiveTest(kind, drift_angle=b, yaw_rate=r, **base)
                for r, b in itertools.product(rates, angles("drift_angle", ["0 deg"]))]
    # PMM: frequencies non-dimensional or in rad/s; amplitudes of sway and surge non-dimensional (of L) or lengths
    raw_w = t.raw("frequency")
    dimensional = any(isinstance(v, str) for v in (raw_w if isinstance(raw_w, list) else [raw_w]))
    freqs = _values(t, "frequency", "angular_speed", nondimensional=not dimensional)
    if dimensional:
        freqs = [w * length / speed for w in freqs]
    for k, w in enumerate(freqs):
        if not w > 0:
            raise ScenarioError(f"{t.sub('frequency')}[{k}]", f"expected a positive frequency; got {w:g}")
    if kind == "pure_yaw":
        amps = angles("amplitude")
    else:
        raw_a = t.raw("amplitude")
        of_length = not isinstance(raw_a, str) and not (
            isinstance(raw_a, list) and any(isinstance(v, str) for v in raw_a)
        )
        amps = ([a * length for a in _values(t, "amplitude", "", nondimensional=True)] if of_length else
                _values(t, "amplitude", "length"))
    for k, a in enumerate(amps):
        if not a > 0:
            shown = (f"{np.degrees(a):g} deg" if kind == "pure_yaw" else f"{a / length:g} (of L)" if of_length
                     else f"{a:g} m")
            raise ScenarioError(f"{t.sub('amplitude')}[{k}]", f"expected a positive amplitude; got {shown}")
    return [CaptiveTest(kind, frequency=w, amplitude=a, **base) for a, w in itertools.product(amps, freqs)]


#: what the carriage sets in the ship scenario: an edit there changes nothing
CARRIAGE_SETS = {
    "initial*": "the carriage sets the initial state and the motion (carriage.speed, the tests' angles and rates)",
    "forcing*": "the carriage forces x, y, psi and roll (carriage.rig, carriage.free)",
    "forces.*.command*": "each test sets the rudder angle (rudder_angle)",
    "simulation.t_end": "each test's duration follows from carriage.settle_lengths or its periods",
    "simulation.output_step": "carriage.samples sets the outputs per test",
    "simulation.solver": "captive tests run one compiled fixed-step RK4 loop (simulation.dt)",
    "simulation.t_start": "every test starts at t = 0",
}


def load_captive_spec(path: str | Path) -> CaptiveSpec:
    """Read a captive-test programme file (see ``scenarios/kvlcc2_captive.yaml``).

    Parameters
    ----------
    path : str or os.PathLike
        The YAML file.

    Returns
    -------
    CaptiveSpec
        The ship, the carriage and the tests.
    """
    path = path_argument(path, "load_captive_spec")
    text, top, name = open_study_file(path, "captive-test")
    ship = load_ship(top, overridden=CARRIAGE_SETS)
    if "lpp" not in ship.vessel.particulars or "draught" not in ship.vessel.particulars:
        raise ScenarioError("ship.file", "captive tests need the vessel's particulars lpp and draught")
    if ship.forcing is not None:
        raise ScenarioError("ship.file", "the captive ship must be free in its scenario: the carriage forces it")
    if ship.environment.waves is not None:
        raise ScenarioError("ship.file", "captive tests run in calm water (their steady values and PMM harmonics "
                                         "assume it): remove environment.waves")
    length = float(ship.vessel.particulars["lpp"])
    c = top.node("carriage")
    speed = c.quantity("speed", "speed", positive=True)
    propeller = ship.find_force("propeller")
    if propeller is not None and propeller.inputs.speed.table is not None:
        raise ScenarioError("ship.file", f"the propeller's speed is a table ({propeller.name}.speed): each captive "
                                         "test holds it constant; give the ship a constant speed (carriage."
                                         "propeller_speed or a test's propeller_speed then sets it)")
    ship_rpm = propeller.inputs.speed.constant if propeller is not None else 0.0
    rpm = c.quantity("propeller_speed", "angular_speed", ship_rpm, nonnegative=True)
    free = tuple(c.list("free", ["heave", "pitch"]))
    for k, dof in enumerate(free):
        if dof not in ("heave", "roll", "pitch"):
            raise ScenarioError(f"{c.sub('free')}[{k}]", f"expected heave, roll or pitch; got {dof!r}")
        if dof in free[:k]:
            raise ScenarioError(f"{c.sub('free')}[{k}]", f"{dof} is listed twice")
    dof_names = {"heave": "z", "roll": "phi", "pitch": "theta"}
    rig = None
    if c.has("rig"):
        cols = c.list("rig")
        if len(cols) != 3:
            raise ScenarioError(c.sub("rig"), f"expected 3 force directions (for x, y, psi); got {len(cols)}")
        rig = tuple(extra_force_column(item, f"{c.sub('rig')}[{j}]") for j, item in enumerate(cols))
    settle = c.number("settle_lengths", SETTLE_LENGTHS, positive=True)
    transient = int(c.number("transient_periods", TRANSIENT_PERIODS, integer=True, nonnegative=True))
    periods = int(c.number("periods", ANALYSED_PERIODS, integer=True, positive=True))
    samples = int(c.number("samples", SAMPLES, integer=True, between=(50, 100000)))
    c.finish()
    tests: list[CaptiveTest] = []
    items = top.list("tests")
    if not items:
        raise ScenarioError("tests", "expected at least one test")
    for k, item in enumerate(items):
        t = Node(item, f"tests[{k}]", path.parent)
        kind = t.string("type", choices=TEST_TYPES)
        t_speed = t.quantity("speed", "speed", speed, positive=True)
        t_rpm = t.quantity("propeller_speed", "angular_speed", rpm, nonnegative=True)
        tests += _expand(t, kind, t_speed, t_rpm, length, t.path)
        t.finish()
    top.finish()
    rudder = ship.find_force("rudder")
    for test in tests:
        if test.rudder_angle and rudder is None:
            raise ScenarioError("tests", "rudder angles need a rudder model in the ship scenario")
        if rudder is not None and abs(test.rudder_angle) > rudder.inputs.max_angle:
            raise ScenarioError(
                "tests",
                f"a {test.kind} test at {np.degrees(test.rudder_angle):g} deg of rudder: beyond "
                f"the rudder's limit of ±{np.degrees(rudder.inputs.max_angle):g} deg",
            )
    return CaptiveSpec(name, text, ship, tuple(tests), tuple(dof_names[d] for d in free), rig, settle, transient,
                       periods, samples, path)
