/* Host test of the C library under AddressSanitizer and UndefinedBehaviorSanitizer: every
 * function with good input (bit-equal to the Rust host's vectors) and with bad input (NULL
 * pointers, short or misaligned buffers, corrupted images, version 1 <-> 2, NaN and +-inf,
 * zero-length storage), each getting its documented status code or a safe flagged output.
 * Built and run by scripts/c-library.sh. Exit status 0 iff every check passed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arrays.h"
#include "lmc.h"
#include "fixtures/vectors.h"
#include "fixtures/paper_table.c"
#include "fixtures/pm270l8_table.c"
#include "fixtures/paper_set.c"

static int failures, checks;

#define CHECK(cond, ...)                                      \
    do {                                                      \
        checks++;                                             \
        if (!(cond)) {                                        \
            failures++;                                       \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);       \
            printf(__VA_ARGS__);                              \
            printf("\n");                                     \
        }                                                     \
    } while (0)

#define EXPECT(call, status)                                                              \
    do {                                                                                  \
        lmc_status got_ = (call);                                                         \
        CHECK(got_ == (status), "%s: got %s, expected %s", #call, lmc_status_name(got_), \
              lmc_status_name(status));                                                   \
    } while (0)

static _Alignas(LMC_TABLE_STORAGE_ALIGN) uint8_t storage[4][LMC_TABLE_STORAGE_BYTES + 8];

static uint32_t bits(float f) {
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

static float from_bits(uint32_t u) {
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* CRC-32 (ISO-HDLC, as zlib), to re-seal images after a deliberate change. */
static uint32_t crc32(const uint8_t *p, size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static void reseal(uint8_t *img, size_t n) {
    uint32_t c = crc32(img, n - 4);
    memcpy(img + n - 4, &c, 4);
}

/* A 4-byte aligned heap copy of an image (plus `extra` bytes), shifted by `offset`. */
static uint8_t *copy_image(const uint8_t *img, size_t n, size_t offset, uint8_t **base) {
    *base = aligned_alloc(8, (n + offset + 8 + 7) / 8 * 8);
    memcpy(*base + offset, img, n);
    return *base + offset;
}

static int same(lmc_command a, lmc_command b) {
    return bits(a.id_a) == bits(b.id_a) && bits(a.iq_a) == bits(b.iq_a) &&
           bits(a.torque_nm) == bits(b.torque_nm) && a.flags == b.flags;
}

/* Every vector: the table's output equals the Rust host's bit for bit. */
static void vectors_match(const char *name, const lmc_table *t, const lmc_vector *v, size_t n) {
    size_t bad = 0;
    for (size_t k = 0; k < n; k++) {
        lmc_command c = lmc_lookup(t, from_bits(v[k].torque_nm), from_bits(v[k].speed_rpm),
                                   from_bits(v[k].vdc_v));
        lmc_command e = {from_bits(v[k].id_a), from_bits(v[k].iq_a),
                         from_bits(v[k].out_torque_nm), v[k].flags};
        bad += !same(c, e);
    }
    CHECK(bad == 0, "%s: %zu of %zu vectors differ from the Rust host", name, bad, n);
}

static const lmc_table *from_image(int slot, const uint8_t *img, size_t n) {
    const lmc_table *t = (const lmc_table *)1;
    EXPECT(lmc_table_from_image(storage[slot], LMC_TABLE_STORAGE_BYTES, img, n, &t), LMC_OK);
    return t;
}

static void status_names(void) {
    const char *names[LMC_ERR_NOT_AN_ESTIMATOR + 1];
    for (int s = 0; s <= LMC_ERR_NOT_AN_ESTIMATOR; s++) {
        names[s] = lmc_status_name((lmc_status)s);
        CHECK(names[s] && strncmp(names[s], "LMC_", 4) == 0, "status %d has name %s", s, names[s]);
        for (int k = 0; k < s; k++) CHECK(strcmp(names[k], names[s]) != 0, "names %d, %d equal", k, s);
    }
    CHECK(strcmp(lmc_status_name(LMC_ERR_BAD_CRC), "LMC_ERR_BAD_CRC") == 0, "BAD_CRC's name");
    CHECK(strcmp(lmc_status_name((lmc_status)999), "LMC_UNKNOWN_STATUS") == 0, "999");
    CHECK(strcmp(lmc_status_name((lmc_status)-1), "LMC_UNKNOWN_STATUS") == 0, "-1");
}

static void storage_checks(const uint8_t *img, size_t n) {
    const lmc_table *t = (const lmc_table *)1;
    size_t need = lmc_table_storage_bytes();
    CHECK(need > 0 && need <= LMC_TABLE_STORAGE_BYTES, "storage bytes %zu", need);
    EXPECT(lmc_table_from_image(storage[0], need, img, n, NULL), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_image(NULL, need, img, n, &t), LMC_ERR_NULL_POINTER);
    CHECK(t == NULL, "table_out is NULL after a refusal");
    EXPECT(lmc_table_from_image(storage[0], 0, img, n, &t), LMC_ERR_STORAGE_TOO_SMALL);
    EXPECT(lmc_table_from_image(storage[0], need - 1, img, n, &t), LMC_ERR_STORAGE_TOO_SMALL);
    EXPECT(lmc_table_from_image(storage[0] + 1, need, img, n, &t), LMC_ERR_STORAGE_MISALIGNED);
    EXPECT(lmc_table_from_image(storage[0] + 4, need, img, n, &t), LMC_ERR_STORAGE_MISALIGNED);
    EXPECT(lmc_table_from_image(storage[0], need, img, n, &t), LMC_OK);
    CHECK(t != NULL, "a table on LMC_OK");
}

/* Corruptions of one image, each re-sealed (or not) to reach the check it aims at. */
static void image_checks(const uint8_t *img, size_t n, int constant) {
    const lmc_table *t;
    uint8_t *base, *c;
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, NULL, n, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, img, 0, &t), LMC_ERR_BAD_MAGIC);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, img, 15, &t), LMC_ERR_BAD_MAGIC);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, img, n - 1, &t), LMC_ERR_BAD_SIZE);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, img, 40, &t), LMC_ERR_BAD_SIZE);

    c = copy_image(img, n, 1, &base); /* misaligned: checked, then refused */
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_IMAGE_MISALIGNED);
    free(base);

    c = copy_image(img, n, 0, &base);
    c[n - 1] ^= 0x01; /* the stored CRC */
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_BAD_CRC);
    c[n - 1] ^= 0x01;
    c[n / 2] ^= 0x10; /* a data byte */
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_BAD_CRC);
    c[n / 2] ^= 0x10;
    c[0] = 'X';
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_BAD_MAGIC);
    c[0] = 'L';
    c[8] = 3; /* version 3, re-sealed */
    reseal(c, n);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_UNSUPPORTED_VERSION);
    c[8] = 2;
    c[12] = 7; /* kind 7 */
    reseal(c, n);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_UNSUPPORTED_VERSION);
    c[12] = (uint8_t)(constant ? 0 : 1);
    c[10] += 4; /* header size */
    reseal(c, n);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_BAD_HEADER_SIZE);
    c[10] -= 4;
    /* A version-2 image relabelled version 1 ("back"): version 1 is the constant layout of
     * before (no kind tag), so the fields are read 4 bytes off and the checks refuse it. */
    c[8] = 1;
    reseal(c, n);
    lmc_status s = lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t);
    CHECK(s != LMC_OK, "a v2 image relabelled v1 is refused (got %s)", lmc_status_name(s));
    c[8] = 2;
    float nan = NAN; /* a NaN in the data, behind a valid CRC */
    size_t at = (n - 4 - 64) & ~(size_t)3;
    memcpy(c + at, &nan, 4);
    reseal(c, n);
    EXPECT(lmc_table_from_image(storage[1], LMC_TABLE_STORAGE_BYTES, c, n, &t), LMC_ERR_BAD_VALUE);
    free(base);
}

