/* shipsym FMU: the FMI 3.0 functions (Co-Simulation without event mode, and Model Exchange), written against
   the standard's headers. A function called in a mode the standard does not allow it in returns fmi3Error
   with a logged message. Part of shipsym (MIT licence). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "shipsym_core.h"

typedef enum {
    INSTANTIATED = 1 << 0,
    INITIALISATION = 1 << 1,
    STEP_MODE = 1 << 2,       /* Co-Simulation */
    EVENT_MODE = 1 << 3,      /* Model Exchange */
    CONTINUOUS_MODE = 1 << 4,
    TERMINATED = 1 << 5,
    FAILED = 1 << 6,
    CONFIGURATION = 1 << 7
} mode3_t;

#define ANY_MODE 0xFF
#define RUNNING (STEP_MODE | EVENT_MODE | CONTINUOUS_MODE)

typedef struct {
    ss_model model;
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
    char *name;
    int co_simulation;
    mode3_t mode;
    int logging;
} instance;

static void log_message(instance *c, fmi3Status status, const char *category, const char *format, ...) {
    char text[700];
    va_list args;
    if (!c || !c->log) return;
    if (status == fmi3OK && !c->logging) return;
    va_start(args, format);
    vsnprintf(text, sizeof(text), format, args);
    va_end(args);
    c->log(c->environment, status, category, text);
}

static const char *mode_name(mode3_t mode) {
    switch (mode) {
    case INSTANTIATED: return "instantiated";
    case INITIALISATION: return "initialisation mode";
    case STEP_MODE: return "step mode";
    case EVENT_MODE: return "event mode";
    case CONTINUOUS_MODE: return "continuous-time mode";
    case TERMINATED: return "terminated";
    case CONFIGURATION: return "configuration mode";
    default: return "error state";
    }
}

static int allowed(instance *c, int modes, const char *function) {
    if (!c) return 0;
    if (!(c->mode & modes)) {
        log_message(c, fmi3Error, "logStatusError", "%s may not be called in %s", function, mode_name(c->mode));
        return 0;
    }
    return 1;
}

static fmi3Status failed(instance *c, const char *function) {
    log_message(c, fmi3Error, "logStatusError", "%s: %s", function, c->model.message);
    return fmi3Error;
}

static fmi3Status unsupported(instance *c, const char *function, const char *why) {
    if (!c) return fmi3Error;
    log_message(c, fmi3Error, "logStatusError", "%s: %s", function, why);
    return fmi3Error;
}

