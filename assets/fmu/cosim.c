/* An FMI 2.0 co-simulation FMU around a controller model (model.h): the instance holds the
 * model's variables, fmi2SetReal and fmi2GetReal read and write them by value reference, and
 * fmi2DoStep runs one step of the model. No model exchange, no FMU state, no asynchronous
 * steps; integer, boolean and string variables are refused (the models have none). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2.h"
#include "model.h"

typedef struct {
    double v[MODEL_MAX_VARIABLES];
    double time;
    int initialized;
    char name[128];
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment environment;
} Instance;

static void report(Instance *inst, fmi2Status status, const char *message) {
    if (inst->logger) {
        inst->logger(inst->environment, inst->name, status, "logStatusError", "%s", message);
    }
}

static void restart(Instance *inst) {
    memcpy(inst->v, model_start, model_variable_count * sizeof(double));
    inst->time = 0.0;
    inst->initialized = 0;
}

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)c, (void)loggingOn, (void)nCategories, (void)categories;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuGUID, (void)fmuResourceLocation, (void)visible, (void)loggingOn;
    if (fmuType != fmi2CoSimulation || model_variable_count > MODEL_MAX_VARIABLES) {
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) {
        return NULL;
    }
    strncpy(inst->name, instanceName ? instanceName : "", sizeof(inst->name) - 1);
    if (functions) {
        inst->logger = functions->logger;
        inst->environment = functions->componentEnvironment;
    }
    restart(inst);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    ((Instance *)c)->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    (void)c;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    ((Instance *)c)->initialized = 1;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    (void)c;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    restart((Instance *)c);
    return fmi2OK;
}

static int valid(const fmi2ValueReference vr[], size_t nvr) {
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= model_variable_count) {
            return 0;
        }
    }
    return 1;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    Instance *inst = c;
    if (!valid(vr, nvr)) {
        report(inst, fmi2Error, "fmi2GetReal: unknown value reference");
        return fmi2Error;
    }
    for (size_t k = 0; k < nvr; k++) {
        value[k] = inst->v[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    Instance *inst = c;
    if (!valid(vr, nvr)) {
        report(inst, fmi2Error, "fmi2SetReal: unknown value reference");
        return fmi2Error;
    }
    for (size_t k = 0; k < nvr; k++) {
        inst->v[vr[k]] = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    double t = currentCommunicationPoint;
    if (!inst->initialized || fabs(t - inst->time) > 1e-9 * (1.0 + fabs(t))) {
        report(inst, fmi2Error, "fmi2DoStep: not at the instance's time, or not initialized");
        return fmi2Error;
    }
    const char *failure = model_do_step(inst->v, t, communicationStepSize);
    if (failure) {
        report(inst, fmi2Error, failure);
        return fmi2Error;
    }
    inst->time = t + communicationStepSize;
    return fmi2OK;
}

/* Nothing below applies to these models: no other variable types, no asynchronous steps. */
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    (void)c, (void)vr, (void)value;
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) {
    (void)c;
    return fmi2Error;
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)c, (void)s, (void)value;
    return fmi2Discard;
}
