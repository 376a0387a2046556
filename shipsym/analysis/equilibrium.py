"""Steady states of the symbolic model by Newton's method on its exact Jacobian.

A steady state holds the velocities, heave, heel, trim and every internal state constant: V_dot = 0,
z_dot = 0, phi_dot = theta_dot = 0, internal-state rates = 0. Which further unknown closes the system:
- nothing: a steady turn (r is an unknown; the course rate psi_dot follows);
- `solve=("rudder",)`: a straight course (psi_dot = 0) with the rudder angle that balances the yaw moment;
- `solve=("rpm",)` with `speed`: the propeller speed that gives that speed through the water, sqrt(u^2 + v^2)
  (with "rudder" too: straight);
- a scenario whose heading is forced: a straight course, the forcing force mu balancing the yaw moment;
- `straight_run=True`: the towing tank's self-propulsion point (`self_propulsion_point`): the surge force balance
  alone, solved for the propeller speed at a target speed (or the speed at the scenario's propeller speed), the
  ship held at its initial heave, heel, trim and internal states, without drift or yaw.
The heading psi is that of the scenario's initial state (or its prescription). Solved by Levenberg-Marquardt
least squares with the exact Jacobian (a forced heading makes the system over-determined but consistent).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.optimize import least_squares

from ..core.forcing import dof_rates
from ..names import FORCE_COMPONENTS
from ..core.kinematics import normalised, quaternion_from_euler
from ..core.model import ShipModel
from ..loading.transforms import hold_at_initial
from ..scenario.spec import Scenario
from ..errors import AnalysisError, ScenarioError


@dataclass(frozen=True, repr=False)
class Equilibrium:
    """A steady state: the full state s, the solved controls (SI), the residual and each model's force."""

    model: ShipModel
    p: np.ndarray
    s: np.ndarray
    solved: dict[str, float]
    residual: float  #: largest |equation| relative to its scale (force imbalance / largest force on that DOF)
    outputs: dict[str, float]
    #: the force models' quantities outside their stated validity (one line each; see ShipModel.validity_warnings)
    warnings: tuple[str, ...] = ()

    def __getitem__(self, name: str) -> float:
        if name in self.model.state_names:
            return float(self.s[self.model.state_names.index(name)])
        return self.outputs[name]

    def __repr__(self) -> str:
        """A summary of at most 10 lines (`report()` gives every model's force)."""
        deg = 180 / np.pi
        lines = [f"Equilibrium of {self.model.name} (relative residual {self.residual:.1e})",
                 f"  u {self['u']:.6g} m/s, v {self['v']:.4g} m/s, r {self['r'] * deg:.4g} deg/s, "
                 f"heel {self['phi'] * deg:.4g} deg, trim {self['theta'] * deg:.4g} deg, z {self['z']:.4g} m"]
        lines += [f"  solved {name} = {value:.6g} (SI)" for name, value in list(self.solved.items())[:4]]
        lines += [f"  forcing {k} = {v:.6g}" for k, v in self.outputs.items() if k.startswith("mu_")][:3]
        if self.warnings:
            lines.append(f"  {len(self.warnings)} warning(s): {self.warnings[0]}")
        return "\n".join(lines[:10])

    def to_dataset(self):
        """The steady state as an xarray Dataset: every state and output (scalars with units), the solved
        controls and the parameter vector, with the attributes every result file carries."""
        import xarray as xr

        from ..io.results import result_attributes

        model = self.model
        data = {name: ((), float(self.s[k]), {"units": unit})
                for k, (name, unit) in enumerate(zip(model.state_names, model.state_units))}
        for ch in model.channels:
            data.setdefault(ch.name, ((), self.outputs[ch.name], {"units": ch.unit, "long_name": ch.long_name}))
        for name, value in self.solved.items():
            data[f"solved_{name}"] = ((), value, {"units": model.parameters.units[model.parameters.index(name)],
                                                  "long_name": f"solved control {name}"})
        data["parameter_values"] = ("parameter", self.p, {"long_name": "parameter values (SI)"})
        attrs = result_attributes("steady state", model.name, model.scenario.text, residual=self.residual,
                                  validity_warnings="\n".join(self.warnings))
        return xr.Dataset(data, coords={"parameter": list(model.parameters.names)}, attrs=attrs)

    def report(self) -> str:
        """The steady state, the solved controls, each model's force at G and the residual, as text."""
        deg = 180 / np.pi
        lines = [
            f"{self.model.name}: steady state (relative residual {self.residual:.1e})",
            f"  u {self['u']:.6g} m/s ({self['u'] * 3600 / 1852:.4g} kn), v {self['v']:.4g} m/s, "
            f"r {self['r'] * deg:.4g} deg/s, heel {self['phi'] * deg:.4g} deg, trim {self['theta'] * deg:.4g} deg, "
            f"z {self['z']:.4g} m",
        ]
        for name, value in self.solved.items():
            shown = f"{value * deg:.6g} deg" if name.endswith("angle") else f"{value * 30 / np.pi:.6g} rpm"
            lines.append(f"  solved {name} = {shown}")
        for key in (k for k in self.outputs if k.startswith("mu_")):
            lines.append(f"  forcing {key} = {self.outputs[key]:.6g}")
        lines.append(f"  {'force at G [kN, kN m]':<24}" + "".join(f"{c:>12}" for c in FORCE_COMPONENTS))
        for name, tau in self.force_table().items():
            lines.append(f"  {name:<24}" + "".join(f"{v / 1e3:>12.4g}" for v in tau))
        return "\n".join(lines)

    def force_table(self) -> dict[str, np.ndarray]:
        """Each force model's 6-vector at G (body axes) in the steady state."""
        return {f.name: np.array([self.outputs[f.output(c)] for c in FORCE_COMPONENTS]) for f in self.model.forces}


