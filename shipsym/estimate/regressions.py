"""Published regressions for MMG coefficients from main particulars, one function per formula.

Non-dimensional as in the MMG standard method (Yasukawa & Yoshimura 2015): forces by 1/2 rho L d U^2, the
yaw moment by 1/2 rho L^2 d U^2, masses by 1/2 rho L^2 d, inertia by 1/2 rho L^4 d; v' = v_m / U (midship),
r' = r L / U. Kijima's formulas are written in the drift angle beta = -v' (small angles); they are turned into
the MMG's v' here, with Kijima's |beta| beta and |r| r terms kept as |v'| v' and |r'| r' terms.

Sources (formulas transcribed from the literature as cited by the MMG community; the primary papers are not in
the project's stored material, see the issue note):
- Kijima, Katsuno, Nakiri & Furukawa (1990), "On the manoeuvring performance of a ship with the parameter of
  loading condition", J. Soc. Naval Arch. Japan 168:141-148, doi 10.2534/jjasnaoe1968.1990.168_141: hull
  derivatives with the trim correction, interaction coefficients; a database of 13 merchant-ship models. Its
  even-keel linear formulas (Y'_beta = pi/2 k + 1.4 C_b B/L, N'_beta = k, N'_r = -0.54 k + k^2) are reproduced
  in Kim & Lee (2021), J. Mar. Sci. Eng. 9:854, Eq. 7, the open-access check of this transcription. Kijima &
  Nakiri (2003, MARSIM) state where the database predicts poorly: full ships with C_b > 0.83, C_b B/L > 0.155.
- Clarke, Gedling & Hine (1983), "The application of manoeuvring criteria in hull design using linear theory",
  Trans. RINA 125: linear derivatives and the sway and yaw added masses.
- Yoshimura & Masumoto (2011), "Hydrodynamic database and manoeuvring prediction method with medium
  high-speed merchant ships and fishing vessels", J. JASNAOE 14:63-73, doi 10.2534/jjasnaoe.14.63 (in English
  at MARSIM 2012): the cubic hull terms of fine hulls (their Eqs. 14-16), the surge derivatives X'_vv, X'_vr,
  X'_rr, X'_vvvv and the interaction set t_R, a_H, x'_H, l'_R, gamma_R, epsilon, kappa (Eqs. 17-18), fitted to
  captive tests of merchant ships and fishing vessels with C_b 0.51 ... 0.65, L/B 2.6 ... 7.1, d/B 0.25 ... 0.46.
  Their linear derivatives are Kijima's even-keel ones (Eq. 11, Y'_r - m'_x = 0.5 C_b B/L). They write the
  drift angle beta = -v': terms odd in beta change sign here. The paper is not in the stored material: the
  formulas were transcribed from restatements that cite its equation numbers, two of which agree term by term
  (the sign of N'_vrr and the beta-to-v' mapping of X'_vr included); the trim corrections are left out (one
  restatement only).
- Fujii & Tsuda (1961): the rudder's lift gradient; Carlton (2012), Marine Propellers and Propulsion, as
  quoted by MAN Energy Solutions, "Basic principles of ship propulsion": the first estimates w = 0.5 C_b - 0.05
  and t = 0.6 w of a single-screw ship; Holtrop & Mennen (1982): the wetted surface; Kerlen (1970): the midship
  coefficient; Schneekluth & Bertram (1998): waterplane, KB, BM.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .particulars import Particulars


@dataclass(frozen=True)
class Estimate:
    """One estimated value, with how it was computed."""

    value: float
    formula: str
    source: str


@dataclass(frozen=True)
class Range:
    """The particulars a regression's database covered."""

    source: str
    c_b: tuple[float, float] | None = None
    cb_b_over_l: tuple[float, float] | None = None
    l_over_b: tuple[float, float] | None = None
    b_over_d: tuple[float, float] | None = None

    def text(self) -> str:
        """The range in words: 'C_b 0.5 … 0.83, C_b B/L 0.06 … 0.155'."""
        parts = [(n, r) for n, r in (("C_b", self.c_b), ("C_b B/L", self.cb_b_over_l), ("L/B", self.l_over_b),
                                      ("B/d", self.b_over_d)) if r is not None]
        return ", ".join(f"{n} {lo:.3g} … {hi:.3g}" for n, (lo, hi) in parts)

    def outside(self, p: Particulars) -> list[str]:
        """The ratios of `p` outside the range, as 'C_b = 0.91 (0.48 … 0.83)'."""
        ratios = {"C_b": (p.block_coefficient, self.c_b),
                  "C_b B/L": (p.block_coefficient * p.beam / p.lpp, self.cb_b_over_l),
                  "L/B": (p.lpp / p.beam, self.l_over_b), "B/d": (p.beam / p.draught, self.b_over_d)}
        return [f"{name} = {value:.3g} ({rng[0]:.3g} … {rng[1]:.3g})" for name, (value, rng) in ratios.items()
                if rng is not None and not rng[0] <= value <= rng[1]]


