/* shipsym FMU: the ship model behind the FMI functions (see shipsym_core.h). Part of shipsym (MIT licence). */
#include "shipsym_core.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shipsym_casadi.h"

/* SS_STATE_TAG (shipsym_config.h, from the GUID): the first word of a serialised FMU state */

typedef int (*ss_work_fn)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);

static const ss_work_fn WORK[] = {ss_step_work, ss_derived_work, ss_rhs_work, ss_outputs_work, ss_jvp_work,
                                  ss_breakpoints_work, ss_project_work};

int ss_create(ss_model *m) {
    casadi_int n_arg = 0, n_res = 0, n_iw = 0, n_w = 0;
    size_t k;
    memset(m, 0, sizeof(*m));
    for (k = 0; k < sizeof(WORK) / sizeof(WORK[0]); ++k) {
        casadi_int a, r, i, w;
        if (WORK[k](&a, &r, &i, &w)) {
            snprintf(m->message, sizeof(m->message), "the compiled model's work sizes are unavailable");
            return -1;
        }
        n_arg = a > n_arg ? a : n_arg;
        n_res = r > n_res ? r : n_res;
        n_iw = i > n_iw ? i : n_iw;
        n_w = w > n_w ? w : n_w;
    }
    m->arg = calloc((size_t)n_arg + 1, sizeof(*m->arg));
    m->res = calloc((size_t)n_res + 1, sizeof(*m->res));
    m->iw = calloc((size_t)n_iw + 1, sizeof(*m->iw));
    m->w = calloc((size_t)n_w + 1, sizeof(*m->w));
    if (!m->arg || !m->res || !m->iw || !m->w) {
        ss_destroy(m);
        snprintf(m->message, sizeof(m->message), "out of memory");
        return -1;
    }
    ss_start_values(m);
    return 0;
}

void ss_destroy(ss_model *m) {
    free((void *)m->arg);
    free(m->res);
    free(m->iw);
    free(m->w);
    m->arg = NULL;
    m->res = NULL;
    m->iw = NULL;
    m->w = NULL;
}

static void invalidate(ss_model *m, int parameters) {
    if (parameters) m->have_d = 0;
    m->have_sdot = 0;
    m->have_y = 0;
}

void ss_start_values(ss_model *m) {
    memcpy(m->x.p, SS_P_START, sizeof(m->x.p));
    memcpy(m->x.s, SS_S_START, sizeof(m->x.s));
    m->x.k = 0.0;
    m->x.t_start = SS_T_START;
    m->x.time = SS_T_START;
    m->x.dt = SS_DT_START;
    ss_restart_angles(m);
    invalidate(m, 1);
}

void ss_restart_angles(ss_model *m) { m->x.angle_known = 0.0; }

/* roll (kind 0) or heading (kind 1) in (-pi, pi] from the attitude quaternion (qr qi qj qk: states 3-6), in a
   form that does not need |q| = 1: only the turns are taken from it, the value from the compiled outputs */
static double attitude_angle(const double *s, int kind) {
    const double a = s[3], b = s[4], c = s[5], d = s[6];
    if (kind == 0) return atan2(2 * (a * b + c * d), a * a - b * b - c * c + d * d);
    return atan2(2 * (a * d + b * c), a * a + b * b - c * c - d * d);
}

static const double TWO_PI = 6.283185307179586;

/* the continuous value nearest to `reference` of an angle whose wrapped value is `wrapped` */
static double nearest_turn(double wrapped, double reference) {
    return wrapped + TWO_PI * floor((reference - wrapped) / TWO_PI + 0.5);
}

static void track_state(ss_model *m, const double *s) {
    int c;
    for (c = 0; c < SS_NCONT; ++c) {
        const double w = attitude_angle(s, SS_CONT_KIND[c]);
        m->x.angle[c] = m->x.angle_known != 0.0 ? nearest_turn(w, m->x.angle[c]) : w;
    }
    m->x.angle_known = 1.0;
}

void ss_track_angles(ss_model *m) { track_state(m, m->x.s); }

static int call(ss_model *m, int (*fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int),
                const char *what) {
    if (fn(m->arg, m->res, (casadi_int *)m->iw, m->w, 0)) {
        snprintf(m->message, sizeof(m->message), "the compiled %s failed at t = %.17g s", what, m->x.time);
        return -1;
    }
    return 0;
}