#: the rudder angle limit while a rudder angle is solved for (the real limit is checked afterwards)
RUDDER_SEARCH_LIMIT = np.radians(85.0)  # rad
_CONTROLS = {"rudder": ("command_angle", "rudder"), "rpm": ("speed", "propeller")}


def attitude_state(model: ShipModel, z: ca.SX, phi: ca.SX, theta: ca.SX, psi: ca.SX, V: ca.SX, internal: ca.SX,
                   p: ca.SX) -> tuple[ca.SX, ca.SX]:
    """The model state s of a ship at the origin (calm water does not depend on x, y) with heave z, Euler
    angles, velocities V and model states, and the DOF rates (Eqs. 5, 12) of that state with parameters p."""
    q = normalised(quaternion_from_euler(phi, theta, psi))
    r_G = ca.vertcat(*[p[k] for k in model.cog_indices])
    return ca.vertcat(ca.SX.zeros(2), z, q, V, internal), dof_rates(q, V, r_G)


class SteadyProblem:
    """The steady-state equations of a model for one choice of unknowns, built once and symbolic in the
    parameters p, the heading psi and the targets (speed, course rate): one function serves a whole sweep
    (spiral, polar). Its unknowns w = [heave z, phi, theta, V (6), the models' states, the solved controls]."""

    def __init__(self, model: ShipModel, solve: tuple[str, ...] = (), *, speed: bool = False, power: bool = False,
                 t: float | None = None, straight_run: bool = False, propeller: str | None = None) -> None:
        self.model, self.solve_for, self.t = model, tuple(solve), model.simulation.t_end if t is None else t
        #: the self-propulsion case: the surge balance alone, every other unknown held at the initial state
        self.straight_run = straight_run
        if straight_run and (len(solve) != 1 or solve[0] not in ("rpm", "speed")):
            raise AnalysisError("a straight run solves for one of the propeller speed (rpm, at a target speed or "
                                f"power) or the ship speed; got {', '.join(solve) or 'nothing'}")
        if model.scenario.environment.waves is not None:
            raise AnalysisError("waves make the forces oscillate in time: there is no steady state (remove "
                                "environment.waves, or run the scenario)")
        forced = model.layout is not None and 5 in model.layout.forced
        if "rpm" in solve and speed == power:
            raise AnalysisError("solving for the propeller speed needs the target speed or the target power (one)")
        if "speed" in solve and "rpm" in solve:
            raise AnalysisError("solve for the propeller speed (at a target speed) or for the ship speed (at the "
                                "scenario's propeller speed), not both")
        solve = tuple(w for w in solve if w != "speed")  # the ship speed is an unknown anyway
        controls = []
        for what in solve:
            if what not in _CONTROLS:
                raise AnalysisError(f"cannot solve for {what!r}; expected one of {', '.join(_CONTROLS)}, speed")
            key, kind = _CONTROLS[what]
            if what == "rpm" and propeller is not None:
                control = next((c for c in model.controls if c.model == propeller and c.key == key), None)
                if control is None:
                    raise ScenarioError(f"forces.{propeller}",
                                        f"solving for the rpm needs a {kind} model named {propeller!r} with a constant "
                                        f"{key}")
            else:
                control = model.control(kind, key)
            if control is None:
                raise ScenarioError("forces", f"solving for the {what} needs a {kind} model with a constant {key}")
            controls.append(control.index)
        self.controls = tuple(controls)
        #: {index of max_angle: index of command_angle} of the solved rudders
        self.rudder_limits: dict[int, int] = {}
        for k in controls:
            name = model.parameters.names[k]
            limit = name.replace(".command_angle", ".max_angle")
            if name.endswith(".command_angle") and limit in model.parameters:
                self.rudder_limits[model.parameters.index(limit)] = k
        #: the course rate psi_dot is prescribed (a straight course or a given turn) unless the turn is free
        self.course_given = (forced or "rudder" in solve) and not straight_run
        self.speed_given = speed
        self.n_internal = model.states.internal.size
        n_unknowns = 9 + self.n_internal + len(controls)
        #: the unknowns the solve moves (the others stay at the guess): all, or u and the solved control
        self.free = np.arange(n_unknowns) if not straight_run else np.array([3, *range(n_unknowns - len(controls),
                                                                                         n_unknowns)])
        w, p, psi = ca.SX.sym("w", n_unknowns), ca.SX.sym("p", model.parameters.size), ca.SX.sym("psi")
        targets = ca.SX.sym("targets", 3)  # speed, course rate, delivered power
        V = w[3:9]
        s, rates = attitude_state(model, w[0], w[1], w[2], psi, V, w[9:9 + self.n_internal], p)
        P = ca.vertcat(*[w[9 + self.n_internal + controls.index(k)] if k in controls else p[k]
                         for k in range(model.parameters.size)])
        s_dot = model.rhs(self.t, s, P)
        # the internal states' steady equations, not their rates: a saturated actuator's rate is flat in its
        # state, and Newton would stop where the rudder still moves at its rate limit
        eqs = [s_dot[model.states.velocity.indices], s_dot[model.states.index_of("z")], rates[3], rates[4],
               model.steady_rates(self.t, s, P)]
        if straight_run:  # the force models' surge force (not u_dot: the held DOFs need not be in balance)
            eqs = [model.force_sum(self.t, s, P)[0]]
        # forced heave, heel, trim sit at their prescription (else mu takes any)
        if model.layout is not None and not straight_run:
            Xi_hat = model.prescribed(self.t, P)[0]
            eqs += [unknown - Xi_hat[dof] for dof, unknown in zip((2, 3, 4), (w[0], w[1], w[2]))
                    if dof in model.layout.forced]
        if self.course_given:
            eqs.append(rates[5] - targets[1])
        if speed:  # the speed through the water (at G), u with the drift's v
            eqs.append(ca.sqrt(V[0] ** 2 + V[1] ** 2) - targets[0])
        self.power_given = power
        if power:  # the delivered power 2 pi n Q = omega Q of the propeller (its torque: B-series K_Q)
            prop = model.first_force("propeller")
            if prop.output("torque") not in [ch.name for ch in model.channels]:
                raise ScenarioError(prop.name, "a power target needs the propeller's torque: kt_model: wageningen")
            torque = model.outputs(self.t, s, P)[model.channel_index(prop.output("torque"))]
            eqs.append(
                (P[model.parameters.index(prop.parameter("speed"))] * torque - targets[2]) / ca.fmax(targets[2], 1.0)
            )
        F = ca.vertcat(*eqs)
        self.function = ca.Function("steady", [w, p, psi, targets], [F, ca.jacobian(F, w), ca.jacobian(F, psi)])

    def guess_from(self, s: np.ndarray, p: np.ndarray, t: float | None = None) -> np.ndarray:
        """The unknowns of state s with parameters p (a starting point)."""
        y = self.model.outputs(self.t if t is None else t, s, p).full().ravel()
        ch = self.model.channel_index
        states = self.model.states
        return np.concatenate([[s[states.index_of("z")], y[ch("phi")], y[ch("theta")]], s[states.velocity.indices],
                               s[states.internal.indices], [p[k] for k in self.controls]])

    def solve(self, p: np.ndarray | None = None, *, psi: float | None = None, speed: float | None = None,
              course_rate: float = 0.0, guess: "Equilibrium | None" = None, tol: float = 1e-9,
              check_limits: bool = True, power: float | None = None) -> "Equilibrium":
        """The steady state for parameters p (default: the scenario's), from `guess` or the initial state;
        `check_limits`: refuse a solved rudder angle beyond the rudder's limit (else the caller checks).

        Without a guess, a turn that Newton does not reach from the straight course is followed by
        continuation: the rudder command from a small angle to the scenario's, in steps that halve on failure.
        """
        model = self.model
        p = model.parameter_values() if p is None else np.array(p, float)
        if self.speed_given and (speed is None or not np.isfinite(speed) or speed <= 0):
            raise AnalysisError(f"this steady problem needs a positive, finite target speed (got {speed})")
        if self.power_given and (power is None or not np.isfinite(power) or power <= 0):
            raise AnalysisError(f"this steady problem needs a positive, finite target power (got {power})")
        if psi is not None and not np.isfinite(psi):
            raise AnalysisError(f"the heading must be finite (got {psi})")
        if guess is not None:
            w0 = self.guess_from(guess.s, guess.p)
            psi = guess["psi"] if psi is None else psi
        else:
            w0, psi_0 = self._initial_guess(p, speed)
            psi = psi_0 if psi is None else psi
        targets = [0.0 if speed is None else speed, course_rate, 0.0 if power is None else power]
        attempt = self._attempt(p, psi, targets, w0)
        if attempt[1] > tol and guess is None and not self.straight_run:
            attempt = self._continued(p, psi, targets, w0, tol) or attempt
        ws, residual, nfev, p_search = attempt
        return self._equilibrium(ws, residual, nfev, p, p_search, psi, course_rate, tol, check_limits)

    def _initial_guess(self, p: np.ndarray, speed: float | None) -> tuple[np.ndarray, float]:
        """The unknowns at the scenario's initial state (a solved rudder amidships, every rudder at its
        commanded angle) and the heading there."""
        model = self.model
        if self.straight_run:
            return self._straight_run_guess(p, speed)
        p0 = p.copy()
        p0[list(self.rudder_limits.values())] = 0.0  # a solved rudder angle starts amidships
        s0 = model.initial_state(p0)
        w0 = self.guess_from(s0, p0, model.simulation.t_start)
        y0 = model.outputs(self.t, s0, p0).full().ravel()
        if speed is not None:
            w0[3] = speed
        return self._rudders_at_command(w0, p0), float(y0[model.channel_index("psi")])

    def _straight_run_guess(self, p: np.ndarray, speed: float | None) -> tuple[np.ndarray, float]:
        """The unknowns of the straight run (the initial state, u at the target speed, no other velocity) and
        its heading; a propeller speed that is not positive starts from PROPELLER_SPEED_GUESS."""
        model = self.model
        s0 = model.initial_state(p)
        u0 = s0[model.states.index_of("u")] if speed is None else speed
        s0[model.states.velocity.indices] = [u0, 0.0, 0.0, 0.0, 0.0, 0.0]
        w0 = self.guess_from(s0, p)
        if self.controls and not p[self.controls[0]] > 0:  # a straight run's one control: the propeller speed
            w0[-1] = PROPELLER_SPEED_GUESS
        return w0, float(model.outputs(self.t, s0, p).full().ravel()[model.channel_index("psi")])

    def _rudders_at_command(self, w: np.ndarray, p: np.ndarray) -> np.ndarray:
        """The unknowns w with every rudder angle at its command under parameters p (the steady angle)."""
        model = self.model
        w = w.copy()
        y = model.outputs(self.t, model.initial_state(p), p).full().ravel()
        first = model.states.velocity.indices.stop  # the models' states follow the velocities, as in w
        for f in model.forces:
            block = model.states.of(f.name, "delta") if f.kind == "rudder" else None
            if block is not None:
                w[9 + block.index - first] = y[model.channel_index(f.output("delta_command"))]
        return w

    def _search_parameters(self, p: np.ndarray) -> np.ndarray:
        """p with the solved rudders' angle limits lifted, so that an angle beyond them is found and named."""
        if not self.rudder_limits:
            return p
        p = p.copy()
        p[list(self.rudder_limits)] = RUDDER_SEARCH_LIMIT
        return p

    def _attempt(self, p: np.ndarray, psi: float, targets: list[float], w0: np.ndarray):
        """(unknowns, relative residual, iterations, search parameters) of one Levenberg–Marquardt solve."""
        p_search = self._search_parameters(p)
        free = self.free
        scale = np.maximum(np.abs(w0[free]), 1e-3)

        def fun(x: np.ndarray):
            w = w0.copy()
            w[free] = x * scale
            F, J, _ = self.function(w, p_search, psi, targets)
            return F.full().ravel(), J.full()[:, free] * scale

        # equations scaled by their Jacobian rows at the guess: accelerations, rates and speeds weigh alike
        rows = np.linalg.norm(fun(w0[free] / scale)[1], axis=1)
        rows = np.where(np.isfinite(rows), rows, 1.0)
        weight = 1.0 / np.maximum(rows, 1e-12 * max(rows.max(), 1e-300))
        try:
            sol = least_squares(lambda x: weight * fun(x)[0], w0[free] / scale,
                                jac=lambda x: weight[:, None] * fun(x)[1], method="lm",
                                xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=2000)
        except ValueError:  # a non-finite residual at the guess
            return w0, np.inf, 0, p_search
        ws = w0.copy()
        ws[free] = sol.x * scale
        s_num, p_num = self._state(ws, p, p_search, psi)
        return ws, self._residual(s_num, p_num), sol.nfev, p_search

    def _continued(self, p: np.ndarray, psi: float, targets: list[float], w0: np.ndarray, tol: float):
        """The attempt reached by continuation on the rudder commands, or None: from a turn that Newton
        reaches from the straight course (the same rudder direction, at CONTINUATION_STARTS), stepped to p's
        commands in steps that grow on success and halve on failure."""
        commands = [k for k, name in enumerate(self.model.parameters.names)
                    if name.endswith(".command_angle") and k not in self.controls]
        final = p[commands]
        largest = float(np.max(np.abs(final))) if commands else 0.0
        if largest == 0.0:
            return None
        for start in CONTINUATION_STARTS:
            p_start = p.copy()
            p_start[commands] = final * (start / largest)
            attempt = self._attempt(p_start, psi, targets, self._rudders_at_command(w0, p_start))
            if attempt[1] > tol:
                continue
            done, step, w = 0.0, CONTINUATION_FIRST_STEP / max(abs(largest - start), 1e-12), attempt[0]
            while done < 1.0:
                trial = min(1.0, done + step)
                p_trial = p.copy()
                p_trial[commands] = p_start[commands] + trial * (final - p_start[commands])
                attempt = self._attempt(p_trial, psi, targets, self._rudders_at_command(w, p_trial))
                if attempt[1] <= tol:
                    done, w, step = trial, attempt[0], step * 1.5
                else:
                    step /= 2
                    if step * abs(largest - start) < CONTINUATION_SMALLEST_STEP:
                        break
            if done >= 1.0:
                return attempt
        return None

    def _state(self, ws: np.ndarray, p: np.ndarray, p_search: np.ndarray, psi: float) -> tuple[np.ndarray, np.ndarray]:
        """The model state and parameters of the unknowns ws."""
        n_int = self.n_internal
        s_num = np.concatenate([[0.0, 0.0, ws[0]], ca.DM(quaternion_from_euler(ws[1], ws[2], psi)).full().ravel(),
                                ws[3:9], ws[9:9 + n_int]])
        p_num = p_search.copy()
        for j, k in enumerate(self.controls):
            p_num[k] = ws[9 + n_int + j]
        # the limit restored: within it, the clip is inactive and the state the same
        if all(abs(p_num[k]) <= p[lim] for lim, k in self.rudder_limits.items()):
            p_num[list(self.rudder_limits)] = p[list(self.rudder_limits)]
        return s_num, p_num

    def _residual(self, s_num: np.ndarray, p_num: np.ndarray) -> float:
        """The largest relative imbalance of the forces and of the internal states' rates."""
        model = self.model
        y = model.outputs(self.t, s_num, p_num).full().ravel()
        outputs = {ch.name: float(y[i]) for i, ch in enumerate(model.channels)}
        if self.straight_run:
            return _surge_imbalance(model, outputs)
        return max(_relative_residual(model, s_num, p_num, self.t, outputs),
                   _internal_residual(model, s_num, p_num, self.t))

    def _equilibrium(self, ws, residual, nfev, p, p_search, psi, course_rate, tol, check_limits) -> "Equilibrium":
        """The checked Equilibrium of a converged attempt (or the error saying why there is none)."""
        model = self.model
        s_num, p_num = self._state(ws, p, p_search, psi)
        y = model.outputs(self.t, s_num, p_num).full().ravel()
        outputs = {ch.name: float(y[i]) for i, ch in enumerate(model.channels)}
        if not np.isfinite(residual) or residual > tol:
            worst = "the surge balance" if self.straight_run else _worst_equation(model, s_num, p_num, self.t)
            raise AnalysisError(f"no steady state found (relative residual {residual:.2g} after {nfev} "
                                f"iterations, largest on {worst}); the controls may not balance it within their "
                                "limits")
        _, J, J_psi = (v.full() for v in self.function(ws, p_search, psi, [0.0, course_rate, 0.0]))
        weight = 1.0 / np.maximum(np.linalg.norm(J, axis=1), 1e-300)
        turning = abs(course_rate_of(model, s_num, p_num)) > 1e-9 * max(abs(ws[3]), 1e-3) / _length_scale(model)
        scale = np.maximum(np.abs(ws), 1e-3)
        if turning and np.max(np.abs(weight * J_psi.ravel())) > 1e-6 * np.max(np.abs(weight[:, None] * J * scale)):
            raise AnalysisError("the forces depend on the heading (wind or waves): a turn is not a steady state; "
                                "solve for the rudder (a straight course) or force the heading")
        solved = {model.parameters.names[k]: float(p_num[k]) for k in self.controls}
        for lim, k in self.rudder_limits.items() if check_limits else ():
            if abs(p_num[k]) > p[lim]:
                raise AnalysisError(f"no steady state within the rudder's limits: it would need "
                                    f"{np.degrees(p_num[k]):.3g}°, beyond ±{np.degrees(p[lim]):.3g}°")
        warnings = tuple(model.validity_warnings(self.t, s_num, p_num))
        return Equilibrium(model, p_num, s_num, solved, residual, outputs, warnings)


