/* lmc for TI motor-control SDK projects: see lmc_ti.h. */
#include "lmc_ti.h"

LMC_Handle LMC_init(void *pMemory, const size_t numBytes) {
    if (!pMemory || numBytes < sizeof(LMC_Obj) ||
        (uintptr_t)pMemory % LMC_TABLE_STORAGE_ALIGN != 0)
        return (LMC_Handle)0;
    LMC_Obj *obj = (LMC_Obj *)pMemory;
    obj->table = 0;
    obj->rpm_per_hz = 0.0f;
    obj->cmd = (lmc_command){0.0f, 0.0f, 0.0f, LMC_FLAG_NO_TABLE};
    return obj;
}

lmc_status LMC_setTable(LMC_Handle handle, const uint8_t *image, const size_t imageBytes) {
    if (!handle) return LMC_ERR_NULL_POINTER;
    lmc_status s = lmc_table_from_image(handle->storage, sizeof handle->storage, image,
                                        imageBytes, &handle->table);
    lmc_table_info info;
    if (s == LMC_OK && lmc_table_get_info(handle->table, &info) == LMC_OK)
        /* rad_s_per_rpm = 2 pi / 60 * pole pairs; rpm per electrical Hz = 2 pi / rad_s_per_rpm. */
        handle->rpm_per_hz = 6.2831853f / info.rad_s_per_rpm;
    return s;
}

void LMC_run(LMC_Handle handle, const float32_t torqueRef_Nm, const float32_t speed_Hz,
             const float32_t Vdc_V) {
    if (!handle) return;
    handle->cmd = lmc_lookup(handle->table, torqueRef_Nm, speed_Hz * handle->rpm_per_hz, Vdc_V);
}

float32_t LMC_getIdRef_A(LMC_Handle handle) { return handle ? handle->cmd.id_a : 0.0f; }
float32_t LMC_getIqRef_A(LMC_Handle handle) { return handle ? handle->cmd.iq_a : 0.0f; }
float32_t LMC_getTorque_Nm(LMC_Handle handle) { return handle ? handle->cmd.torque_nm : 0.0f; }
uint32_t LMC_getFlags(LMC_Handle handle) { return handle ? handle->cmd.flags : LMC_FLAG_NO_TABLE; }
