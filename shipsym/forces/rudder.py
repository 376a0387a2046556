"""MMG rudder (Yasukawa & Yoshimura 2015) with a rate-limited, saturated actuator.

    F_N = 1/2 rho A_R U_R^2 f_alpha sin(alpha_R),  alpha_R = delta - atan(v_R / u_R),  U_R^2 = u_R^2 + v_R^2
    u_R = epsilon u_P sqrt(eta {1 + kappa (sqrt(1 + 8 K_T / (pi J^2)) - 1)}^2 + (1 - eta)),  eta = D_P / H_R
    v_R = U gamma_R beta_R,  beta_R = beta - l'_R r'  (gamma_R by the sign of beta_R)
    X_R = -(1 - t_R) F_N sin(delta),  Y_R = -(1 + a_H) F_N cos(delta),  N_R = -(x_R + a_H x_H) F_N cos(delta)

N_R is about midship (x_R = x'_R Lpp, x_H = x'_H Lpp) and is moved to G. u_P, K_T/J^2 and D_P come from the
propeller model named by `propeller:` (listed before the rudder). Positive delta turns the ship to starboard.

Actuator: the angle delta is a state, delta_dot = clip((delta_c - delta) / T_servo, -rate, +rate), with the
command clipped to +-max_angle. `servo_time_constant: 0 s` selects the ideal actuator of the MMG standard
manoeuvres: for a constant or step command the angle moves at exactly the rate limit until it reaches the
command (closed form in time, so the right-hand side has no stiff servo mode, and the model has no rudder state:
the angle is the output `rudder_delta`; an FMU restarts the closed form from the current angle when its command
input changes). Commands: constant, step (at a time),
table, zig-zag (switching at
+-heading from the initial heading, a discrete state updated after every step) or a PID heading autopilot
(its integral is a state). `rate` makes delta_dot itself the input (no limits applied): the actuator of
the optimal-control layer, where the angle and rate limits are NLP constraints.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import ClassVar

import casadi as ca
import numpy as np

from ..errors import ScenarioError
from ..scenario.schema import Node
from ..scenario.signals import Signal, read_signal
from ..core.force_model import ForceContext, ForceModel, ForceResult, Scope
from ..scenario.keys import Key, table
from .mmg_hull import midship_kinematics

def _wrap(angle: ca.SX) -> ca.SX:
    return ca.atan2(ca.sin(angle), ca.cos(angle))


@dataclass(frozen=True)
class RudderCommand:
    """What the rudder angle is commanded to: one class per `command: {type: …}`."""

    kind: ClassVar[str]
    #: internal states beside the angle (names, units)
    extra_states: ClassVar[tuple[tuple[str, str], ...]] = ()
    #: whether the ideal actuator (servo_time_constant: 0 s) can follow it in closed form
    ideal_capable: ClassVar[bool] = False

    def initial_extra(self) -> list[float]:
        return [0.0] * len(self.extra_states)

    def angle(self, ctx: ForceContext, scope: Scope, states: ca.SX):
        """(delta_c, rates of the extra states, their discrete update or None)."""
        raise NotImplementedError

    def breakpoints(self, scope: Scope) -> tuple:
        return ()

    def attributes(self) -> dict[str, object]:
        return {}


@dataclass(frozen=True)
class ConstantCommand(RudderCommand):
    value: float
    kind = "constant"
    ideal_capable = True

    def angle(self, ctx, scope, states):
        return scope.scalar("command_angle", self.value, "rad"), [], None


@dataclass(frozen=True)
class StepCommand(RudderCommand):
    value: float
    time: float
    before: float
    kind = "step"
    ideal_capable = True

    def angle(self, ctx, scope, states):
        t0 = scope.scalar("command_time", self.time)
        return ca.if_else(ctx.t >= t0, scope.scalar("command_angle", self.value, "rad"),
                          scope.scalar("command_before", self.before)), [], None

    def breakpoints(self, scope):
        return (scope.symbol("command_time"),)


@dataclass(frozen=True)
class TableCommand(RudderCommand):
    signal: Signal
    kind = "table"

    def angle(self, ctx, scope, states):
        return self.signal.expression(ctx.t, scope, "command_angle", "rad"), [], None

    def breakpoints(self, scope):
        return self.signal.breakpoints


@dataclass(frozen=True)
class ZigzagCommand(RudderCommand):
    """±value, switching after the step that crosses ±heading from the initial heading (a discrete state)."""

    value: float
    heading: float
    time: float
    initial_heading: float
    first: str  #: starboard or port
    kind = "zigzag"
    extra_states = (("zigzag_sign", "1"),)

    def initial_extra(self):
        return [1.0 if self.first == "starboard" else -1.0]

    def angle(self, ctx, scope, states):
        angle = scope.scalar("command_angle", self.value, "rad")
        switch = scope.scalar("command_heading", self.heading)
        t0 = scope.scalar("command_time", self.time)
        psi0 = scope.scalar("command_initial_heading", self.initial_heading)
        sign = states[1]
        dpsi = _wrap(ctx.euler[2] - psi0)
        # starboard rudder until psi - psi0 >= +switch, then port until <= -switch, …
        new_sign = ca.if_else(ca.logic_and(sign > 0, dpsi >= switch), -1,
                              ca.if_else(ca.logic_and(sign < 0, dpsi <= -switch), 1, sign))
        return ca.if_else(ctx.t >= t0, sign * angle, 0), [0], [new_sign]

    def attributes(self):
        return {"zigzag_heading_deg": float(np.degrees(self.heading))}


@dataclass(frozen=True)
class AutopilotCommand(RudderCommand):
    """PID on the heading error; its integral is a state."""

    heading: float
    kp: float
    ki: float = 0.0  # 1/s
    kd: float = 0.0  # s
    kind = "autopilot"
    extra_states = (("heading_error_integral", "rad*s"),)

    def angle(self, ctx, scope, states):
        ref = scope.scalar("command_heading", self.heading)
        kp, ki, kd = (scope.scalar(f"command_{k}", getattr(self, k)) for k in ("kp", "ki", "kd"))
        e = _wrap(ctx.euler[2] - ref)
        return -(kp * e + ki * states[1] + kd * ctx.V[5]), [e], None


@dataclass(frozen=True)
class RateCommand(RudderCommand):
    """delta_dot itself is the input (no limits applied): the optimal-control layer's actuator, whose angle
    and rate limits are NLP constraints."""

    rate: float = 0.0
    kind = "rate"
    ideal_capable = True  # the rate input bypasses the actuator


COMMANDS: dict[str, type[RudderCommand]] = {c.kind: c for c in (ConstantCommand, StepCommand, TableCommand,
                                                                 ZigzagCommand, AutopilotCommand, RateCommand)}

#: the keys of `command:` (each type reads some of them)
COMMAND_KEYS = table(
    "rudder.command",
    "type: constant {angle} | step {angle, time, before} | table {angle: {file: …}} | zigzag {angle, heading, "
    "time, initial_heading, first} | rate {rate} | autopilot {heading, kp, ki, kd}",
    type=Key("the kind of command", "string", choices=tuple(COMMANDS)),
    angle=Key("commanded rudder angle (zigzag: the rudder angle of the zig-zag; table: a time table)", "signal",
              condition="required by constant, step, table and zigzag"),
    time=Key("time of the step, or of the zig-zag's first helm", "time", required=False, default=0.0,
             why_default="at the start of the run"),
    before=Key("rudder angle commanded before the step", "angle", required=False, default=0.0,
               why_default="midships"),
    heading=Key("zigzag: heading change that reverses the helm; autopilot: the heading to hold", "angle",
                condition="required by zigzag and autopilot"),
    initial_heading=Key("the heading the zig-zag's heading change is counted from", "angle", required=False,
                        default=0.0, why_default="the initial heading of the scenarios (north)"),
    first=Key("side of the zig-zag's first helm", "string", required=False, default="starboard",
              choices=("starboard", "port"), why_default="as the IMO standard zig-zag is usually begun"),
    rate=Key("constant rate of the commanded angle", "angular_speed", required=False, default=0.0,
             why_default="a constant angle"),
    kp=Key("autopilot's proportional gain (rad of rudder per rad of heading error)", condition="required by "
           "autopilot"),
    ki=Key("autopilot's integral gain", "frequency", required=False, default=0.0, why_default="no integral action"),
    kd=Key("autopilot's derivative gain", "time", required=False, default=0.0, why_default="no derivative action"),
)


def parse_command(cmd: Node) -> RudderCommand:
    """The command of a `command: {type: …}` node."""
    kind = cmd.read("type")
    if kind == "constant":
        out: RudderCommand = ConstantCommand(cmd.quantity("angle", "angle"))
    elif kind == "step":
        out = StepCommand(cmd.quantity("angle", "angle"), cmd.read("time"), cmd.read("before"))
    elif kind == "table":
        out = TableCommand(read_signal(cmd, "angle", "angle"))
    elif kind == "zigzag":
        out = ZigzagCommand(cmd.quantity("angle", "angle"), cmd.quantity("heading", "angle"),
                            cmd.read("time"), cmd.read("initial_heading"), cmd.read("first"))
    elif kind == "rate":
        out = RateCommand(cmd.read("rate"))
    else:
        out = AutopilotCommand(cmd.quantity("heading", "angle"), cmd.number("kp"),
                               cmd.read("ki"), cmd.read("kd"))
    cmd.finish()
    return out


#: servo time constant of the rudder actuator when a scenario gives none
DEFAULT_SERVO_TIME_CONSTANT = 0.5  # s, full scale (Froude-scaled with the vessel), assumed
RUDDER_COEFFICIENTS = ("t_R", "a_H", "x_H", "x_R", "gamma_R_negative", "gamma_R_positive", "l_R", "epsilon", "kappa",
                       "f_alpha")
#: admissible ranges of the MMG rudder coefficients (their physical meaning; Yasukawa & Yoshimura 2015)
#: what each coefficient is (Yasukawa & Yoshimura 2015, their notation)
RUDDER_MEANINGS = {
    "t_R": "steering resistance deduction factor t_R", "a_H": "rudder force increase factor a_H",
    "x_H": "x'_H = x_H / Lpp of the additional lateral force", "x_R": "x'_R = x_R / Lpp of the rudder",
    "gamma_R_negative": "flow straightening coefficient gamma_R for beta_R < 0",
    "gamma_R_positive": "flow straightening coefficient gamma_R for beta_R > 0",
    "l_R": "effective longitudinal coordinate l'_R = l_R / Lpp of the rudder (for beta_R)",
    "epsilon": "ratio epsilon = (1 - w_R) / (1 - w_P) of the wakes at rudder and propeller",
    "kappa": "kappa of the propeller slipstream's speed at the rudder",
    "f_alpha": "rudder lift gradient f_alpha (per rad)",
}
RUDDER_COEFFICIENT_RANGES = {
    "t_R": {"between": (0.0, 0.99)}, "a_H": {"nonnegative": True}, "gamma_R_negative": {"positive": True},
    "gamma_R_positive": {"positive": True}, "epsilon": {"positive": True}, "kappa": {"nonnegative": True},
    "f_alpha": {"positive": True}, "x_R": {"between": (-1.0, 0.0)}, "x_H": {"between": (-1.0, 0.0)},
}


@dataclass(frozen=True)
class RudderInputs:
    L: float  #: Lpp, m
    geom: Mapping[str, float]  #: area (m^2) and span (m)
    coef: Mapping[str, float]  #: the MMG rudder coefficients t_R … f_alpha
    rate: float  #: rate limit, rad/s
    max_angle: float  #: rad
    T_servo: float  #: servo time constant, s (0: the ideal actuator)
    propeller: str  #: name of the propeller model it reads
    initial_angle: float  #: rad
    force_depth: float | None  #: m, body z (None: the height of G)
    command: RudderCommand


class Rudder(ForceModel):
    kind = "rudder"
    Inputs = RudderInputs
    inputs: RudderInputs  #: the model's inputs, typed
    KEYS = table(
        "rudder", "MMG rudder normal force with hull interaction (Yasukawa & Yoshimura 2015) and a rate-limited "
        "steering gear. Needs the vessel particular lpp and the propeller model.",
        area=Key("movable rudder area A_R", "area", positive=True),
        span=Key("rudder span H_R", "length", positive=True),
        **{k: Key(RUDDER_MEANINGS[k], **RUDDER_COEFFICIENT_RANGES.get(k, {})) for k in RUDDER_COEFFICIENTS},
        rate_limit=Key("steering gear's largest rudder rate", "angular_speed", positive=True),
        max_angle=Key("largest rudder angle", "angle", between=(1e-6, np.pi / 2)),
        servo_time_constant=Key("time constant of the steering gear's first-order response (0: ideal, the angle "
                                "ramps at the rate limit)", "time", required=False, nonnegative=True,
                                default=DEFAULT_SERVO_TIME_CONSTANT, default_varies=True,
                                why_default="0.5 s at full scale, assumed, Froude-scaled with the vessel"),
        propeller=Key("name of the propeller model whose slipstream acts on the rudder", "string", required=False,
                      default="propeller", why_default="the propeller model's own name"),
        initial_angle=Key("rudder angle at t = 0", "angle", required=False, default=0.0, why_default="midships"),
        force_depth=Key("depth (z) where the rudder force acts", "length", required=False),
        command=Key("the helm: {type: constant | step | table | zigzag | rate | autopilot, …}", "mapping",
                    required=False, keys=COMMAND_KEYS, why_default="rudder held midships"),
    )

    @classmethod
    def parse(cls, node, vessel) -> RudderInputs:
        node.expect(*RUDDER_COEFFICIENTS)
        servo_default = DEFAULT_SERVO_TIME_CONSTANT * (vessel.scaling.factor("time") if vessel.scaling else 1.0)
        inputs = RudderInputs(
            L=vessel.particular("lpp", node.sub("model")),
            geom=MappingProxyType(
                {
                    "area": node.read("area"),
                    "span": node.read("span"),
                }
            ),
            coef=MappingProxyType(
                {k: node.read(k) for k in RUDDER_COEFFICIENTS}
            ),
            rate=node.read("rate_limit"),
            max_angle=node.read("max_angle"),
            T_servo=node.quantity("servo_time_constant", "time", servo_default, nonnegative=True),
            propeller=node.read("propeller"),
            initial_angle=node.read("initial_angle"),
            force_depth=node.read("force_depth"),
            command=parse_command(node.node("command", {"type": "constant", "angle": "0 deg"})),
        )
        if inputs.max_angle <= 0 or inputs.rate <= 0:
            raise ScenarioError(node.path, "rate_limit and max_angle must be positive")
        if inputs.T_servo < 0:
            raise ScenarioError(node.sub("servo_time_constant"), "expected a time >= 0 (0 s: ideal actuator)")
        ideal = inputs.T_servo == 0
        if ideal and not inputs.command.ideal_capable:
            raise ScenarioError(node.sub("servo_time_constant"), "the ideal actuator (0 s) needs a constant or "
                                f"step command (got {inputs.command.kind}); give a servo time constant > 0")
        if ideal and isinstance(inputs.command, StepCommand) and inputs.command.before != inputs.initial_angle:
            raise ScenarioError(node.sub("initial_angle"), "with the ideal actuator, initial_angle must equal "
                                "command.before")
        node.finish()
        return inputs

    @property
    def ideal(self) -> bool:
        return self.inputs.T_servo == 0

    @property
    def closed_form(self) -> bool:
        """The ideal actuator with a constant or step command: the angle is a function of time, not a state."""
        return self.ideal and not isinstance(self.inputs.command, RateCommand)

    @property
    def state_names(self) -> tuple[str, ...]:
        # the ideal actuator's angle is a closed form in time: no state (an integrated copy of it drifted from
        # the angle the forces use at every kink of an RK4 step, 0.04 deg at a step command, and was what
        # res["rudder_delta"] and an FMU reported)
        return () if self.closed_form else ("delta",) + tuple(n for n, _ in self.inputs.command.extra_states)

    @property
    def state_units(self) -> tuple[str, ...]:
        return () if self.closed_form else ("rad",) + tuple(u for _, u in self.inputs.command.extra_states)

    def controls(self) -> dict[str, tuple[str, str]]:
        return {"command_angle": ("rad", "rudder command angle (positive to starboard)"),
                "command_rate": ("rad/s", "rudder rate, the input of the rate actuator")}

    def with_command(self, command: RudderCommand, servo_time_constant: float | None = None) -> "Rudder":
        """This rudder with another command (and servo time constant); the original is left as it is."""
        T = self.inputs.T_servo if servo_time_constant is None else servo_time_constant
        if T == 0 and not command.ideal_capable:
            raise ScenarioError(self.name, f"the ideal actuator cannot follow a {command.kind} command")
        return self.replace(command=command, T_servo=T)

    def dependencies(self) -> dict[str, tuple[str, tuple[str, ...]]]:
        return {"propeller": (self.inputs.propeller, ("propeller",))}

    def dataset_attributes(self) -> dict[str, object]:
        return {"rudder_command": self.inputs.command.kind, **self.inputs.command.attributes()}

    def initial_states(self) -> list[float]:
        return [] if self.closed_form else [self.inputs.initial_angle] + self.inputs.command.initial_extra()

    def build(self, ctx: ForceContext, scope: Scope, states: ca.SX) -> ForceResult:
        if isinstance(self.inputs.command, RateCommand):
            return self._forces(ctx, scope, states[0], scope.scalar("command_rate", self.inputs.command.rate),
                                states[0], [], None)
        max_angle = scope.scalar("max_angle", self.inputs.max_angle)
        rate = scope.scalar("rate_limit", self.inputs.rate)
        if self.ideal:
            delta_c, delta, times = self._ideal_angle(ctx, scope, max_angle, rate)
            return self._forces(ctx, scope, delta, ca.SX(0, 1), delta_c, [], None, times, steady=ca.SX(0, 1))
        delta_c_raw, extra_rates, extra_update = self.inputs.command.angle(ctx, scope, states)
        T_servo = scope.scalar("servo_time_constant", self.inputs.T_servo)
        delta = states[0]
        delta_c = ca.fmin(ca.fmax(delta_c_raw, -max_angle), max_angle)
        delta_dot = ca.fmin(ca.fmax((delta_c - delta) / T_servo, -rate), rate)
        update = ca.vertcat(delta, *extra_update) if extra_update is not None else None
        # steady: the angle at its (clipped) command; the rate limit's clip would make this row flat
        return self._forces(
            ctx,
            scope,
            delta,
            delta_dot,
            delta_c,
            extra_rates,
            update,
            self.inputs.command.breakpoints(scope),
            steady=ca.vertcat((delta_c - delta) / T_servo, *extra_rates),
        )

    def _ideal_angle(self, ctx: ForceContext, scope: Scope, max_angle, rate):
        """(delta_c, delta, kink times) of the ideal actuator: from the angle before the step (a constant
        command: from the initial angle at t = 0) to the command at exactly the rate limit."""
        clip = lambda a: ca.fmin(ca.fmax(a, -max_angle), max_angle)  # noqa: E731
        cmd = self.inputs.command
        if isinstance(cmd, StepCommand):
            t0 = scope.scalar("command_time", cmd.time)
            before = clip(scope.scalar("command_before", cmd.before))
        else:
            t0, before = 0.0, clip(scope.scalar("initial_angle", self.inputs.initial_angle))
        target = clip(scope.scalar("command_angle", cmd.value, "rad"))
        change = target - before
        tau = ca.fmax(ctx.t - t0, 0)
        delta = before + ca.fmin(ca.fmax(change, -rate * tau), rate * tau)
        delta_c = ca.if_else(ctx.t >= t0, target, before)
        return delta_c, delta, (t0, t0 + ca.fabs(change) / rate)

    def _forces(self, ctx, scope, delta, delta_dot, delta_c, extra_rates, update, times=(), steady=None) -> ForceResult:
        L = scope.scalar("lpp", self.inputs.L, "m")
        A_R = scope.scalar("area", self.inputs.geom["area"])
        H_R = scope.scalar("span", self.inputs.geom["span"])
        k = {name: scope.scalar(name, v) for name, v in self.inputs.coef.items()}

        u, v_m, r, U, beta = midship_kinematics(ctx, L)
        D_P = ctx.output_of(self.inputs.propeller, "diameter")
        u_P = ctx.output_of(self.inputs.propeller, "inflow_speed")
        kt_j2 = ctx.output_of(self.inputs.propeller, "kt_over_j2")
        eta = D_P / H_R
        jet = ca.sqrt(ca.fmax(1 + 8 * kt_j2 / ca.pi, 0))
        u_R = k["epsilon"] * u_P * ca.sqrt(eta * (1 + k["kappa"] * (jet - 1)) ** 2 + (1 - eta))
        beta_R = beta - k["l_R"] * r * L / U
        gamma_R = ca.if_else(beta_R < 0, k["gamma_R_negative"], k["gamma_R_positive"])
        v_R = U * gamma_R * beta_R
        alpha_R = delta - ca.atan2(v_R, u_R)
        F_N = 0.5 * ctx.rho * A_R * (u_R**2 + v_R**2) * k["f_alpha"] * ca.sin(alpha_R)
        X_R = -(1 - k["t_R"]) * F_N * ca.sin(delta)
        Y_R = -(1 + k["a_H"]) * F_N * ca.cos(delta)
        N_R = -(k["x_R"] + k["a_H"] * k["x_H"]) * L * F_N * ca.cos(delta)
        z = ctx.r_G[2] if self.inputs.force_depth is None else scope.scalar("force_depth", self.inputs.force_depth)
        tau = ctx.at_G(ca.vertcat(X_R, Y_R, 0), ca.vertcat(0, 0, z), ca.vertcat(0, 0, N_R))
        outputs = {
            "delta": (delta, "rad"), "delta_command": (delta_c, "rad"), "normal_force": (F_N, "N"),
            "angle_of_attack": (alpha_R, "rad"), "inflow_speed": (u_R, "m/s"),
            "X_R": (X_R, "N"), "Y_R": (Y_R, "N"), "N_R_midship": (N_R, "N*m"),
        }
        return ForceResult(tau, outputs, state_rates=ca.vertcat(delta_dot, *extra_rates), discrete_update=update,
                           breakpoints=times, steady_rates=steady)
