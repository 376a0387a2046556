/* shipsym FMU: the FMI 2.0 functions (Co-Simulation and Model Exchange), written against the standard's
   headers. A function called in a mode the standard does not allow it in returns fmi2Error with a logged
   message. Part of shipsym (MIT licence). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "shipsym_core.h"

typedef enum {
    INSTANTIATED = 1 << 0,
    INITIALISATION = 1 << 1,
    STEP_COMPLETE = 1 << 2, /* Co-Simulation */
    EVENT_MODE = 1 << 3,    /* Model Exchange */
    CONTINUOUS_MODE = 1 << 4,
    TERMINATED = 1 << 5,
    FAILED = 1 << 6
} mode_t_;

#define ANY_MODE (INSTANTIATED | INITIALISATION | STEP_COMPLETE | EVENT_MODE | CONTINUOUS_MODE | TERMINATED | FAILED)
#define RUNNING (STEP_COMPLETE | EVENT_MODE | CONTINUOUS_MODE)

typedef struct {
    ss_model model;
    fmi2CallbackFunctions callbacks;
    char *name;
    fmi2Type type;
    mode_t_ mode;
    int logging;
} instance;

static void log_message(instance *c, fmi2Status status, const char *category, const char *format, ...) {
    char text[700];
    va_list args;
    if (!c || !c->callbacks.logger) return;
    if (status == fmi2OK && !c->logging) return;
    va_start(args, format);
    vsnprintf(text, sizeof(text), format, args);
    va_end(args);
    c->callbacks.logger(c->callbacks.componentEnvironment, c->name, status, category, "%s", text);
}

static const char *mode_name(mode_t_ mode) {
    switch (mode) {
    case INSTANTIATED: return "instantiated";
    case INITIALISATION: return "initialisation mode";
    case STEP_COMPLETE: return "step mode";
    case EVENT_MODE: return "event mode";
    case CONTINUOUS_MODE: return "continuous-time mode";
    case TERMINATED: return "terminated";
    default: return "error state";
    }
}

/* the guard of every function: the instance exists and is in a mode that allows the call */
static int allowed(instance *c, int modes, const char *function) {
    if (!c) return 0;
    if (!(c->mode & modes)) {
        log_message(c, fmi2Error, "logStatusError", "%s may not be called in %s", function, mode_name(c->mode));
        return 0;
    }
    return 1;
}

static fmi2Status failed(instance *c, const char *function) {
    log_message(c, fmi2Error, "logStatusError", "%s: %s", function, c->model.message);
    return fmi2Error;
}

/* -- common functions -------------------------------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    instance *c = comp;
    (void)nCategories;
    (void)categories;
    if (!allowed(c, ANY_MODE, "fmi2SetDebugLogging")) return fmi2Error;
    c->logging = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    instance *c;
    (void)fmuResourceLocation;
    (void)visible;
    if (!functions || !functions->logger) return NULL;
    if (!instanceName) instanceName = "shipsym";
    if (!fmuGUID || strcmp(fmuGUID, SS_GUID) != 0) {
        functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                          "fmi2Instantiate: the GUID %s is not this FMU's (%s)", fmuGUID ? fmuGUID : "(null)",
                          SS_GUID);
        return NULL;
    }
    if ((fmuType == fmi2CoSimulation && !SS_COSIMULATION) || (fmuType == fmi2ModelExchange && !SS_MODEL_EXCHANGE)) {
        functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                          "fmi2Instantiate: this FMU was exported without %s",
                          fmuType == fmi2CoSimulation ? "Co-Simulation" : "Model Exchange");
        return NULL;
    }
    c = calloc(1, sizeof(*c));
    if (!c) return NULL;
    c->callbacks = *functions;
    c->name = malloc(strlen(instanceName) + 1);
    if (c->name) strcpy(c->name, instanceName);
    c->type = fmuType;
    c->logging = loggingOn;
    if (!c->name || ss_create(&c->model)) {
        functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                          "fmi2Instantiate: %s", c->name ? c->model.message : "out of memory");
        free(c->name);
        free(c);
        return NULL;
    }
    c->model.project = fmuType == fmi2CoSimulation;
    c->mode = INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    instance *c = comp;
    if (!c) return;
    ss_destroy(&c->model);
    free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    instance *c = comp;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!allowed(c, INSTANTIATED, "fmi2SetupExperiment")) return fmi2Error;
    if (ss_set_time(&c->model, startTime)) return failed(c, "fmi2SetupExperiment");
    c->model.x.t_start = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, INSTANTIATED, "fmi2EnterInitializationMode")) return fmi2Error;
    c->mode = INITIALISATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION, "fmi2ExitInitializationMode")) return fmi2Error;
    c->mode = c->type == fmi2CoSimulation ? STEP_COMPLETE : EVENT_MODE;
    ss_restart_angles(&c->model); /* the run's angles start at the state initialisation left */
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, RUNNING | FAILED, "fmi2Terminate")) return fmi2Error;
    c->mode = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, ANY_MODE, "fmi2Reset")) return fmi2Error;
    ss_start_values(&c->model);
    c->model.motion_given = 0;
    c->mode = INSTANTIATED;
    return fmi2OK;
}

