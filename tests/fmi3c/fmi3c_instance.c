/*
 * Life cycle of an instance: instantiation (with the instantiationToken check), the modes
 * of the FMI 3.0 Co-Simulation state machine (standard 4.2.5), fmi3DoStep, event mode and
 * the FMU state, plus the logging helpers of fmi3c_core.h.
 */
#include "fmi3c_core.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *category_of(fmi3Status status) {
    switch (status) {
    case fmi3OK: return "logAll";
    case fmi3Warning: return "logStatusWarning";
    case fmi3Discard: return "logStatusDiscard";
    case fmi3Error: return "logStatusError";
    default: return "logStatusFatal";
    }
}

static void vlog(const Instance *inst, fmi3Status status, const char *format, va_list args) {
    if (inst->log == NULL || (status < fmi3Error && !inst->logging_on)) {
        return;
    }
    char message[1024];
    vsnprintf(message, sizeof message, format, args);
    inst->log(inst->env, status, category_of(status), message);
}

void fmi3c_log(const Instance *inst, fmi3Status status, const char *format, ...) {
    va_list args;
    va_start(args, format);
    vlog(inst, status, format, args);
    va_end(args);
}

fmi3Status fmi3c_error(const Instance *inst, const char *format, ...) {
    va_list args;
    va_start(args, format);
    vlog(inst, fmi3Error, format, args);
    va_end(args);
    return fmi3Error;
}

char *fmi3c_strdup(const char *s) {
    size_t n = strlen(s) + 1;
    char *copy = malloc(n);
    if (copy != NULL) {
        memcpy(copy, s, n);
    }
    return copy;
}

static const char *mode_name(Mode mode) {
    switch (mode) {
    case MODE_INSTANTIATED: return "Instantiated";
    case MODE_CONFIGURATION: return "Configuration Mode";
    case MODE_INITIALIZATION: return "Initialization Mode";
    case MODE_STEP: return "Step Mode";
    case MODE_EVENT: return "Event Mode";
    default: return "Terminated";
    }
}

/* Whether the instance is in one of the states of `allowed`; logs the refusal when not. */
static bool in_mode(const Instance *inst, unsigned allowed, const char *function) {
    if (inst->mode & allowed) {
        return true;
    }
    fmi3c_error(inst, "%s is not allowed in %s", function, mode_name(inst->mode));
    return false;
}