/* The constant table in the version-1 layout of before (80-byte header, fields 4 bytes
 * earlier, no voltage factors) reads as the same table. */
static void version_1_reads(const uint8_t *v2, size_t n, const lmc_table *reference) {
    size_t n1 = n - 88 + 80;
    uint8_t *v1 = aligned_alloc(8, (n1 + 7) / 8 * 8);
    memset(v1, 0, n1);
    memcpy(v1, v2, 8);
    v1[8] = 1;
    v1[10] = 80;
    memcpy(v1 + 12, v2 + 16, 60);
    memcpy(v1 + 80, v2 + 88, n - 88);
    reseal(v1, n1);
    const lmc_table *t = NULL;
    EXPECT(lmc_table_from_image(storage[2], LMC_TABLE_STORAGE_BYTES, v1, n1, &t), LMC_OK);
    vectors_match("paper v1 image", t, PAPER_VECTORS, sizeof PAPER_VECTORS / sizeof PAPER_VECTORS[0]);
    (void)reference;
    free(v1);
}

static void lookup_checks(const lmc_table *t) {
    static _Alignas(8) uint8_t zeros[LMC_TABLE_STORAGE_BYTES];
    lmc_command c = lmc_lookup(NULL, 100.0f, 1000.0f, 240.0f);
    CHECK(c.id_a == 0 && c.iq_a == 0 && c.torque_nm == 0 && c.flags == LMC_FLAG_NO_TABLE, "NULL table");
    c = lmc_lookup((const lmc_table *)zeros, 100.0f, 1000.0f, 240.0f);
    CHECK(c.flags == LMC_FLAG_NO_TABLE && c.iq_a == 0, "storage that holds no table");
    c = lmc_lookup((const lmc_table *)((const uint8_t *)t + 1), 100.0f, 1000.0f, 240.0f);
    CHECK(c.flags == LMC_FLAG_NO_TABLE, "a misaligned table pointer");
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        lmc_command a = lmc_lookup(t, bad[k], 1000.0f, 240.0f);
        lmc_command b = lmc_lookup(t, 100.0f, bad[k], 240.0f);
        lmc_command d = lmc_lookup(t, 100.0f, 1000.0f, bad[k]);
        CHECK(isfinite(a.id_a) && isfinite(a.iq_a) && (a.flags & LMC_FLAG_TORQUE_INVALID), "torque %f", bad[k]);
        CHECK(isfinite(b.id_a) && isfinite(b.iq_a) && (b.flags & LMC_FLAG_SPEED_INVALID), "speed %f", bad[k]);
        CHECK(isfinite(d.id_a) && isfinite(d.iq_a) && (d.flags & LMC_FLAG_VDC_INVALID), "vdc %f", bad[k]);
    }
    lmc_table_info info;
    EXPECT(lmc_table_get_info(t, NULL), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_get_info(NULL, &info), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_get_info((const lmc_table *)zeros, &info), LMC_ERR_NOT_A_TABLE);
    EXPECT(lmc_table_get_info(t, &info), LMC_OK);
}

