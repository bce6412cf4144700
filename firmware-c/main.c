/* C firmware example for QEMU (mps2-an386, Cortex-M4F): lmc's C library (liblmc_c.a, lmc.h)
 * looks up the paper motor's table and the PM270L8 flux-map table, both made from their
 * table.bin images (tablegen's table.c), over the host's vectors (fixtures/vectors.h), and
 * runs the magnet-temperature estimator over the host's periods; every output must equal the
 * Rust host's bit for bit. Exits 0 on success, 1 on any mismatch.
 *
 * Instructions per lookup: under `qemu -icount shift=0` one instruction takes 1 ns of virtual
 * time and SysTick (25 MHz core clock) counts it, as in the Rust firmware (firmware/). */
#include <stdint.h>

#include "lmc.h"
#include "semihost.h"
#include "fixtures/vectors.h"
#include "fixtures/paper_table.c"
#include "fixtures/pm270l8_table.c"
#include "fixtures/paper_set.c"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define NS_PER_TICK 40u /* 25 MHz */
#define REPEAT 64u

static uint8_t storage[3][LMC_TABLE_STORAGE_BYTES] __attribute__((aligned(LMC_TABLE_STORAGE_ALIGN)));
static uint8_t set_storage[LMC_TABLE_STORAGE_BYTES] __attribute__((aligned(LMC_TABLE_STORAGE_ALIGN)));
static float work[64 + 64 * 32];

static void put(const char *s) { semihost_write(s); }