/* -- common functions ----------------------------------------------------------------------------------------- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance inst, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    instance *c = inst;
    (void)nCategories;
    (void)categories;
    if (!allowed(c, ANY_MODE, "fmi3SetDebugLogging")) return fmi3Error;
    c->logging = loggingOn;
    return fmi3OK;
}

static instance *instantiate(fmi3String name, fmi3String token, int co_simulation, fmi3Boolean loggingOn,
                             fmi3InstanceEnvironment environment, fmi3LogMessageCallback log) {
    instance *c;
    if (!name) name = "shipsym";
    if (!token || strcmp(token, SS_GUID) != 0) {
        if (log) log(environment, fmi3Error, "logStatusError", "instantiate: the instantiation token is not this FMU's");
        return NULL;
    }
    if ((co_simulation && !SS_COSIMULATION) || (!co_simulation && !SS_MODEL_EXCHANGE)) {
        if (log) log(environment, fmi3Error, "logStatusError", "instantiate: this FMU was exported without that interface");
        return NULL;
    }
    c = calloc(1, sizeof(*c));
    if (!c) return NULL;
    c->name = malloc(strlen(name) + 1);
    if (c->name) strcpy(c->name, name);
    c->environment = environment;
    c->log = log;
    c->co_simulation = co_simulation;
    c->logging = loggingOn;
    if (!c->name || ss_create(&c->model)) {
        if (log) log(environment, fmi3Error, "logStatusError", c->name ? c->model.message : "out of memory");
        free(c->name);
        free(c);
        return NULL;
    }
    c->model.project = co_simulation;
    c->mode = INSTANTIATED;
    return c;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)resourcePath;
    (void)visible;
    return instantiate(instanceName, instantiationToken, 0, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage)
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       "fmi3InstantiateCoSimulation: this FMU has no event mode (hasEventMode is false)");
        return NULL;
    }
    return instantiate(instanceName, instantiationToken, 1, loggingOn, instanceEnvironment, logMessage);
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "this FMU has no Scheduled Execution interface");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance inst) {
    instance *c = inst;
    if (!c) return;
    ss_destroy(&c->model);
    free(c->name);
    free(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance inst, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    instance *c = inst;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!allowed(c, INSTANTIATED, "fmi3EnterInitializationMode")) return fmi3Error;
    if (ss_set_time(&c->model, startTime)) return failed(c, "fmi3EnterInitializationMode");
    c->model.x.t_start = startTime;
    c->mode = INITIALISATION;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance inst) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION, "fmi3ExitInitializationMode")) return fmi3Error;
    c->mode = c->co_simulation ? STEP_MODE : EVENT_MODE;
    ss_restart_angles(&c->model); /* the run's angles start at the state initialisation left */
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance inst) {
    instance *c = inst;
    if (c && c->co_simulation) return unsupported(c, "fmi3EnterEventMode", "this FMU has no event mode in Co-Simulation");
    if (!allowed(c, EVENT_MODE | CONTINUOUS_MODE, "fmi3EnterEventMode")) return fmi3Error;
    c->mode = EVENT_MODE;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance inst) {
    instance *c = inst;
    if (!allowed(c, RUNNING | FAILED, "fmi3Terminate")) return fmi3Error;
    c->mode = TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance inst) {
    instance *c = inst;
    if (!allowed(c, ANY_MODE, "fmi3Reset")) return fmi3Error;
    ss_start_values(&c->model);
    c->model.motion_given = 0;
    c->mode = INSTANTIATED;
    return fmi3OK;
}

/* -- values ------------------------------------------------------------------------------------------------------ */

fmi3Status fmi3GetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    instance *c = inst;
    size_t i;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi3GetFloat64")) return fmi3Error;
    if (nvr != nValues || (nvr > 0 && (!vr || !values))) return unsupported(c, "fmi3GetFloat64", "one value per reference");
    for (i = 0; i < nvr; ++i) {
        if (vr[i] == SS_VR_TIME) {
            values[i] = c->model.x.time;
            continue;
        }
        if (ss_get(&c->model, vr[i], &values[i])) return failed(c, "fmi3GetFloat64");
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
    instance *c = inst;
    size_t i;
    int before_start;
    if (!allowed(c, INSTANTIATED | INITIALISATION | RUNNING, "fmi3SetFloat64")) return fmi3Error;
    if (nvr != nValues || (nvr > 0 && (!vr || !values))) return unsupported(c, "fmi3SetFloat64", "one value per reference");
    before_start = c->mode & (INSTANTIATED | INITIALISATION);
    for (i = 0; i < nvr; ++i) {
        if (vr[i] == SS_VR_DT && !before_start)
            return unsupported(c, "fmi3SetFloat64", "solver.step is fixed after initialisation");
        if (ss_set(&c->model, vr[i], values[i], before_start)) return failed(c, "fmi3SetFloat64");
    }
    return fmi3OK;
}