static void constant_arrays(const lmc_table *from_img) {
    const lmc_table *t = NULL;
    const float *tmax, *id;
    size_t nt, ni;
    lmc_constant_header h;
    EXPECT(make_constant_from_arrays(storage[2], LMC_TABLE_STORAGE_BYTES, &t, &tmax, &nt, &id, &ni, &h), LMC_OK);
    size_t n = sizeof PAPER_VECTORS / sizeof PAPER_VECTORS[0], bad = 0;
    for (size_t k = 0; k < n; k++) {
        float a = from_bits(PAPER_VECTORS[k].torque_nm), b = from_bits(PAPER_VECTORS[k].speed_rpm),
              v = from_bits(PAPER_VECTORS[k].vdc_v);
        bad += !same(lmc_lookup(t, a, b, v), lmc_lookup(from_img, a, b, v));
    }
    CHECK(bad == 0, "constant arrays vs image: %zu differ", bad);
    uint8_t *S = storage[3];
    size_t L = LMC_TABLE_STORAGE_BYTES;
    EXPECT(lmc_table_from_constant_arrays(S, L, NULL, tmax, nt, id, ni, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, NULL, nt, id, ni, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, tmax, nt, NULL, ni, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, tmax, nt - 1, id, ni, &t), LMC_ERR_LENGTH_MISMATCH);
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, tmax, nt, id, 0, &t), LMC_ERR_LENGTH_MISMATCH);
    EXPECT(lmc_table_from_constant_arrays(S, 0, &h, tmax, nt, id, ni, &t), LMC_ERR_STORAGE_TOO_SMALL);
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, (const float *)((const uint8_t *)tmax + 2), nt, id, ni, &t),
           LMC_ERR_IMAGE_MISALIGNED);
    lmc_constant_header b = h;
    b.n_speed = 1;
    EXPECT(lmc_table_from_constant_arrays(S, L, &b, tmax, 1, id, b.n_torque, &t), LMC_ERR_BAD_LAYOUT);
    b = h;
    b.psi_m_wb = NAN;
    EXPECT(lmc_table_from_constant_arrays(S, L, &b, tmax, nt, id, ni, &t), LMC_ERR_BAD_VALUE);
    b = h;
    b.vdc_v = -INFINITY;
    EXPECT(lmc_table_from_constant_arrays(S, L, &b, tmax, nt, id, ni, &t), LMC_ERR_BAD_VALUE);
    float *copy = malloc(ni * sizeof *copy);
    memcpy(copy, id, ni * sizeof *copy);
    copy[ni / 3] = INFINITY;
    EXPECT(lmc_table_from_constant_arrays(S, L, &h, tmax, nt, copy, ni, &t), LMC_ERR_BAD_VALUE);
    free(copy);
}