static void put_u32(uint32_t v) {
    char buf[12];
    int k = 11;
    buf[k] = 0;
    do {
        buf[--k] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    put(&buf[k]);
}

static float from_bits(uint32_t b) {
    union { uint32_t u; float f; } x = {b};
    return x.f;
}

static uint32_t to_bits(float f) {
    union { float f; uint32_t u; } x = {f};
    return x.u;
}

static uint32_t elapsed(uint32_t start, uint32_t end) { return (start - end) & 0x00FFFFFFu; }

/* The path a vector takes, by its host flags: 0 interior, 1 voltage-limited, 2 derated. */
static int path_of(uint32_t flags) {
    if (flags & LMC_FLAG_DERATED) return 2;
    if (flags & LMC_FLAG_VOLTAGE_LIMITED) return 1;
    return 0;
}

static void sort(uint32_t *a, uint32_t n) {
    for (uint32_t i = 1; i < n; i++)
        for (uint32_t j = i; j > 0 && a[j - 1] > a[j]; j--) {
            uint32_t t = a[j];
            a[j] = a[j - 1];
            a[j - 1] = t;
        }
}

/* The median of the instructions of the vectors on `path` (all for -1); their count and
 * maximum into *count and *max. */
static uint32_t median_of(const lmc_vector *v, const uint32_t *per_call, uint32_t n, int path,
                          uint32_t *count, uint32_t *max) {
    static uint32_t scratch[256];
    uint32_t m = 0;
    for (uint32_t k = 0; k < n; k++)
        if (path < 0 || path_of(v[k].flags) == path) scratch[m++] = per_call[k];
    sort(scratch, m);
    *count = m;
    *max = m ? scratch[m - 1] : 0;
    return m ? scratch[m / 2] : 0;
}

static uint32_t overhead(void) {
    volatile float a = 1.0f, b = 2.0f, sink;
    uint32_t start = SYST_CVR;
    for (uint32_t r = 0; r < REPEAT; r++) sink = a + b;
    (void)sink;
    return elapsed(start, SYST_CVR) * NS_PER_TICK / REPEAT;
}

/* Compare and time one vector set; returns its mismatches. */
static uint32_t run(const char *name, const lmc_table *table, const lmc_vector *v, uint32_t n,
                    uint32_t loop_overhead) {
    static uint32_t per_call[256];
    uint32_t bad = 0;
    for (uint32_t k = 0; k < n; k++) {
        float t = from_bits(v[k].torque_nm), s = from_bits(v[k].speed_rpm), u = from_bits(v[k].vdc_v);
        lmc_command c = lmc_lookup(table, t, s, u);
        if (to_bits(c.id_a) != v[k].id_a || to_bits(c.iq_a) != v[k].iq_a ||
            to_bits(c.torque_nm) != v[k].out_torque_nm || c.flags != v[k].flags) {
            bad++;
            put("mismatch at vector ");
            put_u32(k);
            put("\n");
        }
        volatile float vt = t, vs = s, vu = u;
        uint32_t start = SYST_CVR;
        /* An external call cannot be optimised away: its result needs no sink. */
        for (uint32_t r = 0; r < REPEAT; r++) (void)lmc_lookup(table, vt, vs, vu);
        uint32_t ns = elapsed(start, SYST_CVR) * NS_PER_TICK / REPEAT;
        per_call[k] = ns > loop_overhead ? ns - loop_overhead : 0;
    }
    uint32_t count, max;
    uint32_t median = median_of(v, per_call, n, -1, &count, &max);
    put("lmc C firmware: ");
    put(name);
    put(": ");
    put_u32(n);
    put(" vectors, ");
    put_u32(bad);
    put(" mismatches; instructions per lookup median ");
    put_u32(median);
    put("\n");
    static const char *const paths[3] = {"interior", "voltage-limited", "derated"};
    for (int p = 0; p < 3; p++) {
        uint32_t m = median_of(v, per_call, n, p, &count, &max);
        put("lmc C firmware:   ");
        put(paths[p]);
        put(": ");
        put_u32(count);
        put(" vectors, median ");
        put_u32(m);
        put(", max ");
        put_u32(max);
        put("\n");
    }
    return bad;
}

/* The magnet-temperature estimator over the fixture's periods, bit for bit against the Rust
 * host; instructions of one tick (the largest over the periods) and of the slow task (the
 * largest). Returns its mismatches. */
static uint32_t run_estimator(uint32_t loop_overhead) {
    static lmc_estimator est, copy;
    lmc_estimator_params p;
    float f[EST_N_PARAMS];
    for (unsigned k = 0; k < EST_N_PARAMS; k++) f[k] = from_bits(EST_PARAMS[k]);
    __builtin_memcpy(&p, f, sizeof f);
    p.mode = 0;
    if (lmc_estimator_init(&est, &p, EST_INITIAL_C) != LMC_OK) {
        put("lmc C firmware: estimator parameters rejected\n");
        semihost_exit(1);
    }
    uint32_t bad = 0, tick_ns = 0, slow_ns = 0;
    uint32_t n = sizeof EST_PERIODS / sizeof EST_PERIODS[0];
    for (uint32_t k = 0; k < n; k++) {
        const lmc_est_period *q = &EST_PERIODS[k];
        float id = from_bits(q->id_a), iq = from_bits(q->iq_a), ud = from_bits(q->ud_v);
        float uq = from_bits(q->uq_v), w = from_bits(q->omega);
        for (uint32_t t = 0; t < EST_TICKS; t++) {
            float u = (k == EST_NAN_PERIOD && t == EST_NAN_TICK) ? from_bits(0x7fc00000u) : uq;
            (void)lmc_estimator_tick(&est, id, iq, ud, u, w);
        }
        copy = est;
        uint32_t start = SYST_CVR;
        for (uint32_t r = 0; r < REPEAT; r++) (void)lmc_estimator_tick(&copy, id, iq, ud, uq, w);
        uint32_t ns = elapsed(start, SYST_CVR) * NS_PER_TICK / REPEAT;
        ns = ns > loop_overhead ? ns - loop_overhead : 0;
        if (ns > tick_ns) tick_ns = ns;
        start = SYST_CVR;
        (void)lmc_estimator_slow(&est, EST_COOLANT_C, from_bits(EST_PERIOD_S_BITS));
        ns = elapsed(start, SYST_CVR) * NS_PER_TICK;
        if (ns > slow_ns) slow_ns = ns;
        if (to_bits(lmc_estimator_magnet_c(&est)) != q->magnet_c ||
            to_bits(lmc_estimator_winding_c(&est)) != q->winding_c) {
            bad++;
            put("estimator mismatch at period ");
            put_u32(k);
            put("\n");
        }
    }
    put("lmc C firmware: magnet-temperature estimator: ");
    put_u32(n);
    put(" periods, ");
    put_u32(bad);
    put(" mismatches; lmc_estimator_tick ");
    put_u32(tick_ns);
    put(" instructions, lmc_estimator_slow ");
    put_u32(slow_ns);
    put(" instructions (largest)\n");
    return bad;
}

static const lmc_table *make(int slot, const uint8_t *image, uint32_t len) {
    const lmc_table *t = 0;
    lmc_status s = lmc_table_from_image(storage[slot], sizeof storage[slot], image, len, &t);
    if (s != LMC_OK) {
        put("lmc C firmware: table rejected: ");
        put(lmc_status_name(s));
        put("\n");
        semihost_exit(1);
    }
    return t;
}

int main(void) {
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, core clock */
    uint32_t start = SYST_CVR;
    const lmc_table *paper = make(0, paper_table_image, sizeof paper_table_image);
    uint32_t init_ns = elapsed(start, SYST_CVR) * NS_PER_TICK;
    const lmc_table *flux = make(1, pm270l8_table_image, sizeof pm270l8_table_image);
    /* The table set: parsed once; blended at the magnet temperature off the tick. */
    const lmc_set *set = 0;
    start = SYST_CVR;
    lmc_status st = lmc_set_from_image(set_storage, sizeof set_storage, paper_set_image, sizeof paper_set_image, &set);
    uint32_t set_parse_ns = elapsed(start, SYST_CVR) * NS_PER_TICK;
    const lmc_table *blended = 0;
    start = SYST_CVR;
    if (st == LMC_OK)
        st = lmc_table_from_set_winding(storage[2], sizeof storage[2], work, sizeof work / sizeof work[0], set, SET_TEMP_C,
                                        SET_WINDING_C, &blended);
    uint32_t blend_ns = elapsed(start, SYST_CVR) * NS_PER_TICK;
    if (st != LMC_OK) {
        put("lmc C firmware: table set rejected: ");
        put(lmc_status_name(st));
        put("\n");
        semihost_exit(1);
    }
    uint32_t o = overhead();
    uint32_t bad = run("paper table", paper, PAPER_VECTORS,
                       sizeof PAPER_VECTORS / sizeof PAPER_VECTORS[0], o);
    bad += run("flux-map table (PM270L8)", flux, FLUX_VECTORS,
               sizeof FLUX_VECTORS / sizeof FLUX_VECTORS[0], o);
    bad += run("table set blended at 65 degC", blended, SET_VECTORS,
               sizeof SET_VECTORS / sizeof SET_VECTORS[0], o);
    bad += run_estimator(o);
    put("lmc C firmware: lmc_set_from_image ");
    put_u32(set_parse_ns);
    put(" instructions; lmc_table_from_set_winding at 65 degC, winding 110 degC ");
    put_u32(blend_ns);
    put(" instructions\n");
    put("lmc C firmware: lmc_table_from_image (paper, CRC + checks + start grid) ");
    put_u32(init_ns);
    put(" instructions; storage ");
    put_u32((uint32_t)lmc_table_storage_bytes());
    put(" bytes\n");
    return bad == 0 ? 0 : 1;
}
