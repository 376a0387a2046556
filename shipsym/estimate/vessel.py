"""A complete vessel file from main particulars: every value written with its formula and source."""
from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field

from ..errors import ScenarioError
from ..forces.holtrop_mennen import HoltropMennenHull, holtrop_mennen_components
from ..forces.mmg_hull import ABS_TERMS, N_TERMS, X_TERMS, Y_TERMS
from ..scenario.units import DEGREE
from ..version import __version__
from . import regressions as R
from .particulars import Particulars

#: the hull-derivative methods `--method` chooses: Kijima et al. (full hulls, with the trim correction),
#: Yoshimura & Masumoto (fine hulls: cubic terms and their interaction set), or Kijima's with the linear
#: derivatives by Clarke et al.
METHODS = ("kijima", "yoshimura", "clarke")

# stated assumptions (not from a regression), each named where it is written
RUDDER_RATE = 2.34 * DEGREE  # rad/s: 35 deg to 30 deg the other side in 28 s (SOLAS II-1/29)
RUDDER_MAX = 35 * DEGREE  # rad, the usual hard-over angle
KAPPA = 0.5  # slipstream at the rudder half developed (momentum theory, rudder close behind the propeller)
SEA_WATER_NU = 1.18831e-6  # m^2/s, sea water at 15 deg C (ITTC 7.5-02-01-03)
GRAVITY = 9.81  # m/s^2


class EstimateWarning(UserWarning):
    """Particulars outside a regression's database."""


@dataclass(frozen=True)
class Entry:
    """One key of the vessel file: its value (SI or non-dimensional), how it is written, and why."""

    key: str
    value: float | str | list | FlowList
    unit: str = ""  #: the unit it is written in ('m', 't', 'deg/s'); '' for a plain number
    comment: str = ""
    scale: float = 1.0  #: SI value / written value (1000 for tonnes)

    def text(self) -> str:
        if isinstance(self.value, bool):
            v = "true" if self.value else "false"
        elif isinstance(self.value, str):
            v = self.value
        elif isinstance(self.value, list):
            v = "[" + ", ".join(f"{x:.6g}" for x in self.value) + "]"
        else:
            v = f"{self.value / self.scale:.6g}" + (f" {self.unit}" if self.unit else "")
        return v


@dataclass(frozen=True)
class FlowList:
    """A YAML block list of flow mappings, each written on its own line."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class Section:
    key: str
    entries: tuple["Entry | Section", ...]
    comment: str = ""


@dataclass(frozen=True)
class EstimatedVessel:
    """The estimated vessel file's content, and the warnings of regressions used outside their range."""

    particulars: Particulars
    method: str
    sections: tuple[Entry | Section, ...]
    warnings: tuple[str, ...] = field(default=())

    def value(self, path: str) -> float:
        """An entry's value (SI) by its dotted path, e.g. 'models.mmg_hull.Y_v'."""
        items: tuple = self.sections
        *heads, last = path.split(".")
        for head in heads:
            items = next(s for s in items if isinstance(s, Section) and s.key == head).entries
        entry = next(e for e in items if isinstance(e, Entry) and e.key == last)
        return entry.value


def _e(key: str, est: R.Estimate, unit: str = "", scale: float = 1.0) -> Entry:
    """An entry commented with its formula, source and (for a regression) the range of its database."""
    rng = R.RANGES.get(est.source)
    return Entry(key, est.value, unit, f"{est.formula} [{est.source}" + (f"; {rng.text()}]" if rng else "]"), scale)


def outside_databases(p: Particulars, estimates: tuple[dict[str, R.Estimate], ...]) -> list[str]:
    """One line per regression used whose database the particulars are outside of, naming the ratios and the
    coefficients it gave."""
    used: dict[str, list[str]] = {}
    for group in estimates:
        for key, est in group.items():
            used.setdefault(est.source, []).append(key)
    lines = []
    for source, keys in used.items():
        rng = R.RANGES.get(source)
        outside = rng.outside(p) if rng else []
        if outside:
            lines.append(f"{source}: {', '.join(outside)} outside the regression's database (used for "
                         f"{', '.join(keys)})")
    return lines