static void flux_arrays(const lmc_table *from_img) {
    const lmc_table *t = NULL;
    const float *const *a;
    const size_t *n;
    lmc_flux_header h;
    size_t na = 0;
    EXPECT(make_flux_from_arrays(storage[2], LMC_TABLE_STORAGE_BYTES, &t, &a, &n, &na, &h),
           LMC_OK);
    CHECK(na == 9, "table.h has %zu flux arrays", na);
    size_t m = sizeof FLUX_VECTORS / sizeof FLUX_VECTORS[0], bad = 0;
    for (size_t k = 0; k < m; k++) {
        float x = from_bits(FLUX_VECTORS[k].torque_nm), y = from_bits(FLUX_VECTORS[k].speed_rpm),
              v = from_bits(FLUX_VECTORS[k].vdc_v);
        bad += !same(lmc_lookup(t, x, y, v), lmc_lookup(from_img, x, y, v));
    }
    CHECK(bad == 0, "flux arrays vs image: %zu differ", bad);
    uint8_t *S = storage[3];
    size_t L = LMC_TABLE_STORAGE_BYTES;
    EXPECT(lmc_table_from_flux_arrays(S, L, NULL, a, n, na, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, NULL, n, na, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, NULL, na, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, n, 6, &t), LMC_ERR_LENGTH_MISMATCH);
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, n, 10, &t), LMC_ERR_LENGTH_MISMATCH);
    /* The eight arrays of a table.h written before flux_margin_eq (the header's margin then
     * kept everywhere) and the seven of one written before tbind_nm (the voltage then checked
     * at the interior point): taken; the same flags and currents within 1 % of Imax but for
     * a few requests at the onset of the flux limit. */
    for (size_t older = 8; older >= 7; older--) {
        const lmc_table *old = NULL;
        EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, n, older, &old), LMC_OK);
        size_t differ = 0;
        for (size_t k = 0; k < m; k++) {
            float x = from_bits(FLUX_VECTORS[k].torque_nm),
                  y = from_bits(FLUX_VECTORS[k].speed_rpm), v = from_bits(FLUX_VECTORS[k].vdc_v);
            lmc_command p = lmc_lookup(old, x, y, v), q = lmc_lookup(from_img, x, y, v);
            float gap = fabsf(p.id_a - q.id_a) + fabsf(p.iq_a - q.iq_a);
            CHECK(isfinite(p.id_a) && isfinite(p.iq_a), "%zu arrays: NaN at vector %zu", older, k);
            differ += p.flags != q.flags || !(gap <= 0.01f * h.i_max_a);
        }
        CHECK(differ <= m / 20, "%zu arrays vs nine: %zu of %zu differ", older, differ, m);
    }
    /* Eighteen arrays: a table with its iq < 0 half (a map whose measured halves differ).
     * With that half the iq >= 0 half's own data, every lookup is the nine arrays' bit for
     * bit; with its layout changed, refused. */
    const float *a18[18];
    size_t n18[18];
    memcpy(a18, a, 9 * sizeof a[0]);
    memcpy(a18 + 9, a, 9 * sizeof a[0]);
    memcpy(n18, n, 9 * sizeof n[0]);
    memcpy(n18 + 9, n, 9 * sizeof n[0]);
    const lmc_table *two = NULL;
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a18, n18, 18, &two), LMC_OK);
    size_t unlike = 0;
    for (size_t k = 0; k < m; k++) {
        float x = from_bits(FLUX_VECTORS[k].torque_nm), y = from_bits(FLUX_VECTORS[k].speed_rpm),
              v = from_bits(FLUX_VECTORS[k].vdc_v);
        unlike += !same(lmc_lookup(two, x, y, v), lmc_lookup(from_img, x, y, v));
    }
    CHECK(unlike == 0, "eighteen arrays vs nine: %zu of %zu differ", unlike, m);
    n18[10] -= 1;
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a18, n18, 18, &two), LMC_ERR_LENGTH_MISMATCH);
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, n, 0, &t), LMC_ERR_LENGTH_MISMATCH);
    const float *holes[9];
    size_t lens[9];
    memcpy(holes, a, sizeof holes);
    memcpy(lens, n, sizeof lens);
    holes[4] = NULL;
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, holes, n, na, &t), LMC_ERR_NULL_POINTER);
    lens[6] -= 1;
    EXPECT(lmc_table_from_flux_arrays(S, L, &h, a, lens, na, &t), LMC_ERR_LENGTH_MISMATCH);
    lmc_flux_header b = h;
    b.n_fd = 300;
    EXPECT(lmc_table_from_flux_arrays(S, L, &b, a, n, na, &t), LMC_ERR_BAD_LAYOUT);
    b = h;
    b.i_max_a = 0.0f;
    EXPECT(lmc_table_from_flux_arrays(S, L, &b, a, n, na, &t), LMC_ERR_BAD_VALUE);
    b = h;
    b.voltage_reserve = NAN;
    EXPECT(lmc_table_from_flux_arrays(S, L, &b, a, n, na, &t), LMC_ERR_BAD_VALUE);
}