KIJIMA_1990 = "Kijima et al. (1990)"
CLARKE_1983 = "Clarke, Gedling & Hine (1983)"
YOSHIMURA_2012 = "Yoshimura & Masumoto (2011/2012)"
#: Kijima & Nakiri (2003) on the 1990 database: "difficulties … for full ships whose C_b is over 0.83 and
#: C_b B/L over 0.155"; the lower limits are the database's finest ships (container ships, C_b about 0.5)
KIJIMA_RANGE = Range(KIJIMA_1990, c_b=(0.5, 0.83), cb_b_over_l=(0.06, 0.155))
#: Clarke et al. fitted their formulas to rotating-arm and PMM data of merchant hulls; L/B and B/d as their
#: database's (as reported in Clarke et al. 1983, Table 1)
CLARKE_RANGE = Range(CLARKE_1983, l_over_b=(4.0, 9.0), b_over_d=(2.0, 4.0))
#: Yoshimura & Masumoto's database (their p. 9): C_b 0.51 … 0.65, L/B 2.6 … 7.1, d/B 0.25 … 0.46
YOSHIMURA_RANGE = Range(YOSHIMURA_2012, c_b=(0.51, 0.65), l_over_b=(2.6, 7.1), b_over_d=(1 / 0.46, 1 / 0.25))
#: the stated database range of each regression source (those without one are formulas, not regressions)
RANGES = {KIJIMA_1990: KIJIMA_RANGE, CLARKE_1983: CLARKE_RANGE, YOSHIMURA_2012: YOSHIMURA_RANGE}


def _ratios(p: Particulars) -> tuple[float, float, float, float]:
    """(C_b, B/L, d/B, k = 2 d / L)."""
    return p.block_coefficient, p.beam / p.lpp, p.draught / p.beam, 2 * p.draught / p.lpp


def trim_ratio(p: Particulars) -> float:
    """tau' = (d_aft - d_fore) / d, Kijima's trim parameter (by the stern positive)."""
    return p.trim / p.draught


def mass_coefficient(p: Particulars) -> float:
    """m' = m / (1/2 rho L^2 d) = 2 C_b B / L."""
    cb, b_l, _, _ = _ratios(p)
    return 2 * cb * b_l


# --- added masses --------------------------------------------------------------------------------------------

def sway_added_mass_clarke(p: Particulars) -> Estimate:
    """Clarke et al. (1983): m'_y = pi (d/L) (1 + 0.16 C_b B/d - 5.1 (B/L)^2) (their -Y'_vdot, times L/d)."""
    cb, b_l, d_b, _ = _ratios(p)
    d_l = p.draught / p.lpp
    return Estimate(math.pi * d_l * (1 + 0.16 * cb / d_b - 5.1 * b_l**2),
                    "pi (d/L) (1 + 0.16 C_b B/d - 5.1 (B/L)^2)", CLARKE_1983)


