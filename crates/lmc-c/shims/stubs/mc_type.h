/* Stub of the one ST MCSDK type the shim uses (the shape of MCSDK's mc_type.h, not ST's
 * code): in a real project, MCSDK's own mc_type.h is found first on the include path. */
#ifndef MC_TYPE_H
#define MC_TYPE_H
#include <stdint.h>
/* Currents in MCSDK's digital unit s16A (CURRENT_CONV_FACTOR counts per ampere). */
typedef struct {
    int16_t q;
    int16_t d;
} qd_t;
#endif