#: where the straight run's propeller speed starts when the scenario's is not positive (a starting point only)
PROPELLER_SPEED_GUESS = 2 * np.pi  # rad/s, 1 rps

#: the rudder-command magnitudes a continuation may start from (the first that Newton reaches from the
#: straight course), its first step and the smallest step before it gives up
CONTINUATION_STARTS = tuple(np.radians([5.0, 10.0, 20.0, 35.0]))  # rad
CONTINUATION_FIRST_STEP = np.radians(5.0)  # rad
CONTINUATION_SMALLEST_STEP = np.radians(0.01)  # rad


def _internal_imbalance(model: ShipModel, s: np.ndarray, p: np.ndarray, t: float) -> np.ndarray:
    """Each internal state's rate (and steady equation), times the ship's time scale L/U and relative to its
    size (>= 1 in its unit): a rudder still moving at its rate limit is not steady."""
    internal = model.states.internal.indices
    if model.states.internal.size == 0:
        return np.zeros(0)
    rates = model.rhs(t, s, p).full().ravel()[internal]
    steady = model.steady_rates(t, s, p).full().ravel()
    u, v = (s[model.states.index_of(k)] for k in ("u", "v"))
    speed = max(float(np.hypot(u, v)), 1e-3 * np.sqrt(9.81 * _length_scale(model)))
    time_scale = _length_scale(model) / speed
    size = np.maximum(np.abs(s[internal]), 1.0)
    return np.maximum(np.abs(rates), np.abs(steady)) * time_scale / size