/* the types this FMU has no variables of: zero references are fine, any other is an error */
#define NO_VARIABLES(fn, type)                                                                                      \
    fmi3Status fn(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, type values[], size_t nValues) {   \
        (void)vr;                                                                                                   \
        (void)values;                                                                                               \
        (void)nValues;                                                                                              \
        if (nvr == 0) return fmi3OK;                                                                                \
        return unsupported(inst, #fn, "this FMU has Float64 variables only");                                       \
    }

NO_VARIABLES(fmi3GetFloat32, fmi3Float32)
NO_VARIABLES(fmi3GetInt8, fmi3Int8)
NO_VARIABLES(fmi3GetUInt8, fmi3UInt8)
NO_VARIABLES(fmi3GetInt16, fmi3Int16)
NO_VARIABLES(fmi3GetUInt16, fmi3UInt16)
NO_VARIABLES(fmi3GetInt32, fmi3Int32)
NO_VARIABLES(fmi3GetUInt32, fmi3UInt32)
NO_VARIABLES(fmi3GetInt64, fmi3Int64)
NO_VARIABLES(fmi3GetUInt64, fmi3UInt64)
NO_VARIABLES(fmi3GetBoolean, fmi3Boolean)
NO_VARIABLES(fmi3GetString, fmi3String)
NO_VARIABLES(fmi3SetFloat32, const fmi3Float32)
NO_VARIABLES(fmi3SetInt8, const fmi3Int8)
NO_VARIABLES(fmi3SetUInt8, const fmi3UInt8)
NO_VARIABLES(fmi3SetInt16, const fmi3Int16)
NO_VARIABLES(fmi3SetUInt16, const fmi3UInt16)
NO_VARIABLES(fmi3SetInt32, const fmi3Int32)
NO_VARIABLES(fmi3SetUInt32, const fmi3UInt32)
NO_VARIABLES(fmi3SetInt64, const fmi3Int64)
NO_VARIABLES(fmi3SetUInt64, const fmi3UInt64)
NO_VARIABLES(fmi3SetBoolean, const fmi3Boolean)
NO_VARIABLES(fmi3SetString, const fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)vr;
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return nvr == 0 ? fmi3OK : unsupported(inst, "fmi3GetBinary", "this FMU has Float64 variables only");
}

fmi3Status fmi3SetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)vr;
    (void)valueSizes;
    (void)values;
    (void)nValues;
    return nvr == 0 ? fmi3OK : unsupported(inst, "fmi3SetBinary", "this FMU has Float64 variables only");
}

fmi3Status fmi3GetClock(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)vr;
    (void)values;
    return nvr == 0 ? fmi3OK : unsupported(inst, "fmi3GetClock", "this FMU has no clocks");
}

fmi3Status fmi3SetClock(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)vr;
    (void)values;
    return nvr == 0 ? fmi3OK : unsupported(inst, "fmi3SetClock", "this FMU has no clocks");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance inst, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference;
    (void)nDependencies;
    return unsupported(inst, "fmi3GetNumberOfVariableDependencies", "dependencies are not declared (all of them)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance inst, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    (void)nDependencies;
    return unsupported(inst, "fmi3GetVariableDependencies", "dependencies are not declared (all of them)");
}

/* -- FMU state ----------------------------------------------------------------------------------------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance inst, fmi3FMUState *state) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi3GetFMUState") || !state) return fmi3Error;
    if (!*state) *state = malloc(ss_state_size());
    if (!*state) return fmi3Error;
    ss_state_save(&c->model, *state);
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance inst, fmi3FMUState state) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED | FAILED, "fmi3SetFMUState") || !state) return fmi3Error;
    if (ss_state_load(&c->model, state, ss_state_size())) return failed(c, "fmi3SetFMUState");
    if (c->mode & (FAILED | TERMINATED)) c->mode = c->co_simulation ? STEP_MODE : EVENT_MODE;
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance inst, fmi3FMUState *state) {
    if (!inst || !state) return fmi3Error;
    free(*state);
    *state = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance inst, fmi3FMUState state, size_t *size) {
    (void)state;
    if (!inst || !size) return fmi3Error;
    *size = ss_state_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance inst, fmi3FMUState state, fmi3Byte bytes[], size_t size) {
    if (!inst || !state || !bytes) return fmi3Error;
    if (size < ss_state_size()) return unsupported(inst, "fmi3SerializeFMUState", "the buffer is too small");
    memcpy(bytes, state, ss_state_size());
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance inst, const fmi3Byte bytes[], size_t size, fmi3FMUState *state) {
    instance *c = inst;
    ss_model check;
    if (!c || !bytes || !state) return fmi3Error;
    memset(&check, 0, sizeof(check));
    if (ss_state_load(&check, bytes, size)) return unsupported(c, "fmi3DeserializeFMUState", check.message);
    if (!*state) *state = malloc(ss_state_size());
    if (!*state) return fmi3Error;
    memcpy(*state, bytes, ss_state_size());
    return fmi3OK;
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance inst, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION | RUNNING, "fmi3GetDirectionalDerivative")) return fmi3Error;
    if (nSeed != nKnowns || nSensitivity != nUnknowns)
        return unsupported(c, "fmi3GetDirectionalDerivative", "one seed per known and one sensitivity per unknown");
    if (ss_directional(&c->model, unknowns, nUnknowns, knowns, nKnowns, seed, sensitivity))
        return failed(c, "fmi3GetDirectionalDerivative");
    return fmi3OK;
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance inst, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns;
    (void)nUnknowns;
    (void)knowns;
    (void)nKnowns;
    (void)seed;
    (void)nSeed;
    (void)sensitivity;
    (void)nSensitivity;
    return unsupported(inst, "fmi3GetAdjointDerivative", "providesAdjointDerivatives is false");
}

/* -- configuration, clocks and discrete states: none ------------------------------------------------------------ */