def yaw_added_inertia_clarke(p: Particulars) -> Estimate:
    """Clarke et al. (1983): J'_z = pi (d/L) (1/12 + 0.017 C_b B/d - 0.33 B/L) (their -N'_rdot, times L/d)."""
    cb, b_l, d_b, _ = _ratios(p)
    d_l = p.draught / p.lpp
    return Estimate(math.pi * d_l * (1 / 12 + 0.017 * cb / d_b - 0.33 * b_l),
                    "pi (d/L) (1/12 + 0.017 C_b B/d - 0.33 B/L)", CLARKE_1983)


def surge_added_mass(p: Particulars) -> Estimate:
    """m'_x = 0.05 m': the usual share of the mass for merchant hulls (Motora's charts give 2 … 6 %)."""
    return Estimate(0.05 * mass_coefficient(p), "0.05 m', m' = 2 C_b B/L", "Motora (1959) charts, 5 % taken")


# --- linear hull derivatives ---------------------------------------------------------------------------------

def linear_derivatives_kijima(p: Particulars, m_x: float) -> dict[str, Estimate]:
    """Kijima et al. (1990): Y'_v, Y'_r, N'_v, N'_r with the trim correction (tau' = trim / d)."""
    cb, b_l, _, k = _ratios(p)
    tau = trim_ratio(p)
    m = mass_coefficient(p)
    Y_beta = 0.5 * math.pi * k + 1.4 * cb * b_l
    N_beta = k
    l_beta = N_beta / Y_beta
    return {
        "Y_v": Estimate(-Y_beta * (1 + 0.67 * tau), "-(pi/2 k + 1.4 C_b B/L)(1 + 0.67 tau'), k = 2d/L", KIJIMA_1990),
        "Y_r": Estimate(m + m_x - 1.5 * cb * b_l * (1 + 0.8 * tau), "(m' + m'_x) - 1.5 C_b B/L (1 + 0.8 tau')",
                        KIJIMA_1990),
        "N_v": Estimate(-N_beta * (1 - 0.27 * tau / l_beta), "-k (1 - 0.27 tau' / l_beta), l_beta = N'_beta/Y'_beta",
                        KIJIMA_1990),
        "N_r": Estimate(-(0.54 * k - k**2) * (1 + 0.3 * tau), "-(0.54 k - k^2)(1 + 0.3 tau')", KIJIMA_1990),
    }


def linear_derivatives_clarke(p: Particulars) -> dict[str, Estimate]:
    """Clarke et al. (1983): Y'_v, Y'_r, N'_v, N'_r (their L^2-based coefficients, times L/d)."""
    cb, b_l, d_b, _ = _ratios(p)
    d_l = p.draught / p.lpp
    s = math.pi * d_l  # pi (d/L)^2 in their normalisation, times L/d
    return {
        "Y_v": Estimate(-s * (1 + 0.40 * cb / d_b), "-pi (d/L)(1 + 0.40 C_b B/d)", CLARKE_1983),
        "Y_r": Estimate(-s * (-0.5 + 2.2 * b_l - 0.080 / d_b), "-pi (d/L)(-1/2 + 2.2 B/L - 0.080 B/d)", CLARKE_1983),
        "N_v": Estimate(-s * (0.5 + 2.4 * d_l), "-pi (d/L)(1/2 + 2.4 d/L)", CLARKE_1983),
        "N_r": Estimate(-s * (0.25 + 0.039 / d_b - 0.56 * b_l), "-pi (d/L)(1/4 + 0.039 B/d - 0.56 B/L)",
                        CLARKE_1983),
    }


# --- nonlinear hull derivatives ------------------------------------------------------------------------------