def _internal_residual(model: ShipModel, s: np.ndarray, p: np.ndarray, t: float) -> float:
    """The largest internal-state imbalance (0 without internal states)."""
    return float(np.max(_internal_imbalance(model, s, p, t), initial=0.0))


def _worst_equation(model: ShipModel, s: np.ndarray, p: np.ndarray, t: float) -> str:
    """The name of the equation farthest from balance at (s, p), measured as the residual measures it: a DOF's
    force balance or an internal state's rate."""
    if not np.all(np.isfinite(model.rhs(t, s, p).full())):
        return "a non-finite right-hand side"
    y = model.outputs(t, s, p).full().ravel()
    dofs = _dof_imbalance(model, s, p, t, {ch.name: float(y[i]) for i, ch in enumerate(model.channels)})
    internal = _internal_imbalance(model, s, p, t)
    k = int(np.argmax(dofs))
    if len(internal) and internal.max() > dofs[k]:
        return f"the rate of {model.state_names[model.states.internal.indices][int(np.argmax(internal))]}"
    return f"the {('surge', 'sway', 'heave', 'roll', 'pitch', 'yaw')[k]} balance"


def course_rate_of(model: ShipModel, s: np.ndarray, p: np.ndarray) -> float:
    """The course rate psi_dot of state s."""
    r_G = p[list(model.cog_indices)]
    q, V = s[model.states.attitude.indices], s[model.states.velocity.indices]
    return float(ca.DM(dof_rates(ca.DM(q) / np.linalg.norm(q), ca.DM(V), ca.DM(r_G))[5]))