#: the least initial GM_T an estimate writes without being told to (IMO 2008 IS Code, Part A 2.2: GM_0 of at
#: least 0.15 m); a smaller one is an input error far more often than a design
MIN_GM = 0.15  # m


def estimate_vessel(p: Particulars, method: str = "kijima", allow_low_gm: bool = False) -> EstimatedVessel:
    """Every coefficient of a vessel file from main particulars, by published regressions.

    Parameters
    ----------
    p : Particulars
        From `read_particulars`.
    method : {"kijima", "yoshimura", "clarke"}
        The hull derivatives: Kijima et al. 1990 (full hulls; ``|v'|v'`` and ``|r'|r'`` terms, the trim
        correction), Yoshimura & Masumoto 2011 (fine hulls; cubic terms and their interaction coefficients, even
        keel), or Kijima's with the linear ones by Clarke et al. 1983. The sources of every value are named in
        ``shipsym/estimate/regressions.py``.

    Returns
    -------
    EstimatedVessel
        The vessel file's content, each value with its formula, source and database range; ``value(path)``
        gives one (``"models.mmg_hull.Y_v"``), non-dimensional as in the MMG standard method or SI.

    allow_low_gm : bool
        Write a GM_T below MIN_GM (0.15 m), zero or negative (an unstable ship) with a warning, instead of refusing
        it.

    Raises
    ------
    ScenarioError
        An unknown method; a GM_T below 0.15 m (the IMO intact-stability minimum) unless `allow_low_gm`.

    Warns
    -----
    EstimateWarning
        Once per regression whose database the particulars are outside of, naming the ratios and the
        coefficients it gave.
    """
    if method not in METHODS:
        raise ScenarioError("method", f"expected one of {', '.join(METHODS)}; got {method!r}")
    for f in dataclasses.fields(p):  # Particulars made in Python (not read from a file) are checked here
        value = getattr(p, f.name)
        if isinstance(value, float) and not math.isfinite(value):
            raise ScenarioError(f.name, f"expected a finite number; got {value!r}")
    L, B, d = p.lpp, p.beam, p.draught
    mass = p.rho * p.volume
    c_wp = R.waterplane_coefficient(p)
    c_m = R.midship_coefficient_kerlen(p)
    kb = R.centre_of_buoyancy_height(p, c_wp.value)
    bm_t = R.transverse_metacentric_radius(p, c_wp.value)
    gm = kb.value + bm_t.value - p.kg
    low_gm = None
    if gm < MIN_GM:
        what = (f"GM_T = KB + BM_T - KG = {kb.value:.3g} + {bm_t.value:.3g} - {p.kg:.3g} = {gm:.3g} m, below "
                f"the IMO intact-stability minimum of {MIN_GM:g} m" + (" (the ship is unstable upright)" if gm <= 0
                                                                      else ""))
        if not allow_low_gm:
            raise ScenarioError("kg", f"{what}: check KG (the centre of gravity above the keel), or write it anyway "
                                      "with --allow-low-gm")
        low_gm = f"{what}; written as asked (--allow-low-gm)"
    bm_l = R.longitudinal_metacentric_radius(p, c_wp.value)
    area_wp = c_wp.value * L * B
    wetted = R.wetted_surface_holtrop(p, c_m.value, c_wp.value)
    kxx, kyy = 0.40 * B, 0.25 * L
    i_xx, i_yy = mass * kxx**2, mass * kyy**2

    m_x = R.surge_added_mass(p)
    m_y = R.sway_added_mass_clarke(p)
    J_z = R.yaw_added_inertia_clarke(p)
    w_P0 = R.wake_fraction_taylor(p)
    t_P = R.thrust_deduction(w_P0.value)
    surge = R.surge_derivatives_yoshimura(p, m_y.value, p.lcb_percent / 100)
    if method == "yoshimura":
        linear = R.linear_derivatives_yoshimura(p, m_x.value)
        nonlinear = R.cubic_derivatives_yoshimura(p)
        interaction = R.interaction_yoshimura(p, w_P0.value)
    else:
        linear = R.linear_derivatives_kijima(p, m_x.value) if method == "kijima" else R.linear_derivatives_clarke(p)
        nonlinear = R.nonlinear_derivatives_kijima(p)
        interaction = R.interaction_kijima(p) | {
            "kappa": R.Estimate(KAPPA, "slipstream half developed at the rudder (momentum theory)", "assumed")}
    f_alpha = R.rudder_lift_gradient_fujii(p)
    out_of_range = outside_databases(p, (linear, nonlinear, surge, interaction)) + ([low_gm] if low_gm else [])
    if method == "yoshimura" and p.trim != 0:
        out_of_range.append(f"{R.YOSHIMURA_2012}: trim {p.trim:.3g} m not accounted for (even-keel formulas; "
                            "--method kijima has a trim correction)")
    for w in out_of_range:
        warnings.warn(w, EstimateWarning, stacklevel=2)

    def nonlinear_entry(key: str) -> Entry:
        if key in nonlinear:
            return _e(key, nonlinear[key])
        return Entry(key, 0.0, comment=f"{nonlinear['Y_vvr'].source} has |v'|v' and |r'|r' terms instead")

    lwl = 1.02 * L
    hm = HoltropMennenHull(L=lwl, B=B, T=d, T_F=p.draught_fore, volume=p.volume,
                           lcb=p.lcb_percent, A_BT=0.0, h_B=0.0, C_M=c_m.value, C_WP=c_wp.value, A_T=0.0,
                           S=wetted.value, S_app=2 * p.rudder_area, k2_app=1.5)
    R_T = float(holtrop_mennen_components(hm, p.service_speed, p.rho, SEA_WATER_NU, GRAVITY)["R_T"])
    R_0 = R_T / (0.5 * p.rho * L * d * p.service_speed**2)
    x_P = -0.5 + p.propeller_diameter / L

    hull = Section("mmg_hull", (
        _e("m_x", m_x), _e("m_y", m_y), _e("J_z", J_z),
        Entry("R_0", R_0, comment=f"Holtrop & Mennen (1982) R_T at the service speed {p.service_speed:.4g} m/s "
              f"(Fn {p.service_speed / math.sqrt(GRAVITY * L):.3f}; L_wl = 1.02 Lpp, no bulb, S_app = 2 A_R, "
              f"assumed) / (1/2 rho L d U^2)"),
        *(_e(k, surge[k]) for k in X_TERMS),
        *(_e(k, linear[k]) for k in ("Y_v", "Y_r")), *(nonlinear_entry(k) for k in Y_TERMS[2:]),
        *(_e(k, linear[k]) for k in ("N_v", "N_r")), *(nonlinear_entry(k) for k in N_TERMS[2:]),
        *(_e(k, nonlinear[k]) for k in ABS_TERMS if k in nonlinear),
        Entry("force_depth", d / 2, "m", "lateral force at half draught (assumed)"),
    ), f"hull derivatives: linear by {linear['Y_v'].source}, nonlinear by {nonlinear['Y_vvr'].source}, surge by "
       f"{surge['X_vv'].source}; added masses m_y, J_z by Clarke et al. (1983)")
    propeller = Section("propeller", (
        Entry("diameter", p.propeller_diameter, "m", "given"),
        _e("thrust_deduction", t_P), _e("wake_fraction", w_P0),
        Entry("x_position", x_P, comment="x'_P = -1/2 + D_P / Lpp: one diameter forward of the aft perpendicular "
              "(assumed)"),
        Entry("wake_C1", 2.0, comment="drift correction of the wake, assumed as the KVLCC2's (Yasukawa & "
              "Yoshimura 2015): no regression in the sources used"),
        Entry("wake_C2_positive", 1.6, comment="as wake_C1"), Entry("wake_C2_negative", 1.1, comment="as wake_C1"),
        Entry("kt_model", "wageningen", comment="open water by the Wageningen B-series"),
        Entry("blades", float(p.blades), comment="given"), Entry("pitch_ratio", p.pitch_ratio, comment="given"),
        Entry("area_ratio", p.area_ratio, comment="given"),
    ))
    rudder = Section("rudder", (
        Entry("area", p.rudder_area, "m^2", "given"), Entry("span", p.rudder_span, "m", "given"),
        *(_e(k, interaction[k]) for k in ("t_R", "a_H", "x_H")),
        Entry("x_R", -0.5, comment="at the aft perpendicular (the MMG standard's convention)"),
        *(_e(k, interaction[k]) for k in ("gamma_R_negative", "gamma_R_positive", "l_R")),
        _e("epsilon", interaction["epsilon"]), _e("kappa", interaction["kappa"]),
        _e("f_alpha", f_alpha),
        Entry("force_depth", d - p.rudder_span / 2, "m", "mid-span of a rudder reaching the keel (assumed)"),
        Entry("rate_limit", RUDDER_RATE, "deg/s", "SOLAS II-1/29: 35 deg to 30 deg the other side in 28 s",
              DEGREE),
        Entry("max_angle", RUDDER_MAX, "deg", "the usual hard-over angle", DEGREE),
    ))
    hydrostatics = Section("linear_hydrostatics", (
        Entry("waterplane_area", area_wp, "m^2", f"C_wp L B, C_wp = {c_wp.formula} = {c_wp.value:.4f} "
              f"[{c_wp.source}]"),
        Entry("gm_transverse", kb.value + bm_t.value - p.kg, "m",
              f"KB + BM_T - KG: KB = {kb.formula} [{kb.source}], BM_T = {bm_t.formula} [{bm_t.source}]"),
        Entry("gm_longitudinal", kb.value + bm_l.value - p.kg, "m", f"KB + BM_L - KG, BM_L = {bm_l.formula} "
              f"[{bm_l.source}]"),
        Entry("centre_of_flotation_x", p.lcb_percent / 100 * L, "m", "at the LCB (assumed)"),
    ))
    damping = Section("linear_damping", (Section("critical_fraction", (
        Entry("heave", 0.2), Entry("roll", 0.05), Entry("pitch", 0.2)),
        "fractions of critical damping, assumed (until radiation and roll damping replace them)"),))
    sections = (
        Entry("name", p.name),
        Entry("source", f"estimated from main particulars by shipsym {__version__} (vessel estimate, method "
              f"{method})"),
        Entry("reference_density", p.rho, "kg/m^3"),
        Entry("mass", mass, "t", "rho V", 1000.0),
        Section("centre_of_gravity", (
            Entry("x", p.lcb_percent / 100 * L, "m", "above the LCB (the given trim is the equilibrium)"),
            Entry("y", 0.0, "m"),
            Entry("z", d - p.kg, "m", "d - KG (z down from the waterline)"))),
        Section("radii_of_gyration", (
            Entry("kxx", kxx, "m", "0.40 B (usual fraction, 0.35 … 0.40 B)"),
            Entry("kyy", kyy, "m", "0.25 Lpp (usual fraction)"), Entry("kzz", kyy, "m", "0.25 Lpp (usual fraction)"))),
        Section("added_mass", (Section("diagonal", (
            Entry("heave", p.rho * math.pi / 8 * B**2 * L * 0.9, "kg", "rho pi/8 B^2 Lpp 0.9 (2-D strips, assumed)"),
            Entry("roll", 0.2 * i_xx, "kg*m^2", "0.2 I_xx (assumed)"),
            Entry("pitch", 0.9 * i_yy, "kg*m^2", "0.9 I_yy (assumed)"))),)),
        Section("particulars", (
            Entry("lpp", L, "m"), Entry("beam", B, "m"), Entry("draught", d, "m"),
            Entry("draught_fore", p.draught_fore, "m"), Entry("draught_aft", p.draught_aft, "m"),
            Entry("displacement_volume", p.volume, "m^3"), Entry("block_coefficient", p.block_coefficient),
            Entry("lcb_percent", p.lcb_percent), Entry("waterline_length", lwl, "m", "1.02 Lpp (assumed)"),
            _e("wetted_surface", wetted, "m^2"))),
        Section("models", (hydrostatics, damping, hull, propeller, rudder, *windage_sections(p))),
    )
    return EstimatedVessel(p, method, sections, tuple(out_of_range))


