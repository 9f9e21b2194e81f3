/*
 * The FMI 3.0 functions these Co-Simulation fixtures do not support: exported (importers
 * resolve all 75 names), each checks its instance and returns fmi3Error after a log message
 * that says why (or NULL, for the other interface types' instantiation).
 */
#include "fmi3c_core.h"

/* Refuses `function` of `instance` with `reason`. */
static fmi3Status refuse(fmi3Instance instance, const char *function, const char *reason) {
    Instance *inst = instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    return fmi3c_error(inst, "%s is not supported by %s: %s", function, FIXTURE.identifier, reason);
}

static const char *const NOT_ME = "it is a Co-Simulation FMU (no ModelExchange element)";
static const char *const NO_INTERVALS =
    "it has no clocks with intervals (only triggered input clocks, if any)";

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    Instance probe = {.env = instanceEnvironment, .log = logMessage, .logging_on = loggingOn};
    fmi3c_error(&probe, "fmi3InstantiateModelExchange: %s %s", FIXTURE.identifier, NOT_ME);
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    Instance probe = {.env = instanceEnvironment, .log = logMessage, .logging_on = loggingOn};
    fmi3c_error(&probe, "fmi3InstantiateScheduledExecution: %s is a Co-Simulation FMU (no "
                "ScheduledExecution element)", FIXTURE.identifier);
    return NULL;
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference;
    (void)nDependencies;
    return refuse(instance, "fmi3GetNumberOfVariableDependencies",
                  "the dependencies are those of the ModelStructure in modelDescription.xml");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[], size_t nDependencies) {
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    (void)nDependencies;
    return refuse(instance, "fmi3GetVariableDependencies",
                  "the dependencies are those of the ModelStructure in modelDescription.xml");
}

static const char *const NO_SERIALIZE = "canSerializeFMUState is false";

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    (void)FMUState;
    (void)size;
    return refuse(instance, "fmi3SerializedFMUStateSize", NO_SERIALIZE);
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
    (void)FMUState;
    (void)serializedState;
    (void)size;
    return refuse(instance, "fmi3SerializeFMUState", NO_SERIALIZE);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
    (void)serializedState;
    (void)size;
    (void)FMUState;
    return refuse(instance, "fmi3DeserializeFMUState", NO_SERIALIZE);
}

#define FMI3C_REFUSED_DERIVATIVE(NAME)                                                          \
    fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns, \
                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], \
                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {              \
        (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed;   \
        (void)sensitivity, (void)nSensitivity;                                                   \
        return refuse(instance, #NAME, "providesDirectionalDerivatives and "                     \
                      "providesAdjointDerivatives are false");                                   \
    }
FMI3C_REFUSED_DERIVATIVE(fmi3GetDirectionalDerivative)
FMI3C_REFUSED_DERIVATIVE(fmi3GetAdjointDerivative)

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    (void)valueReferences, (void)nValueReferences, (void)intervals, (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalDecimal", NO_INTERVALS);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, fmi3UInt64 counters[],
                                   fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)valueReferences, (void)nValueReferences, (void)counters, (void)resolutions;
    (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalFraction", NO_INTERVALS);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, fmi3Float64 shifts[]) {
    (void)valueReferences, (void)nValueReferences, (void)shifts;
    return refuse(instance, "fmi3GetShiftDecimal", NO_INTERVALS);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, fmi3UInt64 counters[],
                                fmi3UInt64 resolutions[]) {
    (void)valueReferences, (void)nValueReferences, (void)counters, (void)resolutions;
    return refuse(instance, "fmi3GetShiftFraction", NO_INTERVALS);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                  size_t nValueReferences, const fmi3Float64 intervals[]) {
    (void)valueReferences, (void)nValueReferences, (void)intervals;
    return refuse(instance, "fmi3SetIntervalDecimal", NO_INTERVALS);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                   size_t nValueReferences, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    (void)valueReferences, (void)nValueReferences, (void)counters, (void)resolutions;
    return refuse(instance, "fmi3SetIntervalFraction", NO_INTERVALS);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                               size_t nValueReferences, const fmi3Float64 shifts[]) {
    (void)valueReferences, (void)nValueReferences, (void)shifts;
    return refuse(instance, "fmi3SetShiftDecimal", NO_INTERVALS);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                size_t nValueReferences, const fmi3UInt64 counters[],
                                const fmi3UInt64 resolutions[]) {
    (void)valueReferences, (void)nValueReferences, (void)counters, (void)resolutions;
    return refuse(instance, "fmi3SetShiftFraction", NO_INTERVALS);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return refuse(instance, "fmi3EvaluateDiscreteStates",
                  "the discrete states are evaluated and updated by fmi3UpdateDiscreteStates");
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return refuse(instance, "fmi3EnterContinuousTimeMode", NOT_ME);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return refuse(instance, "fmi3CompletedIntegratorStep", NOT_ME);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    return refuse(instance, "fmi3SetTime", NOT_ME);
}

/* The Model Exchange functions that take an array of continuous states or indicators. */
#define FMI3C_REFUSED_ME_ARRAY(NAME, CONST)                                                     \
    fmi3Status NAME(fmi3Instance instance, CONST fmi3Float64 values[], size_t nValues) {         \
        (void)values, (void)nValues;                                                             \
        return refuse(instance, #NAME, NOT_ME);                                                  \
    }
FMI3C_REFUSED_ME_ARRAY(fmi3SetContinuousStates, const)
FMI3C_REFUSED_ME_ARRAY(fmi3GetContinuousStateDerivatives, )
FMI3C_REFUSED_ME_ARRAY(fmi3GetEventIndicators, )
FMI3C_REFUSED_ME_ARRAY(fmi3GetContinuousStates, )
FMI3C_REFUSED_ME_ARRAY(fmi3GetNominalsOfContinuousStates, )

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nEventIndicators) {
    (void)nEventIndicators;
    return refuse(instance, "fmi3GetNumberOfEventIndicators", NOT_ME);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nContinuousStates) {
    (void)nContinuousStates;
    return refuse(instance, "fmi3GetNumberOfContinuousStates", NOT_ME);
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 orders[],
                                    fmi3Float64 values[], size_t nValues) {
    (void)valueReferences, (void)nValueReferences, (void)orders, (void)values, (void)nValues;
    return refuse(instance, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference, (void)activationTime;
    return refuse(instance, "fmi3ActivateModelPartition",
                  "it is a Co-Simulation FMU (no ScheduledExecution element)");
}