def _length_scale(model: ShipModel) -> float:
    """A length scale of the ship (Lpp, else 1 m) for non-dimensional thresholds."""
    return float(model.scenario.vessel.particulars.get("lpp", 1.0))


def with_heading_forced(scenario: Scenario) -> Scenario:
    """The scenario with its heading held at the initial one by a yaw moment (the forcing's mu is then the
    moment the steady course needs); other forcing is kept."""
    return hold_at_initial(scenario, {5: "moment_n"})


def solve_equilibrium(model: ShipModel, *, solve: tuple[str, ...] = (), speed: float | None = None,
                      p: np.ndarray | None = None, t: float | None = None, tol: float = 1e-9,
                      course_rate: float = 0.0) -> Equilibrium:
    """The steady state of the model by Newton (Levenberg-Marquardt) on its exact Jacobian.

    Parameters
    ----------
    model : ShipModel
        The built model (its rudder held at a constant angle for a straight course).
    solve : tuple of str
        The controls solved for besides the motion: ``("rudder",)``, ``("rpm",)``, ``("rudder", "rpm")``.
    speed : float, optional
        Target speed, m/s (with ``"rpm"`` solved).
    p : numpy.ndarray, optional
        Parameter vector (SI), default the model's.
    t : float, optional
        Time the inputs are taken at, s.
    tol : float
        Relative residual accepted.
    course_rate : float
        With the rudder solved: a steady turn at this yaw rate, rad/s (0: a straight course).

    Returns
    -------
    Equilibrium
        The steady state (u, v in m/s, r in rad/s, heel, trim in rad, sinkage in m, internal states), the
        solved controls, every model's force at G and the residual.
    """
    if not isinstance(model, ShipModel):
        raise AnalysisError(f"solve_equilibrium: expected a ShipModel; got {type(model).__name__}")
    solve = (solve,) if isinstance(solve, str) else tuple(solve)
    if speed is not None and (isinstance(speed, bool) or not isinstance(speed, (int, float, np.floating))):
        raise AnalysisError(f"solve_equilibrium: the speed is a number in m/s; got {speed!r}")
    problem = SteadyProblem(model, solve, speed=speed is not None, t=t)
    return problem.solve(p, speed=speed, course_rate=course_rate, tol=tol)


