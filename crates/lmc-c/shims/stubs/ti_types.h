/* Stub of the TI SDK type the shim uses (the shape of TI's types, not TI's code): in a real
 * project the SDK's own definition is used. */
#ifndef TI_TYPES_H
#define TI_TYPES_H
typedef float float32_t;
#endif