static int derived(ss_model *m) {
    if (m->have_d) return 0;
    m->arg[0] = m->x.p;
    m->res[0] = m->d;
    if (call(m, ss_derived, "mass-matrix inverse")) return -1;
    m->have_d = 1;
    return 0;
}

static int outputs(ss_model *m);

static int first_non_finite(const double *v, int n) {
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return i;
    return -1;
}

int ss_set(ss_model *m, unsigned vr, double value, int states_settable) {
    if (vr < SS_VR_S) {
        if (SS_P_KIND[vr] == SS_HIDDEN) {
            snprintf(m->message, sizeof(m->message), "value reference %u is set by the FMU itself", vr);
            return -1;
        }
        if (!isfinite(value)) {
            snprintf(m->message, sizeof(m->message), "%s: not a finite number", SS_P_NAME[vr]);
            return -1;
        }
        if ((SS_P_RANGE[vr] == SS_POSITIVE && !(value > 0)) || (SS_P_RANGE[vr] == SS_NONNEGATIVE && !(value >= 0)) ||
            (SS_P_RANGE[vr] == SS_BETWEEN && !(value >= SS_P_LOW[vr] && value <= SS_P_HIGH[vr]))) {
            if (SS_P_RANGE[vr] == SS_BETWEEN)
                snprintf(m->message, sizeof(m->message), "%s = %.17g: expected a value in [%.17g, %.17g] (SI)",
                         SS_P_NAME[vr], value, SS_P_LOW[vr], SS_P_HIGH[vr]);
            else
                snprintf(m->message, sizeof(m->message), "%s = %.17g: expected a %s value (SI)", SS_P_NAME[vr], value,
                         SS_P_RANGE[vr] == SS_POSITIVE ? "positive" : "non-negative");
            return -1;
        }
        if (SS_P_REBASE_TIME[vr] >= 0 && value != m->x.p[vr]) {
            /* an ideal rudder's new command: its angle moves from where it is now at the rate limit */
            double *y;
            if (outputs(m)) return -1;
            y = m->y;
            m->x.p[SS_P_REBASE_BEFORE[vr]] = y[SS_P_REBASE_Y[vr]];
            m->x.p[SS_P_REBASE_TIME[vr]] = m->x.time;
        }
        m->x.p[vr] = value;
        /* a prescribed motion given now is extrapolated from now */
        if (SS_P_KIND[vr] == SS_MOTION_INPUT) {
            m->x.p[SS_P_REFERENCE[vr]] = m->x.time;
            m->motion_given = m->project;
        }
        invalidate(m, SS_P_KIND[vr] == SS_PARAMETER);
        return 0;
    }
    if (vr < SS_VR_SDOT) {
        if (!states_settable) {
            snprintf(m->message, sizeof(m->message), "state %s can be set before initialisation ends only",
                     SS_S_NAME[vr - SS_VR_S]);
            return -1;
        }
        if (!isfinite(value)) {
            snprintf(m->message, sizeof(m->message), "state %s: not a finite number", SS_S_NAME[vr - SS_VR_S]);
            return -1;
        }
        m->x.s[vr - SS_VR_S] = value;
        invalidate(m, 0);
        return 0;
    }
    if (vr == SS_VR_DT) {
        if (!(value > 0) || !isfinite(value)) {
            snprintf(m->message, sizeof(m->message), "solver.step must be a positive number of seconds");
            return -1;
        }
        m->x.dt = value;
        return 0;
    }
    snprintf(m->message, sizeof(m->message), "value reference %u is not a parameter, an input or a state", vr);
    return -1;
}

int ss_is_state(unsigned vr) { return vr >= SS_VR_S && vr < SS_VR_SDOT; }

/* the state takes the forced DOFs' given values and rates (Co-Simulation) */
static int take_motion(ss_model *m) {
    if (!m->motion_given) return 0;
    m->arg[0] = &m->x.time;
    m->arg[1] = m->x.s;
    m->arg[2] = m->x.p;
    m->res[0] = m->s_next;
    if (call(m, ss_project, "prescribed-motion projection")) return -1;
    memcpy(m->x.s, m->s_next, sizeof(m->x.s));
    m->motion_given = 0;
    m->have_sdot = 0;
    m->have_y = 0;
    return 0;
}

typedef int (*ss_casadi_fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);