/* -- values ---------------------------------------------------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    instance *c = comp;
    size_t i;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi2GetReal")) return fmi2Error;
    if (nvr > 0 && (!vr || !value)) return fmi2Error;
    for (i = 0; i < nvr; ++i)
        if (ss_get(&c->model, vr[i], &value[i])) return failed(c, "fmi2GetReal");
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    instance *c = comp;
    size_t i;
    int before_start;
    if (!allowed(c, INSTANTIATED | INITIALISATION | RUNNING, "fmi2SetReal")) return fmi2Error;
    if (nvr > 0 && (!vr || !value)) return fmi2Error;
    before_start = c->mode & (INSTANTIATED | INITIALISATION);
    for (i = 0; i < nvr; ++i) {
        if (vr[i] == SS_VR_DT && !before_start) {
            log_message(c, fmi2Error, "logStatusError", "fmi2SetReal: solver.step is fixed after initialisation");
            return fmi2Error;
        }
        if (ss_set(&c->model, vr[i], value[i], before_start)) return failed(c, "fmi2SetReal");
    }
    return fmi2OK;
}

static fmi2Status no_variables(instance *c, size_t nvr, const char *function) {
    if (!allowed(c, ANY_MODE, function)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    log_message(c, fmi2Error, "logStatusError", "%s: this FMU has Real variables only", function);
    return fmi2Error;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2GetInteger");
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2GetBoolean");
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2GetString");
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2SetInteger");
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2SetBoolean");
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)vr;
    (void)value;
    return no_variables(c, nvr, "fmi2SetString");
}

/* -- FMU state --------------------------------------------------------------------------------------------------- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi2GetFMUstate") || !state) return fmi2Error;
    if (!*state) *state = malloc(ss_state_size());
    if (!*state) return fmi2Error;
    ss_state_save(&c->model, *state);
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi2SetFMUstate") || !state) return fmi2Error;
    if (ss_state_load(&c->model, state, ss_state_size())) return failed(c, "fmi2SetFMUstate");
    if (c->mode & (FAILED | TERMINATED)) c->mode = c->type == fmi2CoSimulation ? STEP_COMPLETE : EVENT_MODE;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    instance *c = comp;
    if (!allowed(c, ANY_MODE, "fmi2FreeFMUstate") || !state) return fmi2Error;
    free(*state);
    *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    instance *c = comp;
    (void)state;
    if (!allowed(c, ANY_MODE, "fmi2SerializedFMUstateSize") || !size) return fmi2Error;
    *size = ss_state_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    instance *c = comp;
    if (!allowed(c, ANY_MODE, "fmi2SerializeFMUstate") || !state || !bytes) return fmi2Error;
    if (size < ss_state_size()) {
        log_message(c, fmi2Error, "logStatusError", "fmi2SerializeFMUstate: %zu bytes given, %zu needed", size,
                    ss_state_size());
        return fmi2Error;
    }
    memcpy(bytes, state, ss_state_size());
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    instance *c = comp;
    ss_model check;
    if (!allowed(c, ANY_MODE, "fmi2DeSerializeFMUstate") || !bytes || !state) return fmi2Error;
    memset(&check, 0, sizeof(check));
    if (ss_state_load(&check, bytes, size)) {
        log_message(c, fmi2Error, "logStatusError", "fmi2DeSerializeFMUstate: %s", check.message);
        return fmi2Error;
    }
    if (!*state) *state = malloc(ss_state_size());
    if (!*state) return fmi2Error;
    memcpy(*state, bytes, ss_state_size());
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION | RUNNING, "fmi2GetDirectionalDerivative")) return fmi2Error;
    if (ss_directional(&c->model, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown))
        return failed(c, "fmi2GetDirectionalDerivative");
    return fmi2OK;
}

/* -- Co-Simulation ------------------------------------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    instance *c = comp;
    (void)vr;
    (void)order;
    (void)value;
    if (!allowed(c, ANY_MODE, "fmi2SetRealInputDerivatives")) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    log_message(c, fmi2Error, "logStatusError",
                "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs is false; a prescribed motion "
                "takes its rate and acceleration as inputs)");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    instance *c = comp;
    (void)vr;
    (void)order;
    (void)value;
    if (!allowed(c, ANY_MODE, "fmi2GetRealOutputDerivatives")) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    log_message(c, fmi2Error, "logStatusError", "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder 0)");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    instance *c = comp;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, STEP_COMPLETE, "fmi2DoStep")) return fmi2Error;
    if (c->type != fmi2CoSimulation) return fmi2Error;
    if (ss_do_step(&c->model, currentCommunicationPoint, communicationStepSize)) {
        c->mode = FAILED;
        return failed(c, "fmi2DoStep");
    }
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, ANY_MODE, "fmi2CancelStep")) return fmi2Error;
    log_message(c, fmi2Error, "logStatusError", "fmi2CancelStep: doStep never runs asynchronously here");
    return fmi2Error;
}

static fmi2Status status_query(instance *c, const char *function) {
    if (!allowed(c, ANY_MODE, function)) return fmi2Error;
    log_message(c, fmi2Discard, "logStatusDiscard", "%s: doStep never runs asynchronously (no pending status)",
                function);
    return fmi2Discard;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s;
    (void)value;
    return status_query(c, "fmi2GetStatus");
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    instance *c = comp;
    if (s == fmi2LastSuccessfulTime && value && allowed(c, ANY_MODE, "fmi2GetRealStatus")) {
        *value = c->model.x.time;
        return fmi2OK;
    }
    return status_query(c, "fmi2GetRealStatus");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s;
    (void)value;
    return status_query(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s;
    (void)value;
    return status_query(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s;
    (void)value;
    return status_query(c, "fmi2GetStringStatus");
}

/* -- Model Exchange -------------------------------------------------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, EVENT_MODE | CONTINUOUS_MODE, "fmi2EnterEventMode")) return fmi2Error;
    c->mode = EVENT_MODE;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    instance *c = comp;
    double t_next = 0.0;
    if (!allowed(c, EVENT_MODE, "fmi2NewDiscreteStates") || !info) return fmi2Error;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    /* a kink of the right-hand side (a step command, the end of a ramp) is a time event: the integrator
       restarts there instead of stepping across it */
    info->nextEventTimeDefined = ss_next_breakpoint(&c->model, &t_next) ? fmi2True : fmi2False;
    info->nextEventTime = t_next;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    instance *c = comp;
    if (!allowed(c, EVENT_MODE, "fmi2EnterContinuousTimeMode")) return fmi2Error;
    c->mode = CONTINUOUS_MODE;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    instance *c = comp;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, CONTINUOUS_MODE, "fmi2CompletedIntegratorStep") || !enterEventMode || !terminateSimulation)
        return fmi2Error;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    instance *c = comp;
    if (!allowed(c, INSTANTIATED | INITIALISATION | EVENT_MODE | CONTINUOUS_MODE, "fmi2SetTime")) return fmi2Error;
    if (ss_set_time(&c->model, time)) return failed(c, "fmi2SetTime");
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    instance *c = comp;
    size_t i;
    if (!allowed(c, CONTINUOUS_MODE | EVENT_MODE, "fmi2SetContinuousStates") || !x) return fmi2Error;
    if (nx != SS_NS) {
        log_message(c, fmi2Error, "logStatusError", "fmi2SetContinuousStates: %zu states given, the FMU has %d", nx,
                    SS_NS);
        return fmi2Error;
    }
    for (i = 0; i < nx; ++i)
        if (ss_set(&c->model, SS_VR_S + (unsigned)i, x[i], 1)) return failed(c, "fmi2SetContinuousStates");
    ss_track_angles(&c->model); /* the whole state is set: a step of the importer's integrator */
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real derivatives[], size_t nx) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION | EVENT_MODE | CONTINUOUS_MODE | TERMINATED, "fmi2GetDerivatives") || !derivatives)
        return fmi2Error;
    if (nx != SS_NS) {
        log_message(c, fmi2Error, "logStatusError", "fmi2GetDerivatives: %zu asked, the FMU has %d states", nx, SS_NS);
        return fmi2Error;
    }
    if (ss_derivatives(&c->model, derivatives)) return failed(c, "fmi2GetDerivatives");
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real eventIndicators[], size_t ni) {
    instance *c = comp;
    (void)eventIndicators;
    if (!allowed(c, INITIALISATION | EVENT_MODE | CONTINUOUS_MODE | TERMINATED, "fmi2GetEventIndicators"))
        return fmi2Error;
    return ni == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    instance *c = comp;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED, "fmi2GetContinuousStates") || !x) return fmi2Error;
    if (nx != SS_NS) {
        log_message(c, fmi2Error, "logStatusError", "fmi2GetContinuousStates: %zu asked, the FMU has %d", nx, SS_NS);
        return fmi2Error;
    }
    memcpy(x, c->model.x.s, sizeof(c->model.x.s));
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx) {
    instance *c = comp;
    size_t i;
    if (!allowed(c, ANY_MODE, "fmi2GetNominalsOfContinuousStates") || !x_nominal || nx != SS_NS) return fmi2Error;
    for (i = 0; i < nx; ++i) x_nominal[i] = SS_S_NOMINAL[i];
    return fmi2OK;
}