def windage_sections(p: Particulars) -> tuple[Section, ...]:
    """The windage and sails models' data, as the particulars give them (SI, with units)."""
    out = []
    if p.windage is not None:
        w = p.windage
        coefficients = (Entry("ship_type", w.ship_type, comment="Blendermann (1994), as tabled by Fossen (2021)")
                        if w.ship_type != "given" else
                        Section("coefficients", tuple(Entry(k, v, comment="given") for k, v in
                                                      zip(("cd_t", "cd_l_af_bow", "cd_l_af_stern", "delta", "kappa"),
                                                          w.coefficients))))
        out.append(Section("windage", (
            Entry("wind", w.wind), Entry("air_density", w.air_density, "kg/m^3"),
            Entry("frontal_area", w.frontal_area, "m^2", "given"), Entry("lateral_area", w.lateral_area, "m^2",
                                                                         "given"),
            Entry("length_overall", w.length_overall, "m", "given"), Entry("centre_x", w.centre_x, "m", "given"),
            Entry("centre_height", w.centre_height, "m", "given"), coefficients),
            "wind load on the hull and superstructure (add `model: wind` and `model: windage` to a scenario)"))
    if p.sails is not None:
        s = p.sails
        sails = []
        for sail in s.sails:
            items = [f"area: {sail.area:.6g} m^2", *(f"{c}: {v:.6g} m" for c, v in zip("xyz", sail.position))]
            if sail.effective_height is not None:
                items.append(f"effective_height: {sail.effective_height:.6g} m")
            sails.append("{" + ", ".join(items) + "}")
        entries = [Entry("wind", s.wind), Entry("air_density", s.air_density, "kg/m^3"),
                   Entry("induced_drag", bool(s.induced_drag)),
                   Entry("parasitic_drag_factor", s.parasitic_drag_factor), Entry("flat", s.flat)]
        if s.effective_height is not None:
            entries.append(Entry("effective_height", s.effective_height, "m", "given"))
        entries.append(Entry("sails", FlowList(tuple(sails)), comment="given"))
        out.append(Section("sails", tuple(entries), "soft sails (add `model: wind` and `model: sails` to a "
                                                    "scenario)"))
    return tuple(out)


