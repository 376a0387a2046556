"""The main particulars an early design has, read from a YAML file with the path of every field in errors."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import ScenarioError
from ..forces.wind import Sails, SailsInputs
from ..forces.windage import Windage, WindageInputs
from ..scenario.keys import Key, table
from ..scenario.schema import Node
from ..scenario.yamlfile import key_lines, located_in_file, read_text, read_yaml

RHO_SEA = 1025.0  # kg/m^3, sea water

PARTICULARS_INPUT_KEYS = table(
    "particulars file",
    "The input of `shipsym vessel estimate`: what an early design has. Values take units.",
    name=Key("the ship's name", "string"),
    lpp=Key("length between perpendiculars Lpp", "length", positive=True),
    beam=Key("moulded beam B", "length", positive=True),
    draught=Key("mean draught d (even keel)", "length", positive=True,
                condition="draught, or draught_fore and draught_aft"),
    draught_fore=Key("draught at the forward perpendicular", "length", positive=True,
                     condition="with draught_aft, instead of draught"),
    draught_aft=Key("draught at the aft perpendicular", "length", positive=True,
                    condition="with draught_fore, instead of draught"),
    displacement_volume=Key("displaced volume", "volume", positive=True,
                            condition="one of displacement_volume or block_coefficient"),
    block_coefficient=Key("block coefficient C_b", between=(0.3, 0.95),
                          condition="one of displacement_volume or block_coefficient"),
    lcb_percent=Key("LCB forward of midship, % of Lpp", between=(-10.0, 10.0)),
    kg=Key("height of G above the keel (loading condition)", "length", positive=True),
    service_speed=Key("service speed (approach speed of the manoeuvres; R'_0 is taken there)", "speed",
                      positive=True),
    water_density=Key("water density", "density", required=False, default=RHO_SEA, positive=True,
                      why_default="sea water"),
    rudder=Key("the rudder {area, span}", "mapping", keys=table(
        "rudder", area=Key("movable rudder area A_R", "area", positive=True),
        span=Key("rudder span H_R", "length", positive=True))),
    propeller=Key("the propeller {diameter, pitch_ratio, area_ratio, blades}", "mapping", keys=table(
        "propeller", diameter=Key("diameter D_P", "length", positive=True),
        pitch_ratio=Key("pitch ratio P/D at 0.7 R", between=(0.5, 1.4)),
        area_ratio=Key("expanded blade area ratio A_E/A_0", between=(0.3, 1.05)),
        blades=Key("number of blades", "integer", between=(2, 7)))),
    windage=Key("the wind areas, for the windage model (Blendermann 1994): written into the vessel file",
                "mapping", required=False, keys=Windage.KEYS, why_default="no windage model"),
    sails=Key("the sails, for the sails model (ORC soft sails): written into the vessel file", "mapping",
              required=False, keys=Sails.KEYS, why_default="no sails"),
)


@dataclass(frozen=True)
class Particulars:
    """Main particulars, SI."""

    name: str
    lpp: float
    beam: float
    draught_fore: float
    draught_aft: float
    volume: float
    lcb_percent: float
    kg: float
    service_speed: float
    rho: float
    rudder_area: float
    rudder_span: float
    propeller_diameter: float
    pitch_ratio: float
    area_ratio: float
    blades: int
    windage: WindageInputs | None = None  #: the wind areas, if given
    sails: SailsInputs | None = None  #: the sails, if given

    @property
    def draught(self) -> float:
        """Mean draught d."""
        return 0.5 * (self.draught_fore + self.draught_aft)

    @property
    def trim(self) -> float:
        """Trim by the stern tau = d_aft - d_fore (m)."""
        return self.draught_aft - self.draught_fore

    @property
    def block_coefficient(self) -> float:
        return self.volume / (self.lpp * self.beam * self.draught)


def parse_particulars(node: Node) -> Particulars:
    node.schema = PARTICULARS_INPUT_KEYS
    q = node.quantity
    lpp, beam = q("lpp", "length", positive=True), q("beam", "length", positive=True)
    if node.has("draught"):
        d = q("draught", "length", positive=True)
        d_f = d_a = d
    elif not (node.has("draught_fore") or node.has("draught_aft")):
        raise ScenarioError(node.sub("draught"), "missing: give draught (even keel), or draught_fore and "
                                                 "draught_aft")
    else:
        d_f, d_a = q("draught_fore", "length", positive=True), q("draught_aft", "length", positive=True)
    d_m = 0.5 * (d_f + d_a)
    if node.one_of("displacement_volume", "block_coefficient") == "displacement_volume":
        volume = q("displacement_volume", "volume", positive=True)
        cb = volume / (lpp * beam * d_m)
        if not 0.3 <= cb <= 0.95:
            raise ScenarioError(node.sub("displacement_volume"), f"gives C_b = {cb:.3f}; expected 0.3 … 0.95")
    else:
        volume = node.number("block_coefficient", between=(0.3, 0.95)) * lpp * beam * d_m
    rudder, prop = node.node("rudder"), node.node("propeller")
    p = Particulars(
        name=_one_line(node.string("name"), node.sub("name")), lpp=lpp, beam=beam, draught_fore=d_f,
        draught_aft=d_a, volume=volume,
        lcb_percent=node.number("lcb_percent", between=(-10.0, 10.0)), kg=q("kg", "length", positive=True),
        service_speed=q("service_speed", "speed", positive=True),
        rho=q("water_density", "density", RHO_SEA, positive=True),
        rudder_area=rudder.quantity("area", "area", positive=True),
        rudder_span=rudder.quantity("span", "length", positive=True),
        propeller_diameter=prop.quantity("diameter", "length", positive=True),
        pitch_ratio=prop.number("pitch_ratio", between=(0.5, 1.4)),
        area_ratio=prop.number("area_ratio", between=(0.3, 1.05)),
        blades=int(prop.number("blades", integer=True, between=(2, 7))),
        windage=Windage.parse(node.node("windage"), None) if node.has("windage") else None,
        sails=Sails.parse(node.node("sails"), None) if node.has("sails") else None,
    )
    rudder.finish()
    prop.finish()
    node.finish()
    refuse_absurd(p, node)
    return p


#: proportions no displacement ship has, each (low, high): outside them a value is a mistake (a unit, a swapped
#: key), not a ship beyond the regressions' databases (which only warns)
ABSURD = {
    "L/B": (2.0, 15.0),  # catamaran hulls and barges aside, ships have 3.5 … 10
    "B/d": (0.8, 10.0),
    "propeller diameter / aft draught": (0.1, 1.0),  # the propeller is under water
    "rudder span / aft draught": (0.1, 1.5),
    "rudder area / (Lpp d)": (0.003, 0.08),  # Lloyd's and DNV guidance: 1.5 … 3 % for single-screw ships
    "Froude number V / sqrt(g Lpp)": (0.0, 0.6),  # beyond 0.6 a hull planes: no displacement-ship method holds
    "water density [kg/m^3]": (950.0, 1100.0),  # fresh to dense brine
    "trim / Lpp": (-0.05, 0.05),  # ships trim by 1-2 % of Lpp at most
    "windage centre_x / Lpp": (-0.5, 0.5),  # the centroid of the lateral area is on the ship
    "windage length_overall / Lpp": (1.0, 1.3),
    "air density [kg/m^3]": (0.9, 1.5),  # air at sea level, -30 … +45 deg C
    "sail area / Lpp^2": (0.0, 1.0),
}


def refuse_absurd(p: Particulars, node: Node) -> None:
    """Refuse particulars whose proportions no ship has, naming the key and the ratio."""
    checks = [
        ("L/B", p.lpp / p.beam, "beam"),
        ("B/d", p.beam / p.draught, "beam"),
        ("propeller diameter / aft draught", p.propeller_diameter / p.draught_aft, "propeller.diameter"),
        ("rudder span / aft draught", p.rudder_span / p.draught_aft, "rudder.span"),
        ("rudder area / (Lpp d)", p.rudder_area / (p.lpp * p.draught), "rudder.area"),
        ("Froude number V / sqrt(g Lpp)", p.service_speed / (9.81 * p.lpp) ** 0.5, "service_speed"),
        ("water density [kg/m^3]", p.rho, "water_density"),
        ("trim / Lpp", p.trim / p.lpp, "draught_aft"),
    ]
    if p.windage is not None:
        w = p.windage
        checks += [("windage centre_x / Lpp", w.centre_x / p.lpp, "windage.centre_x"),
                   ("windage length_overall / Lpp", w.length_overall / p.lpp, "windage.length_overall"),
                   ("air density [kg/m^3]", w.air_density, "windage.air_density")]
    if p.sails is not None:
        checks.append(("air density [kg/m^3]", p.sails.air_density, "sails.air_density"))
        for k, sail in enumerate(p.sails.sails):
            checks.append(("sail area / Lpp^2", sail.area / p.lpp**2, f"sails.sails[{k}].area"))
            if not sail.position[2] < 0:
                raise ScenarioError(node.sub(f"sails.sails[{k}].z"), f"z = {sail.position[2]:g} m puts the sail's "
                                    "centre of effort at or below the waterline (z is down): a sail stands above it")
    for label, value, key in checks:
        low, high = ABSURD[label]
        if not low <= value <= high:
            raise ScenarioError(node.sub(key), f"gives {label} = {value:.3g}; no ship has it outside {low:g} … "
                                f"{high:g} (a unit or a key mistaken?)")


def _one_line(name: str, path: str) -> str:
    """A ship's name is one line of printable text (it heads the vessel file and names results)."""
    if not name.strip() or any(not c.isprintable() for c in name):
        raise ScenarioError(path, f"expected a ship's name on one line of printable text; got {name!r}")
    return name


def read_particulars(path: str | Path) -> Particulars:
    """Read a particulars file, the input of ``shipsym vessel estimate`` (keys: ``shipsym schema particulars``).

    Parameters
    ----------
    path : str or os.PathLike
        The YAML file: Lpp, B, draughts, displacement or C_b, LCB, KG, service speed, rudder, propeller; values
        with units (``320 m``, ``15.5 kn``).

    Returns
    -------
    Particulars
        SI values.

    Raises
    ------
    ScenarioError
        Naming the file, the key and its line.
    """
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("", f"no such particulars file: {path}")
    text = read_text(path)
    data = read_yaml(text, path.name)
    try:
        return parse_particulars(Node(data, "", path.parent))
    except ScenarioError as exc:
        raise located_in_file(exc, path.name, key_lines(text)) from None