def self_propulsion_point(model: ShipModel, speed: float, propeller: str | None = None,
                          p: np.ndarray | None = None) -> Equilibrium:
    """The self-propulsion point: the propeller speed at which the force models' surge force vanishes in a
    straight run.

    The ship is held at its initial heave, heel, trim and internal states (the rudder at its initial angle),
    with u = speed and no other velocity, at the scenario's start time: the `SteadyProblem` case
    `straight_run`, solved on the exact Jacobian.

    Parameters
    ----------
    model : ShipModel
        The built model, with a propeller whose speed is a constant.
    speed : float
        Ship speed, m/s.
    propeller : str, optional
        Name of the propeller force model (default: the first propeller).
    p : numpy.ndarray, optional
        Parameter vector (SI), default the model's.

    Returns
    -------
    Equilibrium
        The straight run: `solved` holds the propeller speed (rad/s, positive: a balance met only astern is
        refused), `residual` the surge force relative to the largest force model's, `warnings` the force
        models' quantities outside their validity there.
    """
    if not isinstance(model, ShipModel):
        raise AnalysisError(f"self_propulsion_point: expected a ShipModel; got {type(model).__name__}")
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.floating)):
        raise AnalysisError(f"self_propulsion_point: the speed is a number in m/s; got {speed!r}")
    problem = SteadyProblem(model, ("rpm",), speed=True, t=model.simulation.t_start, straight_run=True,
                            propeller=propeller)
    point = problem.solve(p, speed=speed)
    ((name, omega),) = point.solved.items()
    if not omega > 0:  # a root of the thrust curve astern is no self-propulsion point of a ship going ahead
        raise AnalysisError(f"no self-propulsion point at {speed:g} m/s: the surge balance is met only with "
                            f"{name} = {omega * 30 / np.pi:.4g} rpm (astern); the speed is beyond what the "
                            "propeller model drives")
    return point


