/* The simulator's PID (controllers/src/pid.rs, `Pid::update`) as a controller FMU, operation
 * for operation in f64, so that the FMU and the built-in controller compute the same output:
 *
 *   e = target - y;  P = kp e
 *   D: on the measurement, through tf dD/dt + D = -kd dy/dt (backward Euler), 0 at the first step
 *   I: integral of ki e dt, clamped within the output limits (widened to include 0); held while
 *      the output saturates and e pushes it further (conditional integration)
 *   u = P + I + D clipped to [output_min, output_max], then its change per step to
 *       rate_limit_per_s * h
 *
 * y is the measurement oriented so that a falling y is the danger (an index); u is the
 * differential cylinder rate that raises the downhill side, m/s. */
#include <math.h>

#include "model.h"

enum {
    Y,          /* input: the measurement (an index) */
    U,          /* output: the differential cylinder rate, m/s */
    TARGET,     /* parameters, with the built-in PID's defaults */
    KP,
    KI,
    KD,
    TF,
    OUTPUT_MIN,
    OUTPUT_MAX,
    RATE_LIMIT,
    INTEGRAL,   /* the PID's state */
    DERIVATIVE,
    PREVIOUS_Y,
    HAS_PREVIOUS,
    PREVIOUS_U,
    COUNT
};

const unsigned int model_variable_count = COUNT;
const double model_start[COUNT] = {
    [Y] = 0.0,          [U] = 0.0,           [TARGET] = 0.5,     [KP] = 0.2,
    [KI] = 0.05,        [KD] = 0.01,         [TF] = 0.02,        [OUTPUT_MIN] = -0.1,
    [OUTPUT_MAX] = 0.1, [RATE_LIMIT] = 1.0,  [INTEGRAL] = 0.0,   [DERIVATIVE] = 0.0,
    [PREVIOUS_Y] = 0.0, [HAS_PREVIOUS] = 0.0, [PREVIOUS_U] = 0.0,
};

static double limit(const double *v, double raw, double dt) {
    double clipped = model_clamp(raw, v[OUTPUT_MIN], v[OUTPUT_MAX]);
    if (dt == 0.0 || isinf(v[RATE_LIMIT])) {
        return clipped;
    }
    double step = v[RATE_LIMIT] * dt;
    double prev = v[PREVIOUS_U];
    return model_clamp(clipped, prev - step, prev + step);
}

const char *model_do_step(double *v, double t, double h) {
    (void)t;
    double dt = (isfinite(h) && h > 0.0) ? h : 0.0;
    double y = v[Y];
    double error = v[TARGET] - y;
    double p = v[KP] * error;
    if (v[HAS_PREVIOUS] != 0.0 && v[TF] + dt > 0.0) {
        v[DERIVATIVE] = (v[TF] * v[DERIVATIVE] - v[KD] * (y - v[PREVIOUS_Y])) / (v[TF] + dt);
    }
    double d = v[DERIVATIVE];
    double lo = fmin(v[OUTPUT_MIN], 0.0), hi = fmax(v[OUTPUT_MAX], 0.0);
    double i = model_clamp(v[INTEGRAL] + v[KI] * error * dt, lo, hi);
    double raw = p + i + d;
    double out = limit(v, raw, dt);
    if (out != raw && (raw - out) * error > 0.0) {
        i = v[INTEGRAL];
        raw = p + i + d;
        out = limit(v, raw, dt);
    }
    v[INTEGRAL] = i;
    v[PREVIOUS_Y] = y;
    v[HAS_PREVIOUS] = 1.0;
    v[PREVIOUS_U] = out;
    v[U] = out;
    return 0;
}
