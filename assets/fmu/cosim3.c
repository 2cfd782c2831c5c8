/* An FMI 3.0 co-simulation FMU around a controller model (model.h), in step mode: the same
 * model as cosim.c wraps for FMI 2.0, its variables Float64 scalars by value reference; the
 * independent variable `time` has value reference MODEL_MAX_VARIABLES. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3.h"
#include "model.h"

typedef struct {
    double v[MODEL_MAX_VARIABLES];
    double time;
    int initialized;
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment environment;
} Instance;

static void report(Instance *inst, const char *message) {
    if (inst->log) {
        inst->log(inst->environment, fmi3Error, "logStatusError", message);
    }
}

static void restart(Instance *inst) {
    memcpy(inst->v, model_start, model_variable_count * sizeof(double));
    inst->time = 0.0;
    inst->initialized = 0;
}

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)c, (void)loggingOn, (void)nCategories, (void)categories;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible;
    (void)loggingOn, (void)earlyReturnAllowed, (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables, (void)intermediateUpdate;
    if (eventModeUsed || model_variable_count > MODEL_MAX_VARIABLES) {
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) {
        return NULL;
    }
    inst->log = logMessage;
    inst->environment = instanceEnvironment;
    restart(inst);
    return inst;
}

void fmi3FreeInstance(fmi3Instance c) { free(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    ((Instance *)c)->time = startTime;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    ((Instance *)c)->initialized = 1;
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance c) {
    (void)c;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance c) {
    restart((Instance *)c);
    return fmi3OK;
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues) {
    Instance *inst = c;
    if (nValues != nvr) {
        report(inst, "fmi3GetFloat64: one value per scalar variable");
        return fmi3Error;
    }
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] == MODEL_MAX_VARIABLES) {
            values[k] = inst->time;
        } else if (vr[k] < model_variable_count) {
            values[k] = inst->v[vr[k]];
        } else {
            report(inst, "fmi3GetFloat64: unknown value reference");
            return fmi3Error;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    Instance *inst = c;
    if (nValues != nvr) {
        report(inst, "fmi3SetFloat64: one value per scalar variable");
        return fmi3Error;
    }
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= model_variable_count) {
            report(inst, "fmi3SetFloat64: unknown value reference");
            return fmi3Error;
        }
    }
    for (size_t k = 0; k < nvr; k++) {
        inst->v[vr[k]] = values[k];
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    double t = currentCommunicationPoint;
    *eventHandlingNeeded = false;
    *terminateSimulation = false;
    *earlyReturn = false;
    *lastSuccessfulTime = inst->time;
    if (!inst->initialized || fabs(t - inst->time) > 1e-9 * (1.0 + fabs(t))) {
        report(inst, "fmi3DoStep: not at the instance's time, or not initialized");
        return fmi3Error;
    }
    const char *failure = model_do_step(inst->v, t, communicationStepSize);
    if (failure) {
        report(inst, failure);
        return fmi3Error;
    }
    inst->time = t + communicationStepSize;
    *lastSuccessfulTime = inst->time;
    return fmi3OK;
}