def nonlinear_derivatives_kijima(p: Particulars) -> dict[str, Estimate]:
    """Kijima et al. (1990), in v' (beta = -v'): |v'|v', |r'|r' and the cross terms; no cubic v'^3, r'^3."""
    cb, b_l, d_b, _ = _ratios(p)
    cbl = cb * b_l
    K = KIJIMA_1990
    return {
        "Y_vav": Estimate(-(2.5 * d_b * (1 - cb) + 0.5), "-Y'_bb, Y'_bb = 2.5 d(1 - C_b)/B + 0.5", K),
        "Y_rar": Estimate(0.343 * d_b * cb - 0.07, "Y'_rr = 0.343 d C_b/B - 0.07", K),
        "Y_vvr": Estimate(1.5 * d_b * cb - 0.65, "Y'_bbr = 1.5 d C_b/B - 0.65", K),
        "Y_vrr": Estimate(-5.95 * d_b * (1 - cb), "-Y'_brr, Y'_brr = 5.95 d(1 - C_b)/B", K),
        "N_vav": Estimate(-(-0.96 * d_b * (1 - cb) + 0.066), "-N'_bb, N'_bb = -0.96 d(1 - C_b)/B + 0.066", K),
        "N_rar": Estimate(0.5 * cbl - 0.09, "N'_rr = 0.5 C_b B/L - 0.09", K),
        "N_vvr": Estimate(-(57.5 * cbl**2 - 18.4 * cbl + 1.6), "N'_bbr = -(57.5 (C_b B/L)^2 - 18.4 C_b B/L + 1.6)", K),
        "N_vrr": Estimate(0.5 * d_b * cb - 0.05, "-N'_brr, N'_brr = -(0.5 d C_b/B - 0.05)", K),
    }


def linear_derivatives_yoshimura(p: Particulars, m_x: float) -> dict[str, Estimate]:
    """Yoshimura & Masumoto (2011), Eq. 11 (Kijima's even-keel linear set): Y'_v, Y'_r, N'_v, N'_r."""
    cb, b_l, _, k = _ratios(p)
    Y = YOSHIMURA_2012
    return {
        "Y_v": Estimate(-(0.5 * math.pi * k + 1.4 * cb * b_l), "-(pi/2 k + 1.4 C_b B/L), k = 2d/L", Y),
        "Y_r": Estimate(m_x + 0.5 * cb * b_l, "m'_x + 0.5 C_b B/L", Y),
        "N_v": Estimate(-k, "-k", Y),
        "N_r": Estimate(-0.54 * k + k**2, "-0.54 k + k^2", Y),
    }


def cubic_derivatives_yoshimura(p: Particulars) -> dict[str, Estimate]:
    """Yoshimura & Masumoto (2011), Eqs. 14-16 (even keel), in v' (beta = -v'): the cubic and cross terms."""
    cb, b_l, _, _ = _ratios(p)
    cbl, l_b = cb * b_l, 1 / b_l
    Y = YOSHIMURA_2012
    return {
        "Y_vvv": Estimate(-(0.185 * l_b + 0.48), "-(0.185 L/B + 0.48)", Y),
        "Y_vvr": Estimate(-0.75, "-0.75", Y),
        "Y_vrr": Estimate(-(0.26 * (1 - cb) * l_b + 0.11), "-(0.26 (1 - C_b) L/B + 0.11)", Y),
        "Y_rrr": Estimate(-0.051, "-0.051", Y),
        "N_vvv": Estimate(0.69 * cb - 0.66, "0.69 C_b - 0.66", Y),
        "N_vvr": Estimate(1.55 * cbl - 0.76, "1.55 C_b B/L - 0.76", Y),
        "N_vrr": Estimate(-0.075 * (1 - cb) * l_b + 0.098, "-0.075 (1 - C_b) L/B + 0.098", Y),
        "N_rrr": Estimate(0.25 * cbl - 0.056, "0.25 C_b B/L - 0.056", Y),
    }