bool fmi3c_settable(const Instance *inst, SetKind kind, const char *name) {
    unsigned allowed = kind == KIND_STRUCTURAL ? MODE_INSTANTIATED | MODE_CONFIGURATION
                       : kind == KIND_PARAMETER ? MODE_INSTANTIATED | MODE_INITIALIZATION
                       : MODE_INSTANTIATED | MODE_INITIALIZATION | MODE_STEP | MODE_EVENT;
    if (inst->mode & allowed) {
        return true;
    }
    const char *what = kind == KIND_STRUCTURAL ? "structural parameter"
                       : kind == KIND_PARAMETER ? "fixed parameter"
                       : "input";
    fmi3c_error(inst, "the %s %s cannot be set in %s", what, name, mode_name(inst->mode));
    return false;
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    Instance *inst = instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    if (nCategories > 0 && categories == NULL) {
        return fmi3c_error(inst, "fmi3SetDebugLogging: categories is NULL but nCategories = %zu",
                           nCategories);
    }
    inst->logging_on = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath;
    (void)visible;
    (void)requiredIntermediateVariables;
    (void)intermediateUpdate;
    /* A stack instance carries the callback for the messages of a refused instantiation. */
    Instance probe = {.env = instanceEnvironment, .log = logMessage, .logging_on = loggingOn};
    if (instanceName == NULL || instantiationToken == NULL) {
        fmi3c_error(&probe, "fmi3InstantiateCoSimulation: instanceName or instantiationToken is NULL");
        return NULL;
    }
    if (strcmp(instantiationToken, FIXTURE.token) != 0) {
        fmi3c_error(&probe, "fmi3InstantiateCoSimulation of %s: instantiationToken %s differs from %s "
                    "of this binary (modelDescription.xml and library do not belong together)",
                    FIXTURE.identifier, instantiationToken, FIXTURE.token);
        return NULL;
    }
    if (eventModeUsed && !FIXTURE.has_event_mode) {
        fmi3c_error(&probe, "%s declares hasEventMode=\"false\": eventModeUsed must be false",
                    FIXTURE.identifier);
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0) {
        fmi3c_error(&probe, "%s provides no intermediate update: %zu required intermediate "
                    "variables cannot be served", FIXTURE.identifier, nRequiredIntermediateVariables);
        return NULL;
    }
    Instance *inst = calloc(1, sizeof *inst);
    char *name = fmi3c_strdup(instanceName);
    if (inst == NULL || name == NULL) {
        free(inst);
        free(name);
        fmi3c_error(&probe, "fmi3InstantiateCoSimulation: out of memory");
        return NULL;
    }
    *inst = probe;
    inst->name = name;
    inst->event_mode_used = eventModeUsed;
    inst->early_return_allowed = earlyReturnAllowed;
    inst->mode = MODE_INSTANTIATED;
    inst->model = FIXTURE.create(inst);
    if (inst->model == NULL) {
        free(inst->name);
        free(inst);
        return NULL;
    }
    fmi3c_log(inst, fmi3OK, "instantiated %s (eventModeUsed %d, earlyReturnAllowed %d)",
              FIXTURE.identifier, eventModeUsed, earlyReturnAllowed);
    return inst;
}

void fmi3FreeInstance(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL) {
        return;
    }
    FIXTURE.destroy(inst->model);
    free(inst->name);
    free(inst);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_INSTANTIATED, "fmi3EnterInitializationMode")) {
        return fmi3Error;
    }
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        return fmi3c_error(inst, "fmi3EnterInitializationMode: startTime %g, stopTime %g",
                           startTime, stopTime);
    }
    inst->time = startTime;
    inst->mode = MODE_INITIALIZATION;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_INITIALIZATION, "fmi3ExitInitializationMode")) {
        return fmi3Error;
    }
    inst->mode = inst->event_mode_used ? MODE_EVENT : MODE_STEP;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_STEP, "fmi3EnterEventMode")) {
        return fmi3Error;
    }
    if (!inst->event_mode_used) {
        return fmi3c_error(inst, "fmi3EnterEventMode: instantiated with eventModeUsed = false");
    }
    inst->mode = MODE_EVENT;
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_EVENT, "fmi3EnterStepMode")) {
        return fmi3Error;
    }
    inst->mode = MODE_STEP;
    return fmi3OK;
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_EVENT, "fmi3UpdateDiscreteStates")) {
        return fmi3Error;
    }
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged ||
        !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime) {
        return fmi3c_error(inst, "fmi3UpdateDiscreteStates: an out-argument is NULL");
    }
    if (FIXTURE.update_discrete_states == NULL) {
        return fmi3c_error(inst, "%s has no event mode", FIXTURE.identifier);
    }
    bool needs_update = false, terminate = false;
    fmi3Status status = FIXTURE.update_discrete_states(inst, &needs_update, &terminate);
    *discreteStatesNeedUpdate = needs_update;
    *terminateSimulation = terminate;
    *nominalsOfContinuousStatesChanged = fmi3False;
    *valuesOfContinuousStatesChanged = fmi3False;
    *nextEventTimeDefined = fmi3False;
    *nextEventTime = 0.0;
    return status;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_STEP | MODE_EVENT, "fmi3Terminate")) {
        return fmi3Error;
    }
    inst->mode = MODE_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    void *fresh = FIXTURE.create(inst);
    if (fresh == NULL) {
        return fmi3Error;
    }
    FIXTURE.destroy(inst->model);
    inst->model = fresh;
    inst->mode = MODE_INSTANTIATED;
    inst->time = 0.0;
    return fmi3OK;
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_INSTANTIATED, "fmi3EnterConfigurationMode")) {
        return fmi3Error;
    }
    inst->mode = MODE_CONFIGURATION;
    return fmi3OK;
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_CONFIGURATION, "fmi3ExitConfigurationMode")) {
        return fmi3Error;
    }
    inst->mode = MODE_INSTANTIATED;
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = instance;
    if (inst == NULL || !in_mode(inst, MODE_STEP, "fmi3DoStep")) {
        return fmi3Error;
    }
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        return fmi3c_error(inst, "fmi3DoStep: an out-argument (eventHandlingNeeded, "
                           "terminateSimulation, earlyReturn or lastSuccessfulTime) is NULL");
    }
    fmi3Float64 t = currentCommunicationPoint, h = communicationStepSize;
    if (!(h > 0.0) || !isfinite(h)) {
        return fmi3c_error(inst, "fmi3DoStep at t = %.17g: communicationStepSize %g is not > 0", t, h);
    }
    if (fabs(t - inst->time) > 1e-9 * fmax(1.0, fabs(inst->time))) {
        return fmi3c_error(inst, "fmi3DoStep: currentCommunicationPoint %.17g differs from the "
                           "time of the FMU %.17g", t, inst->time);
    }
    bool terminate = false, early = false;
    fmi3Float64 last = t + h;
    fmi3Status status = FIXTURE.do_step(inst, t, h, &terminate, &early, &last);
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = terminate;
    *earlyReturn = early;
    *lastSuccessfulTime = last;
    if (status <= fmi3Warning) {
        inst->time = last;
    }
    return status;
}