def self_propulsion_speed(model: ShipModel, speed: float, propeller: str | None = None,
                          p: np.ndarray | None = None) -> float:
    """The propeller speed [rad/s] of the self-propulsion point at `speed` [m/s] (`self_propulsion_point`)."""
    (omega,) = self_propulsion_point(model, speed, propeller, p).solved.values()
    return omega


def _dof_imbalance(model: ShipModel, s: np.ndarray, p: np.ndarray, t: float, outputs: dict[str, float]) -> np.ndarray:
    """The force imbalance on each DOF relative to the largest force acting on it (V_dot times the inertia)."""
    s_dot = model.rhs(t, s, p).full().ravel()
    tau = np.array([[outputs[f.output(c)] for c in FORCE_COMPONENTS] for f in model.forces])
    # a DOF that no model loads (sway in a straight run) is measured against the largest force on the ship
    # (for moments, times the largest radius of gyration)
    per_dof = np.max(np.abs(tau), axis=0)
    mass = p[model.vessel_parameter("mass")]
    inertia = np.array([mass] * 3 + [p[model.vessel_parameter(k)] for k in ("Ixx", "Iyy", "Izz")])
    force = per_dof[:3].max()
    floor = 1e-6 * np.array([force] * 3 + [force * np.sqrt(inertia[3:].max() / mass)] * 3)
    scale = np.maximum(np.maximum(per_dof, floor), 1e-300)
    return np.abs(s_dot[model.states.velocity.indices]) * inertia / scale


def _surge_imbalance(model: ShipModel, outputs: dict[str, float]) -> float:
    """The force models' surge force relative to the largest of them (the straight run's residual)."""
    X = np.array([outputs[f.output(FORCE_COMPONENTS[0])] for f in model.forces])
    return float(abs(X.sum()) / max(np.max(np.abs(X), initial=0.0), 1e-300))


def _relative_residual(model: ShipModel, s: np.ndarray, p: np.ndarray, t: float, outputs: dict[str, float]) -> float:
    """The largest DOF imbalance (`_dof_imbalance`)."""
    return float(np.max(_dof_imbalance(model, s, p, t, outputs)))
