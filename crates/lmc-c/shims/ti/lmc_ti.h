/* lmc for TI motor-control SDK projects, in the shape of the SDK's modules: an object in
 * caller memory (LMC_init(pMemory, numBytes) -> handle), SI floats, a run function per
 * control period and getters for the references.
 *
 *   static LMC_Obj lmcObj;                                     // or any LMC_OBJ_BYTES buffer
 *   LMC_Handle lmcHandle = LMC_init(&lmcObj, sizeof(lmcObj));
 *   LMC_setTable(lmcHandle, lmc_table_image, LMC_TABLE_IMAGE_BYTES);   // table.c
 *   // each period, after the speed loop:
 *   LMC_run(lmcHandle, torqueRef_Nm, motorVars.speed_Hz, adcData.dcBus_V);
 *   Idq_ref_A.value[0] = LMC_getIdRef_A(lmcHandle); Idq_ref_A.value[1] = LMC_getIqRef_A(lmcHandle);
 */
#ifndef LMC_TI_H
#define LMC_TI_H

#include "lmc.h"
#include "ti_types.h"

typedef struct {
    _Alignas(LMC_TABLE_STORAGE_ALIGN) uint8_t storage[LMC_TABLE_STORAGE_BYTES];
    const lmc_table *table;
    float32_t rpm_per_hz; /* mechanical rpm per electrical Hz: 60 / pole pairs */
    lmc_command cmd;
} LMC_Obj;

typedef LMC_Obj *LMC_Handle;

/* The object in pMemory (numBytes >= sizeof(LMC_Obj), aligned to LMC_TABLE_STORAGE_ALIGN),
 * or NULL. Until a table is set, the references are zero. */
LMC_Handle LMC_init(void *pMemory, const size_t numBytes);

/* Make the table from a table.bin image (borrowed: keep it in place); the status of
 * lmc_table_from_image(). */
lmc_status LMC_setTable(LMC_Handle handle, const uint8_t *image, const size_t imageBytes);

/* One lookup: torque request (N m), electrical speed (Hz, signed), DC bus voltage (V). */
void LMC_run(LMC_Handle handle, const float32_t torqueRef_Nm, const float32_t speed_Hz,
             const float32_t Vdc_V);

float32_t LMC_getIdRef_A(LMC_Handle handle);   /* d current reference (A, peak) */
float32_t LMC_getIqRef_A(LMC_Handle handle);   /* q current reference (A, peak) */
float32_t LMC_getTorque_Nm(LMC_Handle handle); /* torque the references make (N m) */
uint32_t LMC_getFlags(LMC_Handle handle);      /* LMC_FLAG_* bits of the last run */

#endif