def surge_derivatives_yoshimura(p: Particulars, m_y: float, x_G: float) -> dict[str, Estimate]:
    """Yoshimura & Masumoto (2011), Eq. 14: X'_vv, X'_vr, X'_rr, X'_vvvv; their X'_beta r - m'_y = -1.91 C_b B/L
    + 0.08 becomes X'_vr = -(X'_beta r) in v'; x'_G = x_G / L."""
    cb, b_l, _, _ = _ratios(p)
    cbl = cb * b_l
    Y = YOSHIMURA_2012
    return {
        "X_vv": Estimate(1.15 * cbl - 0.18, "1.15 C_b B/L - 0.18", Y),
        "X_vr": Estimate(-m_y + 1.91 * cbl - 0.08, "-(m'_y - 1.91 C_b B/L + 0.08)", Y),
        "X_rr": Estimate(-0.085 * cbl + 0.008 - x_G * m_y, "-0.085 C_b B/L + 0.008 - x'_G m'_y", Y),
        "X_vvvv": Estimate(-6.68 * cbl + 1.1, "-6.68 C_b B/L + 1.1", Y),
    }


# --- hull-propeller-rudder interaction -----------------------------------------------------------------------

def interaction_kijima(p: Particulars) -> dict[str, Estimate]:
    """Kijima et al. (1990): t_R, a_H, x'_H, gamma_R, l'_R, epsilon from C_b (and C_b B/L)."""
    cb, b_l, _, _ = _ratios(p)
    cbl = cb * b_l
    K = KIJIMA_1990
    gamma = 2.06 * cbl + 0.14
    return {
        "t_R": Estimate(1 - (0.28 * cb + 0.55), "1 - (0.28 C_b + 0.55)", K),
        "a_H": Estimate(0.627 * cb - 0.153, "0.627 C_b - 0.153", K),
        "x_H": Estimate(-0.45, "-0.45", K),
        "gamma_R_negative": Estimate(gamma, "2.06 C_b B/L + 0.14 (one value for both signs of beta_R)", K),
        "gamma_R_positive": Estimate(gamma, "2.06 C_b B/L + 0.14 (one value for both signs of beta_R)", K),
        "l_R": Estimate(-0.9, "-0.9", K),
        "epsilon": Estimate(-156.2 * cbl**2 + 41.6 * cbl - 1.76, "-156.2 (C_b B/L)^2 + 41.6 C_b B/L - 1.76", K),
    }


def interaction_yoshimura(p: Particulars, w_P0: float) -> dict[str, Estimate]:
    """Yoshimura & Masumoto (2011), Eqs. 17-18 (merchant ships, even keel): t_R, a_H, x'_H, gamma_R, l'_R,
    epsilon, kappa."""
    cb, b_l, _, _ = _ratios(p)
    cbl = cb * b_l
    Y = YOSHIMURA_2012
    gamma = 2.06 * cbl + 0.14
    epsilon = 2.26 - 1.82 * (1 - w_P0)
    return {
        "t_R": Estimate(0.39, "0.39 (1 - t_R = 0.61, even keel)", Y),
        "a_H": Estimate(3.6 * cbl, "3.6 C_b B/L (merchant ships)", Y),
        "x_H": Estimate(-0.4, "-0.4", Y),
        "gamma_R_negative": Estimate(gamma, "2.06 C_b B/L + 0.14 (one value for both signs of beta_R)", Y),
        "gamma_R_positive": Estimate(gamma, "2.06 C_b B/L + 0.14 (one value for both signs of beta_R)", Y),
        "l_R": Estimate(-0.9, "-0.9", Y),
        "epsilon": Estimate(epsilon, f"2.26 - 1.82 (1 - w_P0), w_P0 = {w_P0:.4f}", Y),
        "kappa": Estimate(0.55 / epsilon, "0.55 / epsilon", Y),
    }


PROPULSION_FIRST_ESTIMATE = "Carlton (2012) via MAN, Basic principles of ship propulsion: single screw"


