/* What a controller model gives cosim.c, which wraps it as an FMI 2.0 co-simulation FMU.
 *
 * Every variable is a real whose value reference is its index in one array: the inputs, the
 * outputs, the parameters and the model's own state (locals), as listed in the model's
 * modelDescription.xml with the same start values. */
#ifndef CHASSIS_FMU_MODEL_H
#define CHASSIS_FMU_MODEL_H

#define MODEL_MAX_VARIABLES 64

/* The number of variables and their start values (model_start[vr]). */
extern const unsigned int model_variable_count;
extern const double model_start[];

/* One communication step from t over h: reads the inputs and parameters in v, updates the
 * state and the outputs in v. Returns 0, or a message saying why the step failed. */
const char *model_do_step(double *v, double t, double h);

/* Rust's f64::clamp, for laws that must match the simulator's to the bit: below lo gives lo,
 * then above hi gives hi. */
static inline double model_clamp(double x, double lo, double hi) {
    if (x < lo) {
        x = lo;
    }
    if (x > hi) {
        x = hi;
    }
    return x;
}

#endif