/* Table sets over magnet temperature: parse once, blend at a temperature, look up. */
static void set_checks(void) {
    static _Alignas(8) uint8_t set_storage[LMC_TABLE_STORAGE_BYTES], zeros[LMC_TABLE_STORAGE_BYTES];
    static float work[4096];
    const lmc_set *set = (const lmc_set *)1;
    const lmc_table *t = (const lmc_table *)1;
    size_t n = sizeof paper_set_image;
    EXPECT(lmc_table_from_image(storage[3], LMC_TABLE_STORAGE_BYTES, paper_set_image, n, &t), LMC_ERR_NEEDS_TEMPERATURE);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, paper_set_image, n, NULL), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_set_from_image(NULL, sizeof set_storage, paper_set_image, n, &set), LMC_ERR_NULL_POINTER);
    CHECK(set == NULL, "set_out NULL after a refusal");
    EXPECT(lmc_set_from_image(set_storage, 0, paper_set_image, n, &set), LMC_ERR_STORAGE_TOO_SMALL);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, NULL, n, &set), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, paper_table_image, sizeof paper_table_image, &set), LMC_ERR_NOT_A_SET);
    uint8_t *base, *c = copy_image(paper_set_image, n, 0, &base);
    c[n / 3] ^= 4;
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, c, n, &set), LMC_ERR_BAD_CRC);
    c[n / 3] ^= 4;
    c[18] = 1; /* one slice, re-sealed */
    reseal(c, n);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, c, n, &set), LMC_ERR_BAD_SET);
    c[18] = 4;
    float hot = -100.0f; /* temperatures out of order, re-sealed */
    memcpy(c + 28, &hot, 4);
    reseal(c, n);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, c, n, &set), LMC_ERR_BAD_SET);
    free(base);
    EXPECT(lmc_set_from_image(set_storage, sizeof set_storage, paper_set_image, n, &set), LMC_OK);
    size_t need = lmc_set_work_floats(set);
    CHECK(need == 64 + 64 * 32, "work floats %zu", need);
    CHECK(lmc_set_work_floats(NULL) == 0 && lmc_set_work_floats((const lmc_set *)zeros) == 0, "work floats of no set");
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need - 1, set, 65.0f, &t), LMC_ERR_WORK_TOO_SMALL);
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, NULL, need, set, 65.0f, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, NULL, 65.0f, &t), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, (const lmc_set *)zeros, 65.0f, &t), LMC_ERR_BAD_SET);
    EXPECT(lmc_table_from_set(storage[3], 16, work, need, set, 65.0f, &t), LMC_ERR_STORAGE_TOO_SMALL);
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, set, 65.0f, NULL), LMC_ERR_NULL_POINTER);
    float winding[4] = {0};
    CHECK(lmc_set_winding_temps(set, winding, 4) == 2 && winding[0] == -40.0f && winding[1] == 180.0f,
          "winding axis %g, %g", winding[0], winding[1]);
    CHECK(lmc_set_winding_temps(set, NULL, 0) == 2 && lmc_set_winding_temps(NULL, winding, 4) == 0, "winding count");
    EXPECT(lmc_table_from_set_winding(storage[3], LMC_TABLE_STORAGE_BYTES, work, need - 1, set, 65.0f, 20.0f, &t),
           LMC_ERR_WORK_TOO_SMALL);
    EXPECT(lmc_table_from_set_winding(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, NULL, 65.0f, 20.0f, &t),
           LMC_ERR_NULL_POINTER);
    EXPECT(lmc_table_from_set_winding(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, set, SET_TEMP_C, SET_WINDING_C, &t),
           LMC_OK);
    vectors_match("paper set blended", t, SET_VECTORS, sizeof SET_VECTORS / sizeof SET_VECTORS[0]);
    const float hot_winding[] = {250.0f, -60.0f, NAN};
    for (int k = 0; k < 3; k++) {
        EXPECT(lmc_table_from_set_winding(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, set, 65.0f, hot_winding[k], &t),
               LMC_OK);
        lmc_command cmd = lmc_lookup(t, 100.0f, 2000.0f, 240.0f);
        CHECK((cmd.flags & LMC_FLAG_TEMPERATURE_CLAMPED) && isfinite(cmd.iq_a), "winding %f clamped and flagged",
              hot_winding[k]);
    }
    EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, set, SET_TEMP_C, &t), LMC_OK);
    CHECK(!(lmc_lookup(t, 100.0f, 2000.0f, 240.0f).flags & LMC_FLAG_TEMPERATURE_CLAMPED), "inside the range: not clamped");
    const float outside[] = {200.0f, -60.0f, NAN, INFINITY};
    for (int k = 0; k < 4; k++) {
        EXPECT(lmc_table_from_set(storage[3], LMC_TABLE_STORAGE_BYTES, work, need, set, outside[k], &t), LMC_OK);
        lmc_command cmd = lmc_lookup(t, 100.0f, 2000.0f, 240.0f);
        CHECK((cmd.flags & LMC_FLAG_TEMPERATURE_CLAMPED) && isfinite(cmd.iq_a), "temperature %f clamped and flagged", outside[k]);
    }
}