fmi3Status fmi3EnterConfigurationMode(fmi3Instance inst) {
    return unsupported(inst, "fmi3EnterConfigurationMode", "this FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance inst) {
    return unsupported(inst, "fmi3ExitConfigurationMode", "this FMU has no structural parameters");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    (void)vr;
    (void)nvr;
    (void)intervals;
    (void)qualifiers;
    return unsupported(inst, "fmi3GetIntervalDecimal", "this FMU has no clocks");
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr;
    (void)nvr;
    (void)counters;
    (void)resolutions;
    (void)qualifiers;
    return unsupported(inst, "fmi3GetIntervalFraction", "this FMU has no clocks");
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[]) {
    (void)vr;
    (void)nvr;
    (void)shifts;
    return unsupported(inst, "fmi3GetShiftDecimal", "this FMU has no clocks");
}

fmi3Status fmi3GetShiftFraction(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
    (void)vr;
    (void)nvr;
    (void)counters;
    (void)resolutions;
    return unsupported(inst, "fmi3GetShiftFraction", "this FMU has no clocks");
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    (void)vr;
    (void)nvr;
    (void)intervals;
    return unsupported(inst, "fmi3SetIntervalDecimal", "this FMU has no clocks");
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr;
    (void)nvr;
    (void)counters;
    (void)resolutions;
    return unsupported(inst, "fmi3SetIntervalFraction", "this FMU has no clocks");
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 shifts[]) {
    (void)vr;
    (void)nvr;
    (void)shifts;
    return unsupported(inst, "fmi3SetShiftDecimal", "this FMU has no clocks");
}

fmi3Status fmi3SetShiftFraction(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr;
    (void)nvr;
    (void)counters;
    (void)resolutions;
    return unsupported(inst, "fmi3SetShiftFraction", "this FMU has no clocks");
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance inst) {
    instance *c = inst;
    if (!allowed(c, EVENT_MODE | CONTINUOUS_MODE, "fmi3EvaluateDiscreteStates")) return fmi3Error;
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance inst, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    instance *c = inst;
    double t_next = 0.0;
    int found;
    if (!allowed(c, EVENT_MODE, "fmi3UpdateDiscreteStates")) return fmi3Error;
    found = ss_next_breakpoint(&c->model, &t_next);
    if (discreteStatesNeedUpdate) *discreteStatesNeedUpdate = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (nominalsOfContinuousStatesChanged) *nominalsOfContinuousStatesChanged = fmi3False;
    if (valuesOfContinuousStatesChanged) *valuesOfContinuousStatesChanged = fmi3False;
    /* a kink of the right-hand side (a step command, the end of a ramp) is a time event */
    if (nextEventTimeDefined) *nextEventTimeDefined = found ? fmi3True : fmi3False;
    if (nextEventTime) *nextEventTime = t_next;
    return fmi3OK;
}

/* -- Model Exchange ------------------------------------------------------------------------------------------------ */

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance inst) {
    instance *c = inst;
    if (!allowed(c, EVENT_MODE, "fmi3EnterContinuousTimeMode")) return fmi3Error;
    c->mode = CONTINUOUS_MODE;
    return fmi3OK;
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance inst, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    instance *c = inst;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, CONTINUOUS_MODE, "fmi3CompletedIntegratorStep")) return fmi3Error;
    if (enterEventMode) *enterEventMode = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetTime(fmi3Instance inst, fmi3Float64 time) {
    instance *c = inst;
    if (!allowed(c, EVENT_MODE | CONTINUOUS_MODE, "fmi3SetTime")) return fmi3Error;
    if (ss_set_time(&c->model, time)) return failed(c, "fmi3SetTime");
    return fmi3OK;
}

