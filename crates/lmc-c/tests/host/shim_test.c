/* The vendor-shaped shims over the C library, against the stub vendor headers: each gives the
 * library's own lookup in its vendor's units. Built and run by scripts/c-library.sh. */
#include <math.h>
#include <stdio.h>

#include "lmc.h"
#include "lmc_mcsdk.h"
#include "lmc_ti.h"
#include "fixtures/paper_table.c"

static int failures;
#define CHECK(cond, ...)                     \
    do {                                     \
        if (!(cond)) {                       \
            failures++;                      \
            printf("FAIL line %d: ", __LINE__); \
            printf(__VA_ARGS__);             \
            printf("\n");                    \
        }                                    \
    } while (0)

static _Alignas(LMC_TABLE_STORAGE_ALIGN) uint8_t storage[LMC_TABLE_STORAGE_BYTES];
static LMC_Obj ti_obj;

int main(void) {
    const lmc_table *t = NULL;
    if (lmc_table_from_image(storage, sizeof storage, paper_table_image, sizeof paper_table_image,
                             &t) != LMC_OK)
        return 1;
    /* ST: 0.02 A per s16A count, 0.01 N m per count of the torque reference, 0.1 Hz speed unit. */
    LMC_MCSDK_Handle_t st;
    LMC_MCSDK_Init(&st, t, 0.02f, 0.01f, 6.0f);
    const int16_t iq_refs[] = {0, 5000, -12000, 26000, 32767};
    const int16_t speeds[] = {0, 300, -500, 1000, 1833};
    for (int k = 0; k < 5; k++) {
        qd_t in = {iq_refs[k], 123}, out = LMC_MCSDK_CalcCurrRef(&st, in, speeds[k], 240);
        lmc_command c = lmc_lookup(t, iq_refs[k] * 0.01f, speeds[k] * 6.0f, 240.0f);
        CHECK(fabsf(out.q * 0.02f - c.iq_a) <= 0.01f && fabsf(out.d * 0.02f - c.id_a) <= 0.01f,
              "ST (%d, %d): (%d, %d) counts vs (%g, %g) A", iq_refs[k], speeds[k], out.q, out.d,
              c.id_a, c.iq_a);
        CHECK(st.last.flags == c.flags, "ST flags");
    }
    LMC_MCSDK_Init(&st, NULL, 0.02f, 0.01f, 6.0f);
    qd_t zero = LMC_MCSDK_CalcCurrRef(&st, (qd_t){1000, 0}, 100, 240);
    CHECK(zero.q == 0 && zero.d == 0 && (st.last.flags & LMC_FLAG_NO_TABLE), "ST without table");

    /* TI: electrical Hz; the paper motor has 3 pole pairs, so 150 Hz is 3000 rpm. */
    CHECK(LMC_init(&ti_obj, sizeof ti_obj - 1) == NULL, "TI init with short memory");
    CHECK(LMC_init((uint8_t *)&ti_obj + 1, sizeof ti_obj) == NULL, "TI init misaligned");
    LMC_Handle h = LMC_init(&ti_obj, sizeof ti_obj);
    CHECK(h != NULL, "TI init");
    LMC_run(h, 100.0f, 150.0f, 240.0f);
    CHECK(LMC_getFlags(h) & LMC_FLAG_NO_TABLE, "TI before a table");
    CHECK(LMC_setTable(h, paper_table_image, 10) == LMC_ERR_BAD_MAGIC, "TI short image");
    CHECK(LMC_setTable(h, paper_table_image, sizeof paper_table_image) == LMC_OK, "TI table");
    CHECK(fabsf(150.0f * h->rpm_per_hz - 3000.0f) < 0.01f, "TI rpm per Hz %g", h->rpm_per_hz);
    LMC_run(h, 100.0f, 150.0f, 240.0f);
    lmc_command c = lmc_lookup(t, 100.0f, 150.0f * h->rpm_per_hz, 240.0f);
    CHECK(LMC_getIdRef_A(h) == c.id_a && LMC_getIqRef_A(h) == c.iq_a &&
              LMC_getTorque_Nm(h) == c.torque_nm && LMC_getFlags(h) == c.flags,
          "TI references are the library's");
    printf("lmc C shims (ST MCSDK, TI shapes): %d failed\n", failures);
    return failures == 0 ? 0 : 1;
}