/* f(t, s, p, d) into out, unless `have` says it is current (the cache of ds/dt and of the outputs) */
static int evaluate(ss_model *m, ss_casadi_fn f, double *out, int *have, const char *what) {
    if (take_motion(m)) return -1;
    if (*have) return 0;
    if (derived(m)) return -1;
    m->arg[0] = &m->x.time;
    m->arg[1] = m->x.s;
    m->arg[2] = m->x.p;
    m->arg[3] = m->d;
    m->res[0] = out;
    if (call(m, f, what)) return -1;
    *have = 1;
    return 0;
}

static int rates(ss_model *m) { return evaluate(m, ss_rhs, m->sdot, &m->have_sdot, "right-hand side"); }

/* the outputs at the current state, the continuous angles without their 2 pi jumps (shipsym's results) */
static int outputs(ss_model *m) {
    int c, fresh = !m->have_y;
    if (evaluate(m, ss_outputs, m->y, &m->have_y, "outputs")) return -1;
    if (fresh && SS_NCONT > 0) {
        ss_track_angles(m);
        for (c = 0; c < SS_NCONT; ++c) m->y[SS_CONT_Y[c]] = nearest_turn(m->y[SS_CONT_Y[c]], m->x.angle[c]);
    }
    return 0;
}

int ss_get(ss_model *m, unsigned vr, double *value) {
    if (vr < SS_VR_S) {
        *value = m->x.p[vr];
    } else if (vr < SS_VR_SDOT) {
        if (take_motion(m)) return -1;
        *value = m->x.s[vr - SS_VR_S];
    } else if (vr < SS_VR_Y) {
        if (rates(m)) return -1;
        *value = m->sdot[vr - SS_VR_SDOT];
    } else if (vr < SS_VR_DT) {
        if (outputs(m)) return -1;
        *value = m->y[vr - SS_VR_Y];
    } else if (vr == SS_VR_DT) {
        *value = m->x.dt;
    } else {
        snprintf(m->message, sizeof(m->message), "no variable has value reference %u", vr);
        return -1;
    }
    return 0;
}

int ss_do_step(ss_model *m, double t, double h) {
    const double tol = 1e-9 * (fabs(t) + fabs(h) + m->x.dt);
    double n_real = h / m->x.dt;
    long long n, j;
    int bad;
    if (!isfinite(t) || !isfinite(h)) {
        snprintf(m->message, sizeof(m->message), "doStep from t = %g s by %g s: not finite numbers", t, h);
        return -1;
    }
    if (n_real > (double)SS_MAX_STEPS_PER_CALL) {
        snprintf(m->message, sizeof(m->message),
                 "a communication step of %.17g s is %.3g internal steps of %.17g s, more than the %lld one doStep "
                 "takes: give shorter communication steps or a larger solver.step", h, n_real, m->x.dt,
                 SS_MAX_STEPS_PER_CALL);
        return -1;
    }
    n = llround(n_real);
    if (fabs(t - m->x.time) > tol) {
        snprintf(m->message, sizeof(m->message),
                 "doStep from t = %.17g s, but the FMU is at t = %.17g s (set an earlier FMU state to go back)", t,
                 m->x.time);
        return -1;
    }
    if (!(h > 0) || n < 1 || fabs(n * m->x.dt - h) > tol) {
        snprintf(m->message, sizeof(m->message),
                 "communication step %.17g s is not a whole number of internal steps of %.17g s (solver.step)", h,
                 m->x.dt);
        return -1;
    }
    if (derived(m) || take_motion(m)) return -1;
    memcpy(m->s_aug, m->x.s, sizeof(m->x.s));
    m->s_aug[SS_NS] = m->x.k;
    for (j = 0; j < n; ++j) {
        m->arg[0] = m->s_aug;
        m->arg[1] = &m->x.t_start;
        m->arg[2] = &m->x.dt;
        m->arg[3] = m->x.p;
        m->arg[4] = m->d;
        m->res[0] = m->s_next;
        if (call(m, ss_step, "RK4 step")) return -1;
        bad = first_non_finite(m->s_next, SS_NS);
        if (bad >= 0) {
            snprintf(m->message, sizeof(m->message), "state %s is not finite at t = %.17g s (the step from %.17g s)",
                     SS_S_NAME[bad], m->x.t_start + m->s_next[SS_NS] * m->x.dt,
                     m->x.t_start + m->s_aug[SS_NS] * m->x.dt);
            return -1;
        }
        memcpy(m->s_aug, m->s_next, sizeof(m->s_next));
        if (SS_NCONT > 0) track_state(m, m->s_aug); /* every internal step: a long doStep keeps the turns */
    }
    memcpy(m->x.s, m->s_aug, sizeof(m->x.s));
    m->x.k = m->s_aug[SS_NS];
    m->x.time = m->x.t_start + m->x.k * m->x.dt;
    invalidate(m, 0);
    return 0;
}