fmi3Status fmi3SetContinuousStates(fmi3Instance inst, const fmi3Float64 x[], size_t nx) {
    instance *c = inst;
    size_t i;
    if (!allowed(c, CONTINUOUS_MODE | EVENT_MODE, "fmi3SetContinuousStates") || !x) return fmi3Error;
    if (nx != SS_NS) return unsupported(c, "fmi3SetContinuousStates", "not the number of continuous states");
    for (i = 0; i < nx; ++i)
        if (ss_set(&c->model, SS_VR_S + (unsigned)i, x[i], 1)) return failed(c, "fmi3SetContinuousStates");
    ss_track_angles(&c->model); /* the whole state is set: a step of the importer's integrator */
    return fmi3OK;
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance inst, fmi3Float64 derivatives[], size_t nx) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION | EVENT_MODE | CONTINUOUS_MODE | TERMINATED, "fmi3GetContinuousStateDerivatives")
        || !derivatives)
        return fmi3Error;
    if (nx != SS_NS) return unsupported(c, "fmi3GetContinuousStateDerivatives", "not the number of continuous states");
    if (ss_derivatives(&c->model, derivatives)) return failed(c, "fmi3GetContinuousStateDerivatives");
    return fmi3OK;
}

fmi3Status fmi3GetEventIndicators(fmi3Instance inst, fmi3Float64 eventIndicators[], size_t ni) {
    (void)eventIndicators;
    if (!inst) return fmi3Error;
    return ni == 0 ? fmi3OK : unsupported(inst, "fmi3GetEventIndicators", "this FMU has no event indicators");
}

fmi3Status fmi3GetContinuousStates(fmi3Instance inst, fmi3Float64 x[], size_t nx) {
    instance *c = inst;
    if (!allowed(c, INITIALISATION | RUNNING | TERMINATED, "fmi3GetContinuousStates") || !x) return fmi3Error;
    if (nx != SS_NS) return unsupported(c, "fmi3GetContinuousStates", "not the number of continuous states");
    memcpy(x, c->model.x.s, sizeof(c->model.x.s));
    return fmi3OK;
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance inst, fmi3Float64 nominals[], size_t nx) {
    size_t i;
    if (!inst || !nominals || nx != SS_NS) return fmi3Error;
    for (i = 0; i < nx; ++i) nominals[i] = SS_S_NOMINAL[i];
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance inst, size_t *n) {
    if (!inst || !n) return fmi3Error;
    *n = 0;
    return fmi3OK;
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance inst, size_t *n) {
    if (!inst || !n) return fmi3Error;
    *n = SS_NS;
    return fmi3OK;
}

/* -- Co-Simulation ------------------------------------------------------------------------------------------------ */

fmi3Status fmi3EnterStepMode(fmi3Instance inst) {
    return unsupported(inst, "fmi3EnterStepMode", "this FMU has no event mode: it is in step mode after initialisation");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr;
    (void)orders;
    (void)values;
    (void)nValues;
    return nvr == 0 ? fmi3OK : unsupported(inst, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3DoStep(fmi3Instance inst, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                      fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    instance *c = inst;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!allowed(c, STEP_MODE, "fmi3DoStep")) return fmi3Error;
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (ss_do_step(&c->model, currentCommunicationPoint, communicationStepSize)) {
        c->mode = FAILED;
        if (lastSuccessfulTime) *lastSuccessfulTime = c->model.x.time;
        return failed(c, "fmi3DoStep");
    }
    if (lastSuccessfulTime) *lastSuccessfulTime = c->model.x.time;
    return fmi3OK;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance inst, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference;
    (void)activationTime;
    return unsupported(inst, "fmi3ActivateModelPartition", "this FMU has no Scheduled Execution interface");
}