def wake_fraction_taylor(p: Particulars) -> Estimate:
    """Taylor's first estimate of a single-screw ship's wake fraction, w_P0 = 0.5 C_b - 0.05 (smaller for a
    large propeller diameter to draught ratio)."""
    return Estimate(0.5 * p.block_coefficient - 0.05, "0.5 C_b - 0.05 (Taylor)", PROPULSION_FIRST_ESTIMATE)


def thrust_deduction(w_P0: float) -> Estimate:
    """The first estimate of the thrust deduction factor, t_P = 0.6 w_P0."""
    return Estimate(0.6 * w_P0, "0.6 w_P0", PROPULSION_FIRST_ESTIMATE)


def rudder_lift_gradient_fujii(p: Particulars) -> Estimate:
    """Fujii's formula f_alpha = 6.13 Lambda / (Lambda + 2.25), Lambda = H_R^2 / A_R."""
    aspect = p.rudder_span**2 / p.rudder_area
    return Estimate(6.13 * aspect / (aspect + 2.25), f"6.13 Lambda / (Lambda + 2.25), Lambda = {aspect:.3f}",
                    "Fujii & Tsuda (1961)")


# --- hydrostatics and form -----------------------------------------------------------------------------------

def waterplane_coefficient(p: Particulars) -> Estimate:
    return Estimate((1 + 2 * p.block_coefficient) / 3, "(1 + 2 C_b) / 3", "Schneekluth & Bertram (1998)")


def midship_coefficient_kerlen(p: Particulars) -> Estimate:
    return Estimate(1.006 - 0.0056 * p.block_coefficient**-3.56, "1.006 - 0.0056 C_b^-3.56", "Kerlen (1970)")


def centre_of_buoyancy_height(p: Particulars, c_wp: float) -> Estimate:
    """KB = d (5/6 - C_b / (3 C_wp)) (Normand's formula)."""
    return Estimate(p.draught * (5 / 6 - p.block_coefficient / (3 * c_wp)), "d (5/6 - C_b / (3 C_wp))",
                    "Normand, in Schneekluth & Bertram (1998)")


def transverse_metacentric_radius(p: Particulars, c_wp: float) -> Estimate:
    """BM_T = I_T / V, I_T = (0.096 + 0.89 C_wp^2) L B^3 / 12."""
    inertia = (0.096 + 0.89 * c_wp**2) * p.lpp * p.beam**3 / 12
    return Estimate(inertia / p.volume, "(0.096 + 0.89 C_wp^2) L B^3 / (12 V)", "Schneekluth & Bertram (1998)")


def longitudinal_metacentric_radius(p: Particulars, c_wp: float) -> Estimate:
    """BM_L = I_L / V, I_L = 0.0745 C_wp^2 B L^3 (assumed; reproduces the KVLCC2's GM_L within 1 %)."""
    return Estimate(0.0745 * c_wp**2 * p.beam * p.lpp**3 / p.volume, "0.0745 C_wp^2 B L^3 / V",
                    "assumed (pitch stiffness; checked on the KVLCC2 only)")


def wetted_surface_holtrop(p: Particulars, c_m: float, c_wp: float) -> Estimate:
    """Holtrop & Mennen (1982), without a bulb: S = L (2d + B) sqrt(C_M) (0.453 + 0.4425 C_b - 0.2862 C_M
    - 0.003467 B/d + 0.3696 C_wp)."""
    cb = p.block_coefficient
    s = p.lpp * (2 * p.draught + p.beam) * math.sqrt(c_m) * (
        0.453 + 0.4425 * cb - 0.2862 * c_m - 0.003467 * p.beam / p.draught + 0.3696 * c_wp)
    return Estimate(s, "L (2d + B) sqrt(C_M)(0.453 + 0.4425 C_b - 0.2862 C_M - 0.003467 B/d + 0.3696 C_wp)",
                    "Holtrop & Mennen (1982)")