int ss_derivatives(ss_model *m, double *sdot) {
    int bad;
    if (rates(m)) return -1;
    bad = first_non_finite(m->sdot, SS_NS);
    if (bad >= 0) {
        snprintf(m->message, sizeof(m->message), "the rate of %s is not finite at t = %.17g s", SS_S_NAME[bad],
                 m->x.time);
        return -1;
    }
    memcpy(sdot, m->sdot, sizeof(m->sdot));
    return 0;
}

int ss_set_time(ss_model *m, double t) {
    if (!isfinite(t)) {
        snprintf(m->message, sizeof(m->message), "time %g s: not a finite number", t);
        return -1;
    }
    m->x.time = t;
    invalidate(m, 0);
    return 0;
}

int ss_next_breakpoint(ss_model *m, double *t_next) {
    int i, found = 0;
    if (SS_NBP == 0) return 0;
    m->arg[0] = m->x.p;
    m->res[0] = m->breakpoints;
    if (call(m, ss_breakpoints, "breakpoints")) return 0;
    for (i = 0; i < SS_NBP; ++i) {
        double b = m->breakpoints[i];
        if (b > m->x.time * (1 + 1e-12) + 1e-12 && (!found || b < *t_next)) {
            *t_next = b;
            found = 1;
        }
    }
    return found;
}

int ss_directional(ss_model *m, const unsigned *unknown, size_t n_unknown, const unsigned *known,
                   size_t n_known, const double *dv_known, double *dv_unknown) {
    size_t i;
    memset(m->seed_s, 0, sizeof(m->seed_s));
    memset(m->seed_p, 0, sizeof(m->seed_p));
    for (i = 0; i < n_known; ++i) {
        if (known[i] < SS_VR_S) {
            m->seed_p[known[i]] += dv_known[i];
        } else if (known[i] < SS_VR_SDOT) {
            m->seed_s[known[i] - SS_VR_S] += dv_known[i];
        } else {
            snprintf(m->message, sizeof(m->message), "value reference %u is not a known (a state or an input)",
                     known[i]);
            return -1;
        }
    }
    m->arg[0] = &m->x.time;
    m->arg[1] = m->x.s;
    m->arg[2] = m->x.p;
    m->arg[3] = m->seed_s;
    m->arg[4] = m->seed_p;
    m->res[0] = m->sens_sdot;
    m->res[1] = m->sens_y;
    if (call(m, ss_jvp, "directional derivative")) return -1;
    for (i = 0; i < n_unknown; ++i) {
        unsigned vr = unknown[i];
        if (vr < SS_VR_S) {
            dv_unknown[i] = m->seed_p[vr];
        } else if (vr < SS_VR_SDOT) {
            dv_unknown[i] = m->seed_s[vr - SS_VR_S];
        } else if (vr < SS_VR_Y) {
            dv_unknown[i] = m->sens_sdot[vr - SS_VR_SDOT];
        } else if (vr < SS_VR_DT) {
            dv_unknown[i] = m->sens_y[vr - SS_VR_Y];
        } else {
            snprintf(m->message, sizeof(m->message), "value reference %u is not an unknown", vr);
            return -1;
        }
    }
    return 0;
}

size_t ss_state_size(void) { return sizeof(unsigned) + sizeof(ss_dynamic); }

void ss_state_save(const ss_model *m, void *buffer) {
    const unsigned magic = SS_STATE_TAG;
    memcpy(buffer, &magic, sizeof(magic));
    memcpy((char *)buffer + sizeof(magic), &m->x, sizeof(m->x));
}

int ss_state_load(ss_model *m, const void *buffer, size_t size) {
    unsigned magic;
    if (size != ss_state_size()) {
        snprintf(m->message, sizeof(m->message), "an FMU state of %zu bytes; this FMU's are %zu", size,
                 ss_state_size());
        return -1;
    }
    memcpy(&magic, buffer, sizeof(magic));
    if (magic != SS_STATE_TAG) {
        snprintf(m->message, sizeof(m->message), "not an FMU state of this FMU");
        return -1;
    }
    memcpy(&m->x, (const char *)buffer + sizeof(magic), sizeof(m->x));
    invalidate(m, 1);
    return 0;
}
