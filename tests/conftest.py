from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shipsym.core.model import ShipModel
from shipsym.loading.scenario_file import load_edited, load_scenario

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def towed_box() -> ShipModel:
    return ShipModel(load_scenario(SCENARIOS / "towed_box.yaml"))


def edited_scenario(name: str, set: dict | None = None, add: dict | None = None, remove: tuple[str, ...] = ()):
    """A committed scenario with its parsed mapping edited by YAML path: `set` replaces values whose keys must
    exist, `add` puts new keys into existing mappings, `remove` deletes keys that must exist."""
    return load_edited(SCENARIOS / name, set, add, remove)


def scenario_with(
    name: str, set: dict | None = None, add: dict | None = None, remove: tuple[str, ...] = ()
) -> ShipModel:
    """The model of a committed scenario edited by `edited_scenario`."""
    return ShipModel(edited_scenario(name, set, add, remove))


def study_file(tmp: Path, name: str, *, replace: dict | None = None, update: dict | None = None,
               ship_add: dict | None = None, to: str = "study.yaml") -> Path:
    """A committed polar or captive-test file written to tmp: its ship path made absolute, top-level blocks
    replaced (`replace`) or merged into (`update`), `ship_add` the ship's `add:` edits."""
    import yaml

    from shipsym.scenario.yamlfile import read_yaml

    data = read_yaml((SCENARIOS / name).read_text())
    data["ship"]["file"] = str(SCENARIOS / data["ship"]["file"])
    if ship_add is not None:
        data["ship"]["add"] = ship_add
    for key, value in (update or {}).items():
        data[key].update(value)
    data.update(replace or {})
    path = tmp / to
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def captive_hull_table() -> str:
    """tests/data/captive_hull.csv: static drift and rotating-arm rows at delta = 0 made from the KVLCC2 vessel
    file's MMG hull polynomials (a 3 m model, U = 1 m/s given in knots, beta in radians, N in kN m), with the
    propeller force and the added-mass Coriolis terms the identification takes off."""
    import yaml

    c = yaml.safe_load((SCENARIOS / "vessels" / "kvlcc2.yaml").read_text())["models"]["mmg_hull"]
    L, d, rho, U = 3.0, 0.2, 1000.0, 1.0
    q = 0.5 * rho * L * d * U**2
    m_x, m_y = c["m_x"] * 0.5 * rho * L**2 * d, c["m_y"] * 0.5 * rho * L**2 * d
    rows = ["type,U [kn],beta [rad],r_prime,delta,X,Y,N [kN*m],L,d,rho,X_P,m_x,m_y"]
    for rp in (0.0, 0.2, -0.3, 0.5):
        for beta_deg in (-12.0, -6.0, 0.0, 6.0, 12.0, 18.0):
            if rp == 0.0 and beta_deg == 0.0:
                continue
            beta = float(np.radians(beta_deg))
            u, v_m, r = U * float(np.cos(beta)), -U * float(np.sin(beta)), rp * U / L
            v = v_m / U
            Xp = -c["R_0"] + c["X_vv"] * v**2 + c["X_vr"] * v * rp + c["X_rr"] * rp**2 + c["X_vvvv"] * v**4
            terms = (v, rp, v**3, v**2 * rp, v * rp**2, rp**3)
            Yp = sum(c[k] * t for k, t in zip(("Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vrr", "Y_rrr"), terms))
            Np = sum(c[k] * t for k, t in zip(("N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr"), terms))
            X_P = 0.3 * q
            X, Y, N = q * Xp + X_P + m_y * v_m * r, q * Yp - m_x * u * r, q * L * Np
            kind = "static_drift" if rp == 0.0 else "circular_motion"
            rows.append(f"{kind},{U * 3600 / 1852!r},{beta!r},{rp!r},0,{X!r},{Y!r},{N / 1e3!r},{L},{d},{rho},{X_P!r},"
                        f"{c['m_x']},{c['m_y']}")
    return "\n".join(rows) + "\n"


def damped_oscillator(t, x0, m, b, k):
    """Free decay of m x'' + b x' + k x = 0 from x(0) = x0, x'(0) = 0 (underdamped)."""
    wn = np.sqrt(k / m)
    zeta = b / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * wn * t) * (x0 * np.cos(wd * t) + zeta * wn * x0 / wd * np.sin(wd * t))


@pytest.fixture(scope="session", autouse=True)
def _no_build_left_running():
    """Optimised builds started in the background finish before the session ends (none is left running)."""
    yield
    from shipsym.solvers.compiled import wait_for_background_builds

    wait_for_background_builds()
