/* shipsym FMU: the ship model behind the FMI functions, independent of the FMI version.

   Values by value reference (parameters and inputs, states, state derivatives, outputs, the internal step),
   the fixed-step RK4 loop of a communication step, derivatives, directional derivatives from the exact
   Jacobian, and the copy of what changes while the FMU runs (an FMU state). The numbers and the CasADi
   functions come from two generated files: shipsym_config.h (sizes, start values, value references) and
   shipsym_casadi.h/.c (the compiled model). Part of shipsym (MIT licence). */
#ifndef SHIPSYM_CORE_H
#define SHIPSYM_CORE_H

#include <stddef.h>

#include "shipsym_config.h"

/* what a parameter-vector entry is to an importer */
enum { SS_PARAMETER = 0, SS_INPUT = 1, SS_MOTION_INPUT = 2, SS_HIDDEN = 3 };

/* a parameter's admissible range, as `shipsym run` checks it (SS_P_RANGE, SS_P_LOW, SS_P_HIGH) */
enum { SS_ANY = 0, SS_POSITIVE = 1, SS_NONNEGATIVE = 2, SS_BETWEEN = 3 };

/* the most internal RK4 steps one doStep takes: a communication step of 1e5 s at dt = 0.1 s (a longer one is
   refused, not left to run for hours) */
#define SS_MAX_STEPS_PER_CALL 1000000LL

/* the value references: p, then s, then ds/dt, then the output channels, then the internal step */
#define SS_VR_S (SS_NP)
#define SS_VR_SDOT (SS_NP + SS_NS)
#define SS_VR_Y (SS_NP + 2 * SS_NS)
#define SS_VR_DT (SS_NP + 2 * SS_NS + SS_NY)
#define SS_N_VR (SS_VR_DT + 1)

/* everything that changes while the FMU runs: what an FMU state holds */
typedef struct {
    double p[SS_NP];
    double s[SS_NS];
    double k;       /* RK4 steps taken since the start time: t = t_start + k dt, no accumulated round-off */
    double t_start; /* s */
    double time;    /* s */
    double dt;      /* the internal RK4 step, s */
    /* the continuous angles (heading, heel: SS_CONT_Y): their value at the last consistent state, from which the
       next is unwrapped; angle_known 0 until the first one (after the start or initialisation: as in shipsym's
       results, each starts at its wrapped value) */
    double angle[SS_NCONT > 0 ? SS_NCONT : 1];
    double angle_known;
} ss_dynamic;

typedef void (*ss_log_fn)(void *env, int is_error, const char *message);

typedef struct {
    ss_dynamic x;
    double d[SS_ND > 0 ? SS_ND : 1]; /* the parameter-only terms (M_T^-1), recomputed when p changes */
    double sdot[SS_NS];
    double y[SS_NY];
    double s_aug[SS_NS + 1];
    double s_next[SS_NS + 1];
    double seed_s[SS_NS], seed_p[SS_NP], sens_sdot[SS_NS], sens_y[SS_NY];
    double breakpoints[SS_NBP > 0 ? SS_NBP : 1];
    int have_d, have_sdot, have_y;
    int project;        /* Co-Simulation: a forced DOF's motion given sets its value and rate in the state */
    int motion_given;   /* a forced DOF's motion was given since the state last took it */
    const double **arg;
    double **res;
    long long *iw;
    double *w;
    char message[512];
} ss_model;

int ss_create(ss_model *m);                 /* 0, or -1 with m->message */
void ss_destroy(ss_model *m);
void ss_start_values(ss_model *m);          /* parameters, inputs, states and the step at their start values */
int ss_set(ss_model *m, unsigned vr, double value, int states_settable);
int ss_get(ss_model *m, unsigned vr, double *value);
void ss_track_angles(ss_model *m);          /* the state is consistent (all of it set): follow the angles */
void ss_restart_angles(ss_model *m);        /* the angles start again at their wrapped values */
int ss_is_state(unsigned vr);
int ss_do_step(ss_model *m, double t, double h);
int ss_derivatives(ss_model *m, double *sdot);
int ss_set_time(ss_model *m, double t);        /* 0, or -1 (not a finite time) with m->message */
int ss_next_breakpoint(ss_model *m, double *t_next); /* 1 if a kink of the right-hand side lies after now */
int ss_directional(ss_model *m, const unsigned *unknown, size_t n_unknown, const unsigned *known,
                   size_t n_known, const double *dv_known, double *dv_unknown);
size_t ss_state_size(void);
void ss_state_save(const ss_model *m, void *buffer);
int ss_state_load(ss_model *m, const void *buffer, size_t size);

#endif
