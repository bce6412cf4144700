/* lmc for ST MCSDK projects: see lmc_mcsdk.h. */
#include "lmc_mcsdk.h"

void LMC_MCSDK_Init(LMC_MCSDK_Handle_t *pHandle, const lmc_table *table, float amps_per_s16a,
                    float nm_per_iq_s16a, float rpm_per_speed_unit) {
    if (!pHandle) return;
    pHandle->table = table;
    pHandle->amps_per_s16a = amps_per_s16a;
    pHandle->nm_per_iq_s16a = nm_per_iq_s16a;
    pHandle->rpm_per_speed_unit = rpm_per_speed_unit;
    pHandle->last = (lmc_command){0.0f, 0.0f, 0.0f, LMC_FLAG_NO_TABLE};
}

/* Amperes to s16A, rounded and saturated (NaN cannot reach here: lmc never returns one). */
static int16_t to_s16a(float amps, float amps_per_s16a) {
    float counts = amps_per_s16a > 0.0f ? amps / amps_per_s16a : 0.0f;
    if (counts >= 32767.0f) return INT16_MAX;
    if (counts <= -32767.0f) return -INT16_MAX;
    return (int16_t)(counts + (counts >= 0.0f ? 0.5f : -0.5f));
}

qd_t LMC_MCSDK_CalcCurrRef(LMC_MCSDK_Handle_t *pHandle, qd_t Iqdref, int16_t hSpeedUnit,
                           uint16_t hBusVoltage_V) {
    qd_t out = {0, 0};
    if (!pHandle) return out;
    lmc_command c = lmc_lookup(pHandle->table, (float)Iqdref.q * pHandle->nm_per_iq_s16a,
                               (float)hSpeedUnit * pHandle->rpm_per_speed_unit,
                               (float)hBusVoltage_V);
    pHandle->last = c;
    out.q = to_s16a(c.iq_a, pHandle->amps_per_s16a);
    out.d = to_s16a(c.id_a, pHandle->amps_per_s16a);
    return out;
}
