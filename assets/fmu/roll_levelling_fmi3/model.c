/* The roll-levelling law, as ../roll_levelling, exported for FMI 3.0. */
#include "../roll_levelling/model.c"