def yaml_string(text: str) -> str:
    """`text` as a YAML scalar that reads back as this string: plain when YAML reads it so (`KVLCC2`), else
    double-quoted JSON (a name such as `St. Mary's: 2`, `[A]`, `*x`, `yes` or `123` read as other YAML or types)."""
    import json

    import yaml

    try:
        if yaml.safe_load(f"k: {text}") == {"k": text} and "#" not in text:
            return text
    except yaml.YAMLError:
        pass
    return json.dumps(text, ensure_ascii=False)


def vessel_file_text(v: EstimatedVessel) -> str:
    """The vessel file (YAML) of an estimate, each value commented with its formula and source.

    Parameters
    ----------
    v : EstimatedVessel
        From `estimate_vessel`.

    Returns
    -------
    str
        A complete vessel file, ready for every shipsym command.
    """
    p = v.particulars
    head = [f"# {p.name}: vessel file estimated from main particulars by `shipsym vessel estimate --method "
            f"{v.method}` (shipsym {__version__}).",
            "# Every value is commented with its formula and source; 'assumed' marks a stated assumption that a "
            "test or a",
            "# better estimate should replace. Body origin: midship, centreline, calm waterline (x fwd, y stbd, "
            "z down).",
            f"# C_b = {p.block_coefficient:.4f}, L/B = {p.lpp / p.beam:.3f}, B/d = {p.beam / p.draught:.3f}, "
            f"C_b B/L = {p.block_coefficient * p.beam / p.lpp:.4f}, trim {p.trim:.3g} m by the stern"]
    head += [f"# WARNING: {w}" for w in v.warnings]
    lines: list[str] = []

    def emit(items, indent: str) -> None:
        for item in items:
            if isinstance(item, Section):
                lines.append(f"{indent}{item.key}:" + (f"  # {item.comment}" if item.comment else ""))
                emit(item.entries, indent + "  ")
            elif isinstance(item.value, FlowList):
                lines.append(f"{indent}{item.key}:" + (f"  # {item.comment}" if item.comment else ""))
                lines.extend(f"{indent}  - {flow}" for flow in item.value.items)
            else:
                text = item.text()
                if isinstance(item.value, str):
                    text = yaml_string(text)
                lines.append(f"{indent}{item.key}: {text}" + (f"  # {item.comment}" if item.comment else ""))

    emit(v.sections, "")
    return "\n".join(head + lines) + "\n"
