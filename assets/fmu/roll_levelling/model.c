/* The roll-levelling law of sim/examples/roll_levelling as a controller FMU: each frame's
 * downhill lean (rad) times a gain, clipped to a rate limit, is the differential cylinder rate
 * (m/s) of that frame's legs, raising the downhill side. */
#include "model.h"

enum { REAR_LEAN, FRONT_LEAN, U_REAR, U_FRONT, GAIN, MAX_RATE, COUNT };

const unsigned int model_variable_count = COUNT;
const double model_start[COUNT] = {
    [REAR_LEAN] = 0.0, [FRONT_LEAN] = 0.0, [U_REAR] = 0.0,
    [U_FRONT] = 0.0,   [GAIN] = 0.5,       [MAX_RATE] = 0.05,
};

const char *model_do_step(double *v, double t, double h) {
    (void)t, (void)h;
    v[U_REAR] = model_clamp(v[GAIN] * v[REAR_LEAN], -v[MAX_RATE], v[MAX_RATE]);
    v[U_FRONT] = model_clamp(v[GAIN] * v[FRONT_LEAN], -v[MAX_RATE], v[MAX_RATE]);
    return 0;
}