/* The host's parameters of the estimator fixture (all floats, then mode 0). */
static lmc_estimator_params estimator_params(void) {
    lmc_estimator_params p;
    float f[EST_N_PARAMS];
    for (unsigned k = 0; k < EST_N_PARAMS; k++) f[k] = from_bits(EST_PARAMS[k]);
    memcpy(&p, f, sizeof f);
    p.mode = 0;
    return p;
}

/* The magnet-temperature estimator: the fixture's periods give the Rust host's estimate bit
 * for bit (a NaN sample included); NULL, an estimator never made, bad parameters. */
static void estimator_checks(void) {
    CHECK(sizeof(lmc_estimator_params) == EST_N_PARAMS * 4 + 4, "params are floats and a mode");
    static lmc_estimator est;
    lmc_estimator_params p = estimator_params();
    EXPECT(lmc_estimator_init(&est, &p, EST_INITIAL_C), LMC_OK);
    size_t n = sizeof EST_PERIODS / sizeof EST_PERIODS[0];
    for (size_t k = 0; k < n; k++) {
        const lmc_est_period *q = &EST_PERIODS[k];
        for (unsigned t = 0; t < EST_TICKS; t++) {
            float uq = (k == EST_NAN_PERIOD && t == EST_NAN_TICK) ? NAN : from_bits(q->uq_v);
            EXPECT(lmc_estimator_tick(&est, from_bits(q->id_a), from_bits(q->iq_a), from_bits(q->ud_v), uq,
                                      from_bits(q->omega)),
                   LMC_OK);
        }
        EXPECT(lmc_estimator_slow(&est, EST_COOLANT_C, from_bits(EST_PERIOD_S_BITS)), LMC_OK);
        CHECK(bits(lmc_estimator_magnet_c(&est)) == q->magnet_c, "period %zu: magnet %g vs host %g", k,
              lmc_estimator_magnet_c(&est), from_bits(q->magnet_c));
        CHECK(bits(lmc_estimator_winding_c(&est)) == q->winding_c, "period %zu: winding", k);
    }
    EXPECT(lmc_estimator_tick(NULL, 0, 0, 0, 0, 0), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_estimator_init(NULL, &p, 20.0f), LMC_ERR_NULL_POINTER);
    EXPECT(lmc_estimator_init(&est, NULL, 20.0f), LMC_ERR_NULL_POINTER);
    CHECK(isnan(lmc_estimator_magnet_c(NULL)), "NULL has no estimate");
    static lmc_estimator never;
    EXPECT(lmc_estimator_slow(&never, 65.0f, 0.1f), LMC_ERR_NOT_AN_ESTIMATOR);
    CHECK(isnan(lmc_estimator_winding_c(&never)), "an estimator never made has no estimate");
    lmc_estimator_params bad = p;
    bad.thermal[4] = -0.1f;
    EXPECT(lmc_estimator_init(&est, &bad, 20.0f), LMC_ERR_BAD_VALUE);
    EXPECT(lmc_estimator_tick(&est, 0, 0, 0, 0, 100.0f), LMC_ERR_NOT_AN_ESTIMATOR);
    bad = p;
    bad.psi_m_wb = NAN;
    EXPECT(lmc_estimator_init(&est, &bad, 20.0f), LMC_ERR_BAD_VALUE);
    bad = p;
    bad.mode = 7;
    EXPECT(lmc_estimator_init(&est, &bad, 20.0f), LMC_ERR_BAD_VALUE);
    EXPECT(lmc_estimator_init(&est, &p, INFINITY), LMC_ERR_BAD_VALUE);
    EXPECT(lmc_estimator_init(&est, &p, 20.0f), LMC_OK);
    EXPECT(lmc_estimator_slow(&est, NAN, -1.0f), LMC_OK);
    CHECK(lmc_estimator_magnet_c(&est) == 20.0f, "a bad slow step changes nothing");
}