/* A saved FMU state: the core's part (mode, time) and the fixture's deep copy. */
typedef struct {
    Mode mode;
    fmi3Float64 time;
    void *saved;
} SavedState;

static bool state_supported(const Instance *inst, const char *function) {
    if (FIXTURE.save != NULL) {
        return true;
    }
    fmi3c_error(inst, "%s: %s declares canGetAndSetFMUState=\"false\"", function, FIXTURE.identifier);
    return false;
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (inst == NULL || !state_supported(inst, "fmi3GetFMUState")) {
        return fmi3Error;
    }
    if (FMUState == NULL) {
        return fmi3c_error(inst, "fmi3GetFMUState: FMUState is NULL");
    }
    SavedState *state = *FMUState;
    if (state == NULL && (state = calloc(1, sizeof *state)) == NULL) {
        return fmi3c_error(inst, "fmi3GetFMUState: out of memory");
    }
    void *saved = FIXTURE.save(inst);
    if (saved == NULL) {
        if (*FMUState == NULL) {
            free(state);
        }
        return fmi3c_error(inst, "fmi3GetFMUState: out of memory");
    }
    if (state->saved != NULL) {
        FIXTURE.free_saved(state->saved);
    }
    state->mode = inst->mode;
    state->time = inst->time;
    state->saved = saved;
    *FMUState = state;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    Instance *inst = instance;
    if (inst == NULL || !state_supported(inst, "fmi3SetFMUState")) {
        return fmi3Error;
    }
    const SavedState *state = FMUState;
    if (state == NULL || state->saved == NULL) {
        return fmi3c_error(inst, "fmi3SetFMUState: FMUState is NULL");
    }
    FIXTURE.restore(inst, state->saved);
    inst->mode = state->mode;
    inst->time = state->time;
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (inst == NULL || !state_supported(inst, "fmi3FreeFMUState")) {
        return fmi3Error;
    }
    if (FMUState == NULL) {
        return fmi3c_error(inst, "fmi3FreeFMUState: FMUState is NULL");
    }
    SavedState *state = *FMUState;
    if (state != NULL) {
        FIXTURE.free_saved(state->saved);
        free(state);
        *FMUState = NULL;
    }
    return fmi3OK;
}
