/* lmc for ST MCSDK projects: a drop-in for the MTPA and flux-weakening modules
 * (MTPA_CalcCurrRefFromIq + FW_CalcCurrRef), in their handle style and their current unit
 * (qd_t in s16A). The speed loop's q-current reference is read as a torque request through a
 * user-given scale; lmc returns the loss-minimizing (id, iq) at the measured speed and bus
 * voltage, within the current and voltage limits.
 *
 *   static LMC_MCSDK_Handle_t LmcM1;                      // beside the other MCSDK handles
 *   LMC_MCSDK_Init(&LmcM1, table, 1.0f / CURRENT_CONV_FACTOR, NM_PER_S16A, 6.0f);
 *   // in FOC_CalcCurrRef(), instead of MTPA_CalcCurrRefFromIq() and FW_CalcCurrRef():
 *   Iqdref = LMC_MCSDK_CalcCurrRef(&LmcM1, Iqdref, SPD_GetAvrgMecSpeedUnit(speed_sensor),
 *                                  VBS_GetAvBusVoltage_V(bus_sensor));
 */
#ifndef LMC_MCSDK_H
#define LMC_MCSDK_H

#include "lmc.h"
#include "mc_type.h"

typedef struct {
    const lmc_table *table;     /* from lmc_table_from_image() */
    float amps_per_s16a;        /* A per s16A count: 1 / CURRENT_CONV_FACTOR */
    float nm_per_iq_s16a;       /* torque (N m) per s16A count of the speed loop's Iq reference */
    float rpm_per_speed_unit;   /* mechanical rpm per SPEED_UNIT count: 6 for U_01HZ (0.1 Hz) */
    lmc_command last;           /* the last command, SI units and flags, for diagnostics */
} LMC_MCSDK_Handle_t;

/* Fill the handle. A NULL table is allowed: CalcCurrRef then returns zero current. */
void LMC_MCSDK_Init(LMC_MCSDK_Handle_t *pHandle, const lmc_table *table, float amps_per_s16a,
                    float nm_per_iq_s16a, float rpm_per_speed_unit);

/* The current references (s16A, saturated to int16) for the torque request Iqdref.q (s16A;
 * Iqdref.d is ignored), mechanical speed hSpeedUnit (SPEED_UNIT) and bus voltage
 * hBusVoltage_V (V). */
qd_t LMC_MCSDK_CalcCurrRef(LMC_MCSDK_Handle_t *pHandle, qd_t Iqdref, int16_t hSpeedUnit,
                           uint16_t hBusVoltage_V);

#endif