int main(void) {
    size_t np = sizeof paper_table_image, nf = sizeof pm270l8_table_image;
    estimator_checks();
    status_names();
    storage_checks(paper_table_image, np);
    const lmc_table *paper = from_image(0, paper_table_image, np);
    const lmc_table *flux = from_image(1, pm270l8_table_image, nf);
    vectors_match("paper image", paper, PAPER_VECTORS, sizeof PAPER_VECTORS / sizeof PAPER_VECTORS[0]);
    vectors_match("pm270l8 image", flux, FLUX_VECTORS, sizeof FLUX_VECTORS / sizeof FLUX_VECTORS[0]);
    lmc_table_info info;
    EXPECT(lmc_table_get_info(paper, &info), LMC_OK);
    CHECK(info.kind == LMC_TABLE_CONSTANT && info.vdc_v == 240.0f, "paper info");
    EXPECT(lmc_table_get_info(flux, &info), LMC_OK);
    CHECK(info.kind == LMC_TABLE_FLUX_MAP && info.vdc_v == 400.0f, "flux info");
    lookup_checks(paper);
    lookup_checks(flux);
    constant_arrays(paper);
    flux_arrays(flux);
    version_1_reads(paper_table_image, np, paper);
    set_checks();
    /* image_checks uses storage[1]: last, after the tables made there are no longer used. */
    image_checks(paper_table_image, np, 1);
    image_checks(pm270l8_table_image, nf, 0);
    printf("lmc C host test (ASan + UBSan): %d checks, %d failed\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
